// `mixlab lab`, `mixlab dem ucs` and `mixlab bench lab` run as a user runs them: bad input (one
// error line on stderr, exit code 2; docs/design.md "Command line"), the outputs of a coarse IDT,
// the pixel-size note, the bench's set-up, and the 0.5 mm and 1 mm CMHB-C presets against table 3.3
// ([slow]).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "mixlab/dem/lab/protocol.h"

namespace {

struct Run {
  int code = -1;
  std::string err;
};

// Each run gets its own scratch folder (its --out and captured output), so cases can run in
// parallel under ctest without reading each other's stderr.
Run run(const std::string& args) {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(args + " --quiet --out out", scratch.path());
  return {r.exit_code, r.err};
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A number as CLI11 shows a default (as std::ostream writes it).
std::string fmt_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

const std::string data = std::string(MIXLAB_SOURCE_DIR) + "/data/";
const std::string matrix = data + "materials/presets/matrix.toml";

}  // namespace

TEST_CASE("A materials file with an unknown key is exit 2 with one line naming the key", "[cli]") {
  const auto path = std::filesystem::temp_directory_path() / "mixlab-lab-bad.toml";
  std::ofstream(path)
      << "[matrix]\ndensity_kg_per_m3 = 2300.0\nkn_N_per_m = 2e8\nks_N_per_m = 2e8\n"
         "colour = 3\n";
  const Run r = run("lab idt --specimen uniform:pixel_mm=4 --materials " + path.string());
  CHECK(r.code == 2);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("colour") != std::string::npos);
}

TEST_CASE("lab idt takes a preset name for --materials and records the file it resolved to",
          "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "lab idt --specimen uniform:pixel_mm=4 --materials matrix --max-steps 40 --no-stages "
      "--no-vtk "
      "--json --quiet --out out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  std::ifstream in(scratch.path() / "out" / "run.json");
  const auto run_json = nlohmann::json::parse(in);
  CHECK(run_json.at("config").at("materials") == "matrix");
  CHECK(run_json.at("config")
            .at("materials_file")
            .get<std::string>()
            .ends_with("/materials/presets/matrix.toml"));
}

TEST_CASE(
    "An unknown preset name for --materials is exit 2 with one line naming the nearest presets",
    "[cli]") {
  const Run r = run("lab idt --specimen uniform:pixel_mm=4 --materials hard_limestone-Superpave");
  CHECK(r.code == 2);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("'hard_limestone-Superpave' is neither a file nor a preset name") !=
        std::string::npos);
  CHECK(r.err.find("nearest presets: hard_limestone-Superpave-C") != std::string::npos);
}

TEST_CASE(
    "mixlab presets lists the hard limestone Superpave-C preset at each of 0.5, 1 and 2 mm with "
    "its IDT target",
    "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab("presets --json", scratch.path());
  REQUIRE(r.exit_code == 0);
  std::vector<double> pixels;
  for (const auto& p : nlohmann::json::parse(r.out))
    if (p.at("name") == "hard_limestone-Superpave-C" && p.at("by_name") == true) {
      pixels.push_back(p.at("pixel_mm").get<double>());
      // Seed table 3.3: hard limestone Superpave-C, 827 kPa (the presets' [calibration] comments).
      CHECK(p.at("calibration_target").get<std::string>().rfind("IDT 827 kPa", 0) == 0);
      CHECK(p.at("kind") == "mixture");
    }
  for (const double expected : {0.5, 1.0, 2.0})
    CHECK(std::count(pixels.begin(), pixels.end(), expected) == 1);
}

TEST_CASE("A negative stiffness in a materials file is exit 2", "[cli]") {
  const auto path = std::filesystem::temp_directory_path() / "mixlab-lab-neg.toml";
  std::ofstream(path)
      << "[matrix]\ndensity_kg_per_m3 = 2300.0\nkn_N_per_m = -2e8\nks_N_per_m = 2e8\n";
  const Run r = run("lab idt --specimen uniform:pixel_mm=4 --materials " + path.string());
  CHECK(r.code == 2);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("kn_N_per_m") != std::string::npos);
}

