// Checkpoint and resume (dem/include/mixlab/dem/checkpoint.h): a restored state steps on
// with the same bits as an uninterrupted simulation, and a damaged or foreign checkpoint file is
// refused with a CheckpointError naming the file and the problem. "Same bits" is checked with ==
// (no tolerance): the promise is bit identity, and the whole state is compared through
// save_state(), which holds every value a step reads.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "helpers.h"
#include "mixlab/dem/checkpoint.h"
#include "mixlab/dem/simulation.h"

using namespace mixlab::dem;
using namespace mixlab::dem::test;

namespace {

// A lattice with random bond strengths and velocities, pulled by prescribed rows until bonds
// break, so the saved state has broken bonds, slipping contacts and neighbour rebuilds.
Model pulled_lattice(std::size_t n) {
  return breaking_lattice(n, 5, 11);
}

// A lattice compressed between platens, the top one servo-controlled, so walls, wall contacts and
// the servo's velocity are part of the state.
Model servo_platens(std::size_t n) {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 40.0, 40.0);
  Model model = lattice_model(n, n, 1e-3, mat);
  LatticeSpec spec;
  spec.nx = n, spec.ny = n, spec.spacing = 1e-3;
  add_platens(model, spec, mat, {0.0, -0.05});
  Servo& s = model.walls[1].servo;
  s.enabled = true;
  s.direction = {0.0, -1.0};
  s.target_force = 50.0;
  s.gain = 1e-3;
  s.max_speed = 0.05;
  shake(model, 0.02, 3);
  return model;
}

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// A fresh folder for checkpoint files, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("mixlab-ckpt-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// Positions, velocities, spins and forces of two snapshots, compared with ==; the count of
// disks or contacts that differ in any of them.
std::size_t differing_values(const Snapshot& a, const Snapshot& b) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.disks.size(); ++k) {
    const DiskSnapshot &p = a.disks[k], &q = b.disks[k];
    n += p.position.x != q.position.x || p.position.y != q.position.y ||
         p.velocity.x != q.velocity.x || p.velocity.y != q.velocity.y || p.spin != q.spin ||
         p.rotation != q.rotation || p.force.x != q.force.x || p.force.y != q.force.y;
  }
  for (std::size_t c = 0; c < a.contacts.size(); ++c)
    n += a.contacts[c].fn != b.contacts[c].fn || a.contacts[c].fs != b.contacts[c].fs ||
         a.contacts[c].bonded != b.contacts[c].bonded;
  return n;
}

void require_refused(const std::filesystem::path& file, Simulation& sim,
                     const std::string& mention) {
  const std::vector<std::uint8_t> before = sim.save_state();
  try {
    restore_checkpoint(file, sim);
    FAIL("the checkpoint " << file << " was accepted");
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    CHECK(what.find(file.string()) == 0);  // the message starts with the file name
    CHECK_THAT(what, Catch::Contains(mention));
    CHECK(what.find('\n') == std::string::npos);  // one line
  }
  CHECK(sim.save_state() == before);  // a refused checkpoint leaves the simulation as it was
}

}  // namespace

TEST_CASE("A restored state steps on bit-identically to an uninterrupted simulation", "[dem]") {
  const Model model = pulled_lattice(12);
  Simulation a(model);
  a.step(1500);
  const std::vector<std::uint8_t> saved = a.save_state();
  a.step(1500);

  Simulation b(model);  // a new simulation, as a resumed process would build it
  b.restore_state(saved);
  CHECK(b.step_count() == 1500);
  b.step(1500);

  REQUIRE(a.intact_bonds()[1] < a.initial_bonds()[1]);  // bonds broke after the checkpoint
  REQUIRE(a.neighbour_builds() > 1);                    // and the neighbour list was rebuilt
  CHECK(b.step_count() == a.step_count());
  CHECK(b.neighbour_builds() == a.neighbour_builds());
  CHECK(differing_values(a.snapshot(), b.snapshot()) == 0);
  const Energies ea = a.energies(), eb = b.energies();
  CHECK(ea.kinetic == eb.kinetic);
  CHECK(ea.elastic == eb.elastic);
  CHECK(ea.boundary_work == eb.boundary_work);
  CHECK(ea.damping == eb.damping);
  CHECK(ea.friction == eb.friction);
  CHECK(ea.breakage == eb.breakage);
  CHECK(b.save_state() == a.save_state());  // every value of the state, bit for bit
}

