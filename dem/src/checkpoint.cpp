#include "mixlab/dem/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <system_error>

#include <boost/crc.hpp>

#include "mixlab/dem/atomic_file.h"
#include "mixlab/dem/version.h"
#include "text.h"

namespace mixlab::dem {
namespace {

constexpr char magic[8] = {'M', 'X', 'L', 'B', 'C', 'K', 'P', 'T'};
constexpr std::size_t header_size = 32;  // magic, format, engine version, model hash, size
constexpr std::size_t trailer_size = 4;  // CRC-32

// Little-endian fixed-width integers at a byte offset of the file image.
std::uint64_t load_le(const std::uint8_t* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(p[k]) << (8 * k);
  return v;
}

void store_le(std::vector<std::uint8_t>& out, std::uint64_t v, std::size_t bytes) {
  for (std::size_t k = 0; k < bytes; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

void put_vec2(ByteWriter& w, Vec2 v) {
  w.f64(v.x), w.f64(v.y);
}

void put_progress(ByteWriter& w, const RunProgress& p) {
  w.u64(p.done);
  w.f64s(p.peak_load);
  w.u8s(p.fired);
}

RunProgress get_progress(ByteReader& r) {
  RunProgress p;
  p.done = r.u64();
  p.peak_load = r.f64s();
  p.fired = r.u8s();
  return p;
}

void put_reading(ByteWriter& w, const LoadReading& l) {
  put_vec2(w, l.force), put_vec2(w, l.displacement);
}

LoadReading get_reading(ByteReader& r) {
  LoadReading l;
  l.force.x = r.f64(), l.force.y = r.f64();
  l.displacement.x = r.f64(), l.displacement.y = r.f64();
  return l;
}

void put_series(ByteWriter& w, const TimeSeries& ts) {
  for (const auto* names : {&ts.wall_names, &ts.group_names}) {
    w.u64(names->size());
    for (const std::string& s : *names) w.text(s);
  }
  w.u64(ts.rows.size());
  for (const TimeSeriesRow& row : ts.rows) {
    w.u64(row.step), w.f64(row.time);
    for (const auto* loads : {&row.walls, &row.groups}) {
      w.u64(loads->size());
      for (const LoadReading& l : *loads) put_reading(w, l);
    }
    for (std::size_t b : row.intact_bonds) w.u64(b);
    const Energies& e = row.energies;
    for (double x :
         {e.kinetic, e.elastic, e.boundary_work, e.damping, e.friction, e.breakage, e.initial})
      w.f64(x);
    w.u64(row.energies_step);
  }
}

TimeSeries get_series(ByteReader& r) {
  TimeSeries ts;
  for (auto* names : {&ts.wall_names, &ts.group_names}) {
    names->resize(r.count(8));
    for (std::string& s : *names) s = r.text();
  }
  ts.rows.resize(r.count(16));
  for (TimeSeriesRow& row : ts.rows) {
    row.step = r.u64(), row.time = r.f64();
    for (auto* loads : {&row.walls, &row.groups}) {
      loads->resize(r.count(32));
      for (LoadReading& l : *loads) l = get_reading(r);
    }
    for (std::size_t& b : row.intact_bonds) b = r.u64();
    Energies& e = row.energies;
    for (double* x : {&e.kinetic, &e.elastic, &e.boundary_work, &e.damping, &e.friction,
                      &e.breakage, &e.initial})
      *x = r.f64();
    row.energies_step = r.u64();
  }
  return ts;
}

std::string hex(std::uint64_t v) {
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << v;
  return os.str();
}

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& why) {
  throw CheckpointError(file.string() + ": checkpoint refused: " + why);
}

// The payload of a checkpoint file after checking everything but the model hash's owner.
std::vector<std::uint8_t> read_verified(const std::filesystem::path& file,
                                        std::uint64_t expected_model_hash) {
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(file, "cannot open the file");
  const std::vector<std::uint8_t> image((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  if (in.bad()) refuse(file, "read error");
  if (image.size() < header_size + trailer_size)
    refuse(file, detail::format("truncated: {} bytes, but a checkpoint has at least {}",
                                image.size(), header_size + trailer_size));
  if (!std::equal(std::begin(magic), std::end(magic), image.begin()))
    refuse(file, "not a mixlab checkpoint (the file does not start with MXLBCKPT)");
  const auto format = static_cast<std::uint32_t>(load_le(image.data() + 8, 4));
  if (format != checkpoint_format_version)
    refuse(file, detail::format("format version {}, but this mixlab reads version {}", format,
                                checkpoint_format_version));
  const std::uint64_t payload = load_le(image.data() + 24, 8);
  if (payload != image.size() - header_size - trailer_size)
    refuse(file, detail::format("truncated or padded: the header declares a {}-byte payload, the "
                                "file holds {} bytes after its header and checksum",
                                payload, image.size() - header_size - trailer_size));
  const std::size_t body = image.size() - trailer_size;
  const auto stored = static_cast<std::uint32_t>(load_le(image.data() + body, 4));
  const std::uint32_t actual = crc32(image.data(), body);
  if (stored != actual)
    refuse(file, detail::format("checksum mismatch (CRC-32 stored {}, computed {}): the file is "
                                "corrupt",
                                stored, actual));
  const auto engine = static_cast<std::int64_t>(
      static_cast<std::int32_t>(static_cast<std::uint32_t>(load_le(image.data() + 12, 4))));
  if (engine != model_version())
    refuse(file, detail::format("written by DEM engine model version {}, but this is version {}; "
                                "results would not continue the same run",
                                engine, model_version()));
  const std::uint64_t hash = load_le(image.data() + 16, 8);
  if (hash != expected_model_hash)
    refuse(file, detail::format("written for another model (model hash {} vs {} here): the "
                                "specimen, materials or loading differ from this run's",
                                hex(hash), hex(expected_model_hash)));
  return {image.begin() + static_cast<std::ptrdiff_t>(header_size),
          image.begin() + static_cast<std::ptrdiff_t>(body)};
}

// Step count from a checkpoint file name, or false if the name is not one.
bool step_of(const std::string& name, std::size_t& step) {
  const std::string prefix = "checkpoint-", suffix = ".bin";
  if (name.size() != prefix.size() + 12 + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  step = 0;
  for (std::size_t k = prefix.size(); k < prefix.size() + 12; ++k) {
    if (name[k] < '0' || name[k] > '9') return false;
    step = step * 10 + static_cast<std::size_t>(name[k] - '0');
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Byte encoding

void ByteWriter::u8(std::uint8_t v) {
  out_.push_back(v);
}
void ByteWriter::u32(std::uint32_t v) {
  store_le(out_, v, 4);
}
void ByteWriter::u64(std::uint64_t v) {
  store_le(out_, v, 8);
}
void ByteWriter::f64(double v) {
  store_le(out_, std::bit_cast<std::uint64_t>(v), 8);
}
void ByteWriter::text(const std::string& s) {
  u64(s.size());
  out_.insert(out_.end(), s.begin(), s.end());
}
void ByteWriter::bytes(const std::vector<std::uint8_t>& b) {
  u64(b.size());
  out_.insert(out_.end(), b.begin(), b.end());
}
void ByteWriter::u8s(const std::vector<std::uint8_t>& v) {
  bytes(v);
}
void ByteWriter::u32s(const std::vector<std::uint32_t>& v) {
  u64(v.size());
  for (std::uint32_t x : v) u32(x);
}
void ByteWriter::f64s(const std::vector<double>& v) {
  u64(v.size());
  for (double x : v) f64(x);
}

ByteReader::ByteReader(const std::vector<std::uint8_t>& data, std::string what)
    : data_(data), what_(std::move(what)) {}

void ByteReader::fail(const std::string& why) const {
  throw CheckpointError(detail::format("{}: {} (at payload byte {})", what_, why, pos_));
}

void ByteReader::need(std::size_t bytes) {
  if (bytes > data_.size() - pos_)
    fail(detail::format("needs {} more bytes, but only {} are left", bytes, data_.size() - pos_));
}

std::uint8_t ByteReader::u8() {
  need(1);
  return data_[pos_++];
}
std::uint32_t ByteReader::u32() {
  need(4);
  const auto v = static_cast<std::uint32_t>(load_le(data_.data() + pos_, 4));
  pos_ += 4;
  return v;
}
std::uint64_t ByteReader::u64() {
  need(8);
  const std::uint64_t v = load_le(data_.data() + pos_, 8);
  pos_ += 8;
  return v;
}
double ByteReader::f64() {
  return std::bit_cast<double>(u64());
}
std::size_t ByteReader::count(std::size_t element_size) {
  const std::uint64_t n = u64();
  if (element_size > 0 && n > (data_.size() - pos_) / element_size)
    fail(detail::format("declares {} entries of {} bytes, but only {} bytes are left", n,
                        element_size, data_.size() - pos_));
  return static_cast<std::size_t>(n);
}
std::string ByteReader::text() {
  const std::size_t n = count(1);
  std::string s(data_.begin() + static_cast<std::ptrdiff_t>(pos_),
                data_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  return s;
}
std::vector<std::uint8_t> ByteReader::bytes() {
  const std::size_t n = count(1);
  std::vector<std::uint8_t> b(data_.begin() + static_cast<std::ptrdiff_t>(pos_),
                              data_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  return b;
}
std::vector<std::uint8_t> ByteReader::u8s() {
  return bytes();
}
std::vector<std::uint32_t> ByteReader::u32s() {
  std::vector<std::uint32_t> v(count(4));
  for (std::uint32_t& x : v) x = u32();
  return v;
}
std::vector<double> ByteReader::f64s() {
  std::vector<double> v(count(8));
  for (double& x : v) x = f64();
  return v;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  boost::crc_32_type crc;
  crc.process_bytes(data, size);
  return crc.checksum();
}

std::uint64_t model_hash(const Model& model) {
  ByteWriter w;
  w.f64(model.thickness);
  w.u64(model.disks.size());
  for (const Disk& d : model.disks) {
    put_vec2(w, d.position), w.f64(d.radius), w.f64(d.mass);
    w.u8(static_cast<std::uint8_t>(d.phase)), w.u32(static_cast<std::uint32_t>(d.grain));
    w.u8(static_cast<std::uint8_t>(d.fixity)), put_vec2(w, d.velocity), w.f64(d.spin);
  }
  w.u64(model.bonds.size());
  for (const Bond& b : model.bonds)
    w.u64(b.i), w.u64(b.j), w.f64(b.n_strength), w.f64(b.s_strength);
  w.u64(model.walls.size());
  for (const Wall& wall : model.walls) {
    w.u8(static_cast<std::uint8_t>(wall.shape));
    put_vec2(w, wall.a), put_vec2(w, wall.b), put_vec2(w, wall.centre);
    w.f64(wall.radius), w.f64(wall.angle_begin), w.f64(wall.angle_end);
    put_vec2(w, wall.velocity);
    const Servo& s = wall.servo;
    w.u8(s.enabled ? 1 : 0), put_vec2(w, s.direction);
    w.f64(s.target_force), w.f64(s.gain), w.f64(s.max_speed);
    w.f64(wall.kn), w.f64(wall.ks), w.text(wall.name);
  }
  w.u64(model.groups.size());
  for (const DiskGroup& g : model.groups) {
    w.text(g.name);
    w.u64(g.disks.size());
    for (std::size_t k : g.disks) w.u64(k);
  }
  for (ContactType t : all_contact_types) {
    const ContactParams& p = model.contacts[t];
    for (double x : {p.kn, p.ks, p.friction, p.bond_normal, p.bond_shear}) w.f64(x);
  }
  for (const BallStiffness& b : model.ball) w.f64(b.kn), w.f64(b.ks);
  // FNV-1a 64 (offset basis 14695981039346656037, prime 1099511628211).
  std::uint64_t h = 14695981039346656037ull;
  for (std::uint8_t byte : w.data()) h = (h ^ byte) * 1099511628211ull;
  return h;
}

// ---------------------------------------------------------------------------------------------
// Files

std::filesystem::path checkpoint_path(const std::filesystem::path& dir, std::size_t step) {
  std::string digits = std::to_string(step);
  if (digits.size() < 12) digits.insert(0, 12 - digits.size(), '0');
  return dir / ("checkpoint-" + digits + ".bin");
}

std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir) {
  std::vector<std::pair<std::size_t, std::filesystem::path>> found;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::size_t step = 0;
    if (it->is_regular_file(ec) && step_of(it->path().filename().string(), step))
      found.emplace_back(step, it->path());
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::filesystem::path> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::vector<std::uint8_t> encode_checkpoint(const Simulation& sim, const CheckpointData& data) {
  ByteWriter payload;
  payload.bytes(sim.save_state());
  put_progress(payload, data.progress);
  put_series(payload, data.series);
  payload.text(data.context);

  std::vector<std::uint8_t> out(std::begin(magic), std::end(magic));
  store_le(out, checkpoint_format_version, 4);
  store_le(out, static_cast<std::uint32_t>(model_version()), 4);
  store_le(out, model_hash(sim.model()), 8);
  store_le(out, payload.data().size(), 8);
  out.insert(out.end(), payload.data().begin(), payload.data().end());
  store_le(out, crc32(out.data(), out.size()), 4);
  return out;
}

std::filesystem::path save_checkpoint(const std::filesystem::path& dir, const Simulation& sim,
                                      const CheckpointData& data, std::size_t keep) {
  if (keep == 0) throw DemInputError("save_checkpoint: keep is 0, but must be >= 1");
  const std::filesystem::path file = checkpoint_path(dir, sim.step_count());
  const std::vector<std::uint8_t> bytes = encode_checkpoint(sim, data);
  write_file_atomic(file,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  const auto all = list_checkpoints(dir);
  std::error_code ec;
  for (std::size_t k = keep; k < all.size(); ++k)
    if (all[k] != file) std::filesystem::remove(all[k], ec);  // best effort: old files only
  return file;
}

CheckpointData restore_checkpoint(const std::filesystem::path& file, Simulation& sim) {
  const std::vector<std::uint8_t> payload = read_verified(file, model_hash(sim.model()));
  ByteReader r(payload, file.string() + ": checkpoint refused");
  const std::vector<std::uint8_t> state = r.bytes();
  CheckpointData data;
  data.progress = get_progress(r);
  data.series = get_series(r);
  data.context = r.text();
  if (!r.at_end()) r.fail("unexpected bytes after the context");
  try {
    sim.restore_state(state);
  } catch (const CheckpointError& e) {
    refuse(file, e.what());
  }
  return data;
}

std::optional<RestoredCheckpoint> restore_newest_checkpoint(
    const std::filesystem::path& dir, Simulation& sim,
    const std::function<void(const std::filesystem::path& file, const CheckpointData& data)>&
        accept) {
  const auto files = list_checkpoints(dir);
  if (files.empty()) return std::nullopt;
  std::optional<CheckpointError> newest_refusal;
  for (const auto& file : files) {
    RestoredCheckpoint restored;
    try {
      restored.data = restore_checkpoint(file, sim);
      if (accept) accept(file, restored.data);
    } catch (const CheckpointError& e) {
      if (!newest_refusal) newest_refusal = e;
      continue;
    }
    restored.file = file;
    restored.newer_refused = std::move(newest_refusal);
    return restored;
  }
  throw *newest_refusal;
}

}  // namespace mixlab::dem