TEST_CASE("A specimen without a pixel size or with a bad one is exit 2 naming pixel_mm", "[cli]") {
  for (const std::string spec :
       {"uniform:phase=matrix", "uniform:pixel_mm=-1", "uniform:pixel_mm=x"}) {
    CAPTURE(spec);
    const Run r = run("lab idt --specimen " + spec + " --materials " + matrix);
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("pixel_mm") != std::string::npos);
  }
}

TEST_CASE("An unknown specimen kind, key or an unreadable image is exit 2", "[cli]") {
  for (const std::string spec : {"cube:pixel_mm=1", "uniform:pixel_mm=1,colour=red",
                                 "image:/nonexistent.png,pixel_mm=0.5"}) {
    CAPTURE(spec);
    const Run r = run("lab idt --specimen " + spec + " --materials " + matrix);
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
  }
}

TEST_CASE("Bad lab options are exit 2 naming the option", "[cli]") {
  const Run a =
      run("lab idt --specimen uniform:pixel_mm=4 --materials " + matrix + " --stop-fraction 1.5");
  CHECK(a.code == 2);
  CHECK(a.err.find("--stop-fraction") != std::string::npos);
  const Run b =
      run("lab idt --specimen uniform:pixel_mm=4 --materials " + matrix + " --rate-study 10,abc");
  CHECK(b.code == 2);
  CHECK(b.err.find("--rate-study") != std::string::npos);
}

TEST_CASE(
    "A bad velocity, step budget or damping of lab idt is exit 2 with one line naming the option, "
    "before the materials are read",
    "[cli]") {
  // The materials file does not exist: the loading options are refused before it is looked for.
  const std::string base = "lab idt --specimen uniform:pixel_mm=4 --materials /nonexistent.toml";
  for (const auto& [bad, option] : std::vector<std::pair<std::string, std::string>>{
           {" --velocity-mm-s 0", "--velocity-mm-s"},
           {" --velocity-mm-s -3", "--velocity-mm-s"},
           {" --max-steps 0", "--max-steps"},
           {" --damping 1.5", "--damping"},
           {" --fast-velocity-mm-s 10", "--fast-velocity-mm-s"}}) {
    CAPTURE(bad);
    const Run r = run(base + bad);
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find(option) != std::string::npos);
  }
}

TEST_CASE(
    "A bad velocity or step budget of bench lab, cracks and calibrate matrix is exit 2 with one "
    "line naming the option",
    "[cli]") {
  const std::vector<std::string> commands{
      "bench lab --pixel-mm 4 --lattice-steps 0 --quiet", "cracks --pixel-mm 2 --quiet --out out",
      "calibrate matrix --mixture Superpave-C --aggregate hard_limestone --aggregate-preset "
      "aggregate-hard_limestone --pixel-mm 4 --out out"};
  for (const std::string& command : commands)
    for (const auto& [bad, option] : std::vector<std::pair<std::string, std::string>>{
             {" --velocity-mm-s 0", "--velocity-mm-s"}, {" --max-steps 0", "--max-steps"}}) {
      CAPTURE(command, bad);
      const mixlab::test::ScratchDir scratch;
      const auto r = mixlab::test::run_mixlab(command + bad, scratch.path());
      CHECK(r.exit_code == 2);
      CHECK(lines(r.err) == 1);
      CHECK(r.err.find(option) != std::string::npos);
    }
}

TEST_CASE("The loading defaults lab idt shows are LabOptions' in mm/s", "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab("lab idt --help", scratch.path());
  REQUIRE(r.exit_code == 0);
  const mixlab::dem::lab::LabOptions o;
  for (const std::string& shown : {"--velocity-mm-s FLOAT=" + fmt_number(o.velocity * 1e3),
                                   "--max-steps UINT=" + std::to_string(o.max_steps),
                                   "--damping FLOAT=" + fmt_number(o.damping),
                                   "--stop-fraction FLOAT=" + fmt_number(o.stop_fraction),
                                   "--record-every UINT=" + std::to_string(o.record_every)}) {
    CAPTURE(shown);
    CHECK(r.out.find(shown) != std::string::npos);
  }
}