TEST_CASE("A restored state with servo-controlled walls steps on bit-identically", "[dem]") {
  const Model model = servo_platens(10);
  Simulation a(model);
  a.step(777);  // not a multiple of check_every or of any rebuild interval
  const std::vector<std::uint8_t> saved = a.save_state();
  a.step(2000);
  Simulation b(model);
  b.restore_state(saved);
  b.step(2000);
  REQUIRE(a.wall_load(1).force.y != 0.0);  // the platens touch the lattice
  CHECK(b.wall_load(1).force.x == a.wall_load(1).force.x);
  CHECK(b.wall_load(1).force.y == a.wall_load(1).force.y);
  CHECK(b.wall_load(1).displacement.y == a.wall_load(1).displacement.y);
  CHECK(differing_values(a.snapshot(), b.snapshot()) == 0);
  CHECK(b.save_state() == a.save_state());
}

TEST_CASE("A state saved just before a neighbour rebuild steps on bit-identically", "[dem]") {
  // The rebuild decision is taken at the end of a step and carried out at the start of the next,
  // so a checkpoint between the two must carry the decision: find such a step, save there.
  const Model model = pulled_lattice(12);
  Simulation probe(model);
  probe.step(500);
  std::size_t save_at = 0;
  for (std::size_t k = 0; k < 5000 && save_at == 0; ++k) {
    const std::size_t builds = probe.neighbour_builds();
    probe.step(1);
    if (probe.neighbour_builds() > builds) save_at = probe.step_count() - 1;
  }
  REQUIRE(save_at > 0);
  Simulation a(model);
  a.step(save_at);
  const std::vector<std::uint8_t> saved = a.save_state();
  a.step(2000);
  Simulation b(model);
  b.restore_state(saved);
  b.step(2000);
  CHECK(b.neighbour_builds() == a.neighbour_builds());
  CHECK(b.save_state() == a.save_state());
}

TEST_CASE("A state saved on one thread and resumed on two steps on bit-identically", "[dem]") {
  // The engine gives the same bits for any thread count (test_determinism.cpp); a checkpoint
  // must keep that: a run may be resumed on a machine with another number of cores.
  const Model model = pulled_lattice(16);
  SimulationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  two.min_parallel_disks = 0;  // 256 disks: force the parallel loops on
  Simulation a(model, one);
  a.step(1000);
  const std::vector<std::uint8_t> saved = a.save_state();
  a.step(1500);
  Simulation b(model, two);
  b.restore_state(saved);
  b.step(1500);
  CHECK(differing_values(a.snapshot(), b.snapshot()) == 0);
  CHECK(b.save_state() == a.save_state());
}

TEST_CASE("A run paused to a checkpoint file and resumed records the same series and summary",
          "[dem]") {
  const Model model = pulled_lattice(10);
  RunOptions opt;
  opt.max_steps = 4000;
  opt.record_every = 250;
  Trigger peak;
  peak.kind = Trigger::Kind::load_below_peak_fraction;
  peak.value = 0.5;
  peak.channel = {LoadChannel::Source::group, 1, {0.0, 1.0}};  // the top rows pull up
  peak.name = "post-peak";
  opt.triggers.push_back(peak);

  Simulation whole(model);
  TimeSeries ws;
  const RunSummary wsum = whole.run(opt, &ws);

  // The stop trigger fires after the pause, so it must see the peak load seen before it.
  REQUIRE(wsum.stopped);
  const std::size_t pause_at = wsum.steps / 2 + 1;  // an odd step, between recorded rows
  TempDir dir("run");
  Simulation first(model);
  TimeSeries fs;
  RunOptions pausing = opt;
  pausing.on_progress = [&](const RunProgress& p) {
    if (first.step_count() != pause_at) return false;
    save_checkpoint(dir.path, first, {p, fs, "context text"});
    return true;
  };
  const RunSummary fsum = first.run(pausing, &fs);
  REQUIRE(fsum.paused);
  REQUIRE(first.step_count() == pause_at);

  Simulation second(model);  // a new process: the model rebuilt, the checkpoint read back
  const CheckpointData data = restore_checkpoint(checkpoint_path(dir.path, pause_at), second);
  CHECK(data.context == "context text");
  RunOptions resuming = opt;
  resuming.resume = &data.progress;
  TimeSeries rs = data.series;
  const RunSummary rsum = second.run(resuming, &rs);

  CHECK_FALSE(rsum.paused);
  CHECK(rsum.steps == wsum.steps);
  CHECK(rsum.stopped == wsum.stopped);
  CHECK(rsum.peak_load == wsum.peak_load);
  REQUIRE(rs.rows.size() == ws.rows.size());
  std::size_t differing_rows = 0;
  for (std::size_t r = 0; r < ws.rows.size(); ++r) {
    const TimeSeriesRow &p = ws.rows[r], &q = rs.rows[r];
    differing_rows +=
        p.step != q.step || p.time != q.time || p.groups[1].force.y != q.groups[1].force.y ||
        p.groups[1].displacement.y != q.groups[1].displacement.y ||
        p.intact_bonds != q.intact_bonds || p.energies.kinetic != q.energies.kinetic ||
        p.energies.breakage != q.energies.breakage;
  }
  CHECK(differing_rows == 0);
  CHECK(second.save_state() == whole.save_state());
}