TEST_CASE(
    "A hold check fraction outside 0 to 1, with a rate study or with no held steps is "
    "exit 2 naming the option",
    "[cli]") {
  const std::string base = "lab brazilian --specimen uniform:pixel_mm=4 --materials " + matrix;
  for (const std::string bad :
       {" --hold-check 1.5", " --hold-check -0.1", " --hold-check 0.9 --hold-steps 0",
        " --hold-check 0.9 --rate-study 50,25"}) {
    CAPTURE(bad);
    const Run r = run(base + bad);
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("--hold-") != std::string::npos);
  }
}

TEST_CASE("A Brazilian test with --hold-check writes hold.csv and the hold's keys in --json",
          "[cli]") {
  const auto dir = std::filesystem::temp_directory_path() / "mixlab-lab-hold";
  const std::string cmd =
      std::string(MIXLAB_EXE) + " lab brazilian --specimen uniform:pixel_mm=4 " + "--materials " +
      matrix + " --no-stages --no-vtk --hold-check 0.95 " +
      "--hold-steps 200 --quiet --json --out " + dir.string() + " > " + (dir.string() + ".json");
  std::filesystem::create_directories(dir);
  REQUIRE(std::system(cmd.c_str()) == 0);
  // 200 held steps at the default 20 steps a record: the start record and 10 more.
  const std::string csv = mixlab::test::read_file((dir / "hold.csv").string());
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 1 + 10);
  const std::string text = mixlab::test::read_file(dir.string() + ".json");
  for (const char* key : {"\"hold_check\"", "\"holds\"", "\"start_load_N\"", "\"end_load_N\"",
                          "\"broken_during\"", "\"held_steps\""})
    CHECK(text.find(key) != std::string::npos);
}

TEST_CASE("A coarse IDT writes its outputs and --json has the scalar keys", "[cli]") {
  const auto dir = std::filesystem::temp_directory_path() / "mixlab-lab-ok";
  const std::string cmd = std::string(MIXLAB_EXE) + " lab idt --specimen uniform:pixel_mm=4 " +
                          "--materials " + matrix + " --quiet --json --out " + dir.string() +
                          " > " + (dir.string() + ".json");
  std::filesystem::create_directories(dir);
  REQUIRE(std::system(cmd.c_str()) == 0);
  for (const char* f : {"force_displacement.csv", "result.json", "run.json",
                        "contacts_case_I_peak.csv", "stage_case_I_peak.vtp", "final.vtp"})
    CHECK(std::filesystem::exists(dir / f));
  const std::string text = mixlab::test::read_file(dir.string() + ".json");
  for (const char* key :
       {"\"modulus_Pa\"", "\"peak_load_N\"", "\"strength_Pa\"", "\"steps\"", "\"wall_s\""})
    CHECK(text.find(key) != std::string::npos);
}

// `mixlab dem ucs` runs the lab's UCS protocol (dem/lab/protocol.h) on the square lattice; its
// check is the engine's analytic one, E = Kn/t, to the engine test's 0.5 %.
TEST_CASE(
    "dem ucs gives the lattice's Kn/t through the lab's protocol and writes the lab's records",
    "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const auto r =
      mixlab::test::run_mixlab("dem ucs --specimen lattice:nx=20,ny=20,pixel_mm=1 --materials " +
                                   data + "materials/lattice.toml --json --out out",
                               scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("expected_modulus_Pa").get<double>() == 1e8);
  CHECK(j.at("modulus_Pa").get<double>() == Approx(1e8).epsilon(0.005));
  CHECK(j.at("failed") == false);
  CHECK(j.at("bonds_broken") == 0);
  for (const char* f : {"force_displacement.csv", "final.vtp", "run.json", "stress_strain.svg"})
    CHECK(std::filesystem::exists(scratch.path() / "out" / f));
  const std::string csv = mixlab::test::read_file((scratch.path() / "out/force_displacement.csv"));
  CHECK(csv.rfind("step,time_s,displacement_mm,load_N,", 0) == 0);
}

TEST_CASE("An unknown IDT strip face or a safety not in 0 < s <= 1 is exit 2 naming the option",
          "[cli]") {
  const Run face =
      run("lab idt --specimen uniform:pixel_mm=4 --materials " + matrix + " --strip-face round");
  CHECK(face.code == 2);
  CHECK(lines(face.err) == 1);
  CHECK(face.err.find("--strip-face") != std::string::npos);
  const Run safety =
      run("lab idt --specimen uniform:pixel_mm=4 --materials " + matrix + " --safety 1.5");
  CHECK(safety.code == 2);
  CHECK(lines(safety.err) == 1);
  CHECK(safety.err.find("--safety") != std::string::npos);
}

TEST_CASE(
    "A preset run on a mixture at another pixel size than its calibration table's is noted "
    "on stderr and in run.json, and not at its own pixel size or on a one-phase specimen",
    "[cli]") {
  // mixture-hard_limestone.toml states its forces at 0.5 mm; the specimens are at 4 mm. A copy
  // stating 4 mm is the same model with nothing converted. The homogeneous matrix disk keeps its
  // strength under the conversion (docs/calibration.md "Presets and pixel size"), so it gets no
  // note. A few hundred steps suffice: the note comes before the run.
  const mixlab::test::ScratchDir files;
  const std::string mixture = data + "materials/presets/mixture-hard_limestone.toml";
  const auto own = files.path() / "own-pixel.toml";
  {
    std::string s = mixlab::test::read_file(mixture);
    const auto at = s.find("pixel_mm = 0.5");
    REQUIRE(at != std::string::npos);
    s.replace(at, 14, "pixel_mm = 4.0");
    std::ofstream(own) << s;
  }
  const std::string synthetic =
      "synthetic:gradation=" + data + "gradations/superpave-c.csv,pixel_mm=4,seed=7";
  struct Case {
    std::string specimen, materials;
    bool noted;
  };
  for (const Case& c : {Case{synthetic, mixture, true}, Case{synthetic, own.string(), false},
                        Case{"uniform:pixel_mm=4,phase=matrix", matrix, false}}) {
    CAPTURE(c.specimen, c.materials);
    const mixlab::test::ScratchDir scratch;
    const auto r = mixlab::test::run_mixlab("lab idt --specimen " + c.specimen + " --materials " +
                                                c.materials +
                                                " --max-steps 200 --no-stages --no-vtk --out out",
                                            scratch.path());
    REQUIRE(r.exit_code == 0);
    CHECK((r.err.find("note: ") != std::string::npos) == c.noted);
    REQUIRE(std::filesystem::exists(scratch.path() / "out" / "run.json"));
    const std::string run_json = mixlab::test::read_file(scratch.path() / "out" / "run.json");
    CHECK(run_json.find("\"materials_resolution\"") != std::string::npos);
    CHECK((run_json.find("a preset calibrated at this pixel size") != std::string::npos) ==
          c.noted);
  }
}

TEST_CASE(
    "The lab bench is the 0.5 mm Superpave-C IDT with the preset calibrated at 0.5 mm, at "
    "0.78125 mm/s and unconverted",
    "[cli]") {
  // What `mixlab bench lab` times must stay the reference case (docs/lab.md "Bench"): the synthetic
  // seed-7 specimen of 31 428 disks and 62 456 bonds (the counts docs/lab.md records for it), the
  // preset whose calibration table says 0.5 mm (so nothing is converted), and the rate where the
  // rate study found its peak converged.
  // 40 steps check the set-up only; an unfinished run is not judged against the 30 s target.
  const mixlab::test::ScratchDir scratch;
  const auto r =
      mixlab::test::run_mixlab("bench lab --max-steps 40 --json --quiet", scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc.at("disks") == 31428);
  CHECK(doc.at("bonds") == 62456);
  CHECK(doc.at("steps") == 40);
  CHECK(doc.at("outcome") == "max_steps");
  CHECK(doc.at("target_met").is_null());
  CHECK(doc.at("velocity_mm_per_s") == 0.78125);
  const std::string materials = doc.at("materials");
  CHECK(materials.ends_with("/mixture-hard_limestone-Superpave-C-0.5mm.toml"));
  CHECK(doc.at("materials_resolution").at("converted") == false);
  CHECK(doc.at("materials_resolution").at("calibrated_pixel_mm") == 0.5);
}