TEST_CASE("Only the newest two checkpoints are kept, listed newest first", "[dem]") {
  const Model model = pulled_lattice(4);
  Simulation sim(model);
  TempDir dir("keep");
  for (int k = 0; k < 3; ++k) {
    sim.step(10);
    save_checkpoint(dir.path, sim, {});
  }
  write_bytes(dir.path / "checkpoint-000000000040.bin.tmp-1", {1, 2, 3});  // a crashed write
  const auto files = list_checkpoints(dir.path);
  REQUIRE(files.size() == 2);
  CHECK(files[0].filename() == "checkpoint-000000000030.bin");
  CHECK(files[1].filename() == "checkpoint-000000000020.bin");
}

TEST_CASE("A checkpoint with one corrupted byte is refused by its checksum", "[dem]") {
  const Model model = pulled_lattice(6);
  Simulation sim(model);
  sim.step(100);
  TempDir dir("corrupt");
  const auto file = save_checkpoint(dir.path, sim, {});
  std::vector<std::uint8_t> bytes = read_bytes(file);
  bytes[bytes.size() / 2] ^= 0x10;  // one bit in the middle of the payload
  write_bytes(file, bytes);
  Simulation fresh(model);
  require_refused(file, fresh, "checksum mismatch");
}

TEST_CASE("A truncated checkpoint is refused", "[dem]") {
  const Model model = pulled_lattice(6);
  Simulation sim(model);
  sim.step(100);
  TempDir dir("truncated");
  const auto file = save_checkpoint(dir.path, sim, {});
  std::vector<std::uint8_t> bytes = read_bytes(file);
  Simulation fresh(model);
  write_bytes(file, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 3)});
  require_refused(file, fresh, "truncated");
  write_bytes(file, {bytes.begin(), bytes.begin() + 20});  // not even a whole header
  require_refused(file, fresh, "truncated");
}

TEST_CASE("A checkpoint of another format version is refused", "[dem]") {
  const Model model = pulled_lattice(6);
  Simulation sim(model);
  TempDir dir("version");
  const auto file = save_checkpoint(dir.path, sim, {});
  std::vector<std::uint8_t> bytes = read_bytes(file);
  bytes[8] = static_cast<std::uint8_t>(checkpoint_format_version + 1);  // format version field
  write_bytes(file, bytes);
  require_refused(file, sim, "format version 2, but this mixlab reads version 1");
}

TEST_CASE("A checkpoint written for another model is refused", "[dem]") {
  const Model model = pulled_lattice(6);
  Simulation sim(model);
  sim.step(50);
  TempDir dir("foreign");
  const auto file = save_checkpoint(dir.path, sim, {});
  Model other = model;
  other.bonds[7].n_strength *= 1.5;  // one bond strength differs: another model
  CHECK(model_hash(other) != model_hash(model));
  Simulation foreign(other);
  require_refused(file, foreign, "written for another model");
}

TEST_CASE("A file that is not a checkpoint is refused", "[dem]") {
  const Model model = pulled_lattice(4);
  Simulation sim(model);
  TempDir dir("foreign-file");
  const auto file = dir.path / "checkpoint-000000000001.bin";
  const std::string text = "step,time\n1,0.1\n2,0.2\n3,0.3\n4,0.4\n5,0.5\n";
  write_bytes(file, {text.begin(), text.end()});
  require_refused(file, sim, "not a mixlab checkpoint");
}

TEST_CASE("A state saved under other options is refused by restore_state", "[dem]") {
  const Model model = pulled_lattice(6);
  Simulation a(model);
  a.step(20);
  SimulationOptions other;
  other.safety = 0.5;
  Simulation b(model, other);
  const std::vector<std::uint8_t> before = b.save_state();
  CHECK_THROWS_WITH(b.restore_state(a.save_state()), Catch::Contains("options.safety"));
  CHECK_THROWS_AS(b.restore_state({1, 2, 3}), CheckpointError);
  CHECK(b.save_state() == before);
}

TEST_CASE("crc32 gives the standard check value", "[dem]") {
  // CRC-32/ISO-HDLC check value for "123456789" (the CRC catalogue's "check" field; zlib's crc32
  // gives the same: python3 -c "import zlib; print(hex(zlib.crc32(b'123456789')))" -> 0xcbf43926).
  const std::string s = "123456789";
  CHECK(crc32(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()) == 0xCBF43926u);
}