TEST_CASE("A rate study's JSON names its converged velocity, none with fewer than two slower rates",
          "[cli]") {
  // lab::read_rate_study (tested on recorded studies in test_protocol.cpp) behind the CLI: two
  // velocities leave the faster with one slower point, so nothing is read as converged, and the
  // rule is printed with the result. The homogeneous 2 mm disk runs each velocity in about a
  // second.
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "lab idt --specimen uniform:pixel_mm=2,phase=matrix --materials " + data +
          "materials/presets/matrix.toml --rate-study 400,200 --json --quiet --out out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc.at("rate_study").size() == 2);
  CHECK(doc.at("converged_velocity_mm_per_s").is_null());
  CHECK(doc.at("convergence_rule").get<std::string>().find("at least 2") != std::string::npos);
}

TEST_CASE("A rate study keeps velocities that differ in the ninth digit apart in its outputs",
          "[cli]") {
  // Repeating a run with the velocity changed in its ninth digit samples the path scatter of the
  // peak (docs/lab.md "Path scatter at one rate"); the CSV,
  // the JSON and the table must show the velocities as given (a table at 6 digits and a CSV at 9
  // would print both rows as "400"). 400 * (1 + 1e-9) = 400.0000004.
  const mixlab::test::ScratchDir scratch;
  const std::string cmd =
      "lab idt --specimen uniform:pixel_mm=2,phase=matrix --materials " + data +
      "materials/presets/matrix.toml --rate-study 400,400.0000004 --quiet --out out";
  const auto j = mixlab::test::run_mixlab(cmd + " --json", scratch.path());
  REQUIRE(j.exit_code == 0);
  const auto doc = nlohmann::json::parse(j.out);
  REQUIRE(doc.at("rate_study").size() == 2);
  CHECK(doc.at("rate_study")[0].at("velocity_mm_per_s").get<double>() == 400.0);
  CHECK(doc.at("rate_study")[1].at("velocity_mm_per_s").get<double>() == 400.0000004);
  std::ifstream csv(scratch.path() / "out" / "rate_study.csv");
  std::string header, row1, row2;
  std::getline(csv, header);
  std::getline(csv, row1);
  std::getline(csv, row2);
  CHECK(row1.rfind("400,", 0) == 0);
  CHECK(row2.rfind("400.0000004,", 0) == 0);
  const auto text = mixlab::test::run_mixlab(cmd, scratch.path());
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("400.0000004") != std::string::npos);
}

TEST_CASE(
    "At another pixel size the lab bench takes the Superpave-C preset calibrated nearest to it",
    "[cli]") {
  // resolve_materials("hard_limestone-Superpave-C", pixel) (apps/appkit/presets.h): the shipped
  // presets are calibrated at 0.5, 1 and 2 mm, and the nearest on a log scale is taken, so the
  // boundaries lie at the geometric means (0.707 and 1.414 mm). 1 mm takes the 1 mm
  // preset unconverted; 4 mm takes the 2 mm preset, converted. 40 steps check the set-up only.
  struct Case {
    std::string pixel_mm, preset;
    bool converted;
  };
  const Case c = GENERATE(Case{"1", "/mixture-hard_limestone-Superpave-C-1mm.toml", false},
                          Case{"1.3", "/mixture-hard_limestone-Superpave-C-1mm.toml", true},
                          Case{"4", "/mixture-hard_limestone-Superpave-C.toml", true});
  CAPTURE(c.pixel_mm);
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "bench lab --pixel-mm " + c.pixel_mm + " --max-steps 40 --json --quiet", scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc.at("materials").get<std::string>().ends_with(c.preset));
  CHECK(doc.at("materials_resolution").at("converted") == c.converted);
}

namespace {

// `lab idt` on the seed-7 CMHB-C specimen with its design volumetrics (data/gradations/
// volumetrics.csv) at pixel_mm, with a shipped preset and velocity; the run must go past its peak.
// Returns the --json strength in Pa.
double cmhb_c_idt_strength(const std::string& pixel_mm, const std::string& preset,
                           const std::string& velocity_mm_s) {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "lab idt --specimen synthetic:gradation=" + data + "gradations/cmhb-c.csv,pixel_mm=" +
          pixel_mm + ",seed=7,area_fraction=0.605,void_fraction=0.04 --materials " + data +
          "materials/presets/" + preset + " --velocity-mm-s " + velocity_mm_s +
          " --max-steps 1500000 --no-stages --no-vtk --json --quiet --out out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc.at("outcome") == "post_peak_drop");
  return doc.at("strength_Pa").get<double>();
}

}  // namespace

TEST_CASE("The 0.5 mm CMHB-C preset gives the IDT strength of table 3.3 within 2 % at 6.25 mm/s",
          "[cli][slow]") {
  // data/materials/presets/mixture-hard_limestone-CMHB-C-0.5mm.toml was calibrated by the command
  // in its header on this specimen (the design volumetrics of data/gradations/volumetrics.csv) to
  // 731 kPa (seed table 3.3) with `calibrate matrix`'s 2 % tolerance; it recorded 722.0 kPa.
  // About 4.5 min (783 820 steps to 70 % post-peak; lab idt with these options gives 721.957 kPa,
  // the bits the calibration recorded). This checks the calibration's record at its own rate, not
  // a quasi-static strength: at 0.78125 mm/s the preset gives 682.5 kPa, and 736.2 /
  // 736.0 kPa with the velocity changed in its ninth digit (docs/lab.md "Path scatter at
  // one rate").
  const double strength =
      cmhb_c_idt_strength("0.5", "mixture-hard_limestone-CMHB-C-0.5mm.toml", "6.25");
  CHECK(std::abs(strength / 731e3 - 1.0) < 0.02);
}

TEST_CASE("The 1 mm CMHB-C preset gives the IDT strength its calibration recorded at 3.125 mm/s",
          "[cli][slow]") {
  // data/materials/presets/mixture-hard_limestone-CMHB-C-1mm.toml was calibrated by
  // the command in its header on this specimen at 3.125 mm/s, on the 1 mm hard limestone
  // aggregate; its comments record 744.482 kPa (six digits, hence 1e-5), within 2 % of table
  // 3.3's 731 kPa. `lab idt ... --rate-study 6.25,3.125,1.5625` gave 5.8929 / 5.8471 / 5.8223 kN
  // (-0.8 %, -0.4 %; docs/calibration.md "Shipped presets"). About 1.5 min (361 960 steps).
  const double strength =
      cmhb_c_idt_strength("1", "mixture-hard_limestone-CMHB-C-1mm.toml", "3.125");
  CHECK(strength == Approx(744.482e3).epsilon(1e-5));
  CHECK(std::abs(strength / 731e3 - 1.0) < 0.02);
}

namespace {

// `lab idt` at 2 mm on the default specimen of a particle-convention preset (seed 1, the design
// volumetrics of data/gradations/volumetrics.csv, touch as in the preset's header) at the
// presets' calibration rate; the --json document.
nlohmann::json particle_idt(const std::string& gradation, const std::string& volumetrics,
                            const std::string& preset) {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "lab idt --specimen synthetic:gradation=" + data + "gradations/" + gradation +
          ".csv,pixel_mm=2,seed=1," + volumetrics + " --materials " + preset +
          " --velocity-mm-s 3.125 --max-steps 1500000 --threads 1 --no-vtk --json --quiet --out "
          "out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(r.out);
}

std::size_t aa_breaks_at_peak(const nlohmann::json& doc) {
  return doc.at("failure_at_peak").at("by_type").at("AA").at("total").get<std::size_t>();
}

}  // namespace

TEST_CASE(
    "In the particle convention aggregates crack before the IDT peak, soft limestone most "
    "and gravel least",
    "[cli][slow]") {
  // The presets were calibrated by the commands in their headers to seed table 3.3 within 2 %;
  // the strengths are those the calibrations recorded (regression pins, 4 digits), the AA counts
  // measured with these commands (docs/mixture-model.md): hard limestone 17, soft limestone 74,
  // gravel 1 AA bonds broken at the peak. About 1 min for the three runs.
  const std::string dense = "area_fraction=0.45,void_fraction=0.04,touch=0.5";
  const auto hard = particle_idt("superpave-c", dense, "hard_limestone-Superpave-C-particle");
  const auto soft = particle_idt("superpave-c", dense, "soft_limestone-Superpave-C-particle");
  const auto gravel = particle_idt("superpave-c", dense, "gravel-Superpave-C-particle");
  CHECK(hard.at("strength_Pa").get<double>() == Approx(815.1e3).epsilon(1e-4));
  CHECK(std::abs(hard.at("strength_Pa").get<double>() / 827e3 - 1.0) < 0.02);
  CHECK(std::abs(soft.at("strength_Pa").get<double>() / 862e3 - 1.0) < 0.02);
  CHECK(std::abs(gravel.at("strength_Pa").get<double>() / 1262e3 - 1.0) < 0.02);
  CHECK(aa_breaks_at_peak(hard) > 0);
  CHECK(aa_breaks_at_peak(soft) > aa_breaks_at_peak(hard));
  CHECK(aa_breaks_at_peak(gravel) < aa_breaks_at_peak(hard));
}

TEST_CASE("In the cores convention no aggregate bond breaks before the IDT peak", "[cli][slow]") {
  // The rock-core preset (AA bonds 1860 N at 2 mm) on the same specimen without and with
  // stone-on-stone contacts: 0 AA breaks at the peak in both (docs/mixture-model.md), where the
  // largest AA contact force at the peak is 40 % of the AA strength with contacts.
  for (const std::string touch : {"0", "1"}) {
    CAPTURE(touch);
    const auto doc =
        particle_idt("superpave-c", "area_fraction=0.45,void_fraction=0.04,touch=" + touch,
                     "hard_limestone-Superpave-C");
    CHECK(aa_breaks_at_peak(doc) == 0);
  }
}

TEST_CASE(
    "In the shares convention the hard-limestone Superpave-C IDT cracks as the seed's at its "
    "peak",
    "[cli][slow]") {
  // data/materials/presets/mixture-hard_limestone-Superpave-C-shares.toml: AA bonds 2 x the
  // particle convention's, AM = 1.5 MM, calibrated by the command in its header to table 3.3's
  // 827 kPa (it recorded 841.5 kPa, a regression pin to 4 digits). The seed's shares of the
  // broken bonds at the peak (data/seed-tables/table_6_hard_limestone_crack_split_pct.csv):
  // matrix 57, interface 39, aggregate 3 %. Measured with this command: 24 MM, 16 AM, 1 AA of 41.
  // Tolerance 10 percentage points, about four of the 41 breaks. About 25 s.
  const auto doc = particle_idt("superpave-c", "area_fraction=0.45,void_fraction=0.04,touch=0.5",
                                "hard_limestone-Superpave-C-shares");
  CHECK(doc.at("strength_Pa").get<double>() == Approx(841.5e3).epsilon(1e-4));
  CHECK(std::abs(doc.at("strength_Pa").get<double>() / 827e3 - 1.0) < 0.02);
  const auto& by_type = doc.at("failure_at_peak").at("by_type");
  const double mm = by_type.at("MM").at("total").get<double>();
  const double am = by_type.at("AM").at("total").get<double>();
  const double aa = by_type.at("AA").at("total").get<double>();
  const double all = mm + am + aa;
  REQUIRE(all > 0.0);
  CHECK(std::abs(100.0 * mm / all - 57.0) <= 10.0);
  CHECK(std::abs(100.0 * am / all - 39.0) <= 10.0);
  CHECK(aa > 0.0);
  CHECK(100.0 * aa / all <= 10.0);
}

// The documented lattice UCS (docs/lab.md) at the default rate: the lattice shatters after its
// peak. Its rise is long, so the stop rule's confirm_fraction (a quarter of the records up to the
// peak) asks for more records below 70 % of the peak than the pieces stay together; the
// Simulation's instability check then fires. After confirm_records records below the stop
// fraction that is the failure the rule was confirming: the run ends as post_peak_drop.
TEST_CASE("a lattice UCS whose pieces fly apart after the drop ends as post_peak_drop",
          "[cli][dem]") {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "lab ucs --specimen lattice:nx=20,ny=40,pixel_mm=1 --materials " + data +
          "materials/lattice.toml --no-stages --threads 1 --quiet --json",
      scratch.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("outcome") == "post_peak_drop");
  CHECK(j.at("peak_load_N").get<double>() > 0.0);
  CHECK(j.at("steps").get<std::size_t>() < 400000);  // ended before the step budget
  // Every bond broken: the specimen did come apart.
  CHECK(j.at("failure_at_end").at("broken").at("total") ==
        j.at("failure_at_end").at("initial_bonds").at("MM"));
}
