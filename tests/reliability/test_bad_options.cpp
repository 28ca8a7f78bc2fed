// Conflicting and out-of-range options: every one gives one error line, exit code 2,
// nothing on stdout and no --out folder with files.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "cli_runner.h"
#include "refusal.h"

using mixlab::test::data_file;
using mixlab::test::require_clean_refusal;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;

namespace {

struct BadOptions {
  std::string
      args;  // after `mixlab`; {glass}, {slice}, {gradation}, {mixture}, {aggregate}: see expand()
  const char* mention;  // the option the error line must name
};

std::string expand(std::string args) {
  const std::vector<std::pair<std::string, std::string>> files{
      {"{glass}", data_file("reference-datasets/glass_fibre_1p5cm_smith_naylor.csv").string()},
      {"{slice}", data_file("images/ct-like-cmhb-c-seed7-0.5mm.png").string()},
      {"{gradation}", data_file("gradations/superpave-c.csv").string()},
      {"{mixture}", data_file("materials/presets/mixture-hard_limestone.toml").string()},
      {"{aggregate}", data_file("materials/presets/aggregate-hard_limestone.toml").string()}};
  for (const auto& [key, path] : files)
    for (auto at = args.find(key); at != std::string::npos; at = args.find(key))
      args.replace(at, key.size(), "'" + path + "'");
  return args;
}

const std::string kCrush =
    "crush --force-pdf a=2.03,b=64,c=24,d=49 --strength normal:mean=149,sd=60 ";

std::vector<BadOptions> bad_options_table() {
  return {
      // fit
      {"fit {glass} --column strength --bins 1", "--bins"},
      {"fit {glass} --column strength --bins 8 --binning r", "--bins"},
      {"fit {glass} --column strength --alpha 2", "--alpha"},
      {"fit {glass} --column strength --dist normal,bogus", "bogus"},
      {"fit {glass} --column strength --method bogus", "bogus"},
      {"fit {glass} --column strength --rank-by bogus", "bogus"},
      {"fit {glass} --column strength --bootstrap -5", "--bootstrap"},
      {"fit {glass} --column nosuchcolumn", "nosuchcolumn"},
      {"fit {glass} --column strength --group nosuchcolumn", "nosuchcolumn"},
      // forcefit
      {"forcefit {glass} --column strength --bins -3", "--bins"},
      {"forcefit {glass} --column strength --bins 1", "--bins"},
      {"forcefit {glass} --column strength --method bogus", "bogus"},
      // crush
      {kCrush + "--fbar -1", "--fbar"},
      {kCrush + "--fbar 0", "--fbar"},
      {kCrush + "--fbar 100:10:5", "--fbar"},
      {kCrush + "--fbar 10:100:0", "--fbar"},
      {kCrush + "--fbar 1:1e9:1e-3", "--fbar"},
      {kCrush + "--fbar nan", "--fbar"},
      {kCrush + "--strength-range 300,100", "--strength-range"},
      {kCrush + "--tol 0", "--tol"},
      {kCrush + "--levels 1.5", "--levels"},
      {kCrush + "--contacts-per-grain -2", "--contacts-per-grain"},
      {"crush --strength normal:mean=149,sd=60", "--force-pdf"},
      {"crush --force-pdf a=2.03,b=64,c=24,d=49 --strength normal:mean=149,sd=-60", "sd"},
      {"crush --force-pdf a=2.03,b=64,c=24,d=49,e=1 --strength normal:mean=149,sd=60", "e"},
      // specimen
      {"specimen --image {slice} --pixel-mm 0", "--pixel-mm"},
      {"specimen --image {slice} --pixel-mm -0.5", "--pixel-mm"},
      {"specimen --image {slice} --pixel-mm nan", "--pixel-mm"},
      {"specimen --image {slice} --pixel-mm 0.5 --threshold 300", "--threshold"},
      {"specimen --image {slice} --pixel-mm 0.5 --threshold 200,100", "--threshold"},
      {"specimen --image {slice} --pixel-mm 0.5 --threshold otsu4", "--threshold"},
      {"specimen --image {slice} --pixel-mm 0.5 --geometry disk150", "--geometry"},
      // The slice is about 224 pixels across: at 0.05 mm that is 11 mm, less than a 100 mm disk.
      {"specimen --image {slice} --pixel-mm 0.05 --geometry disk100", "--pixel-mm"},
      {"specimen --image {slice} --pixel-mm 0.5 --ct-like", "--ct-like"},
      {"specimen --gradation {gradation} --pixel-mm 0.5 --area-fraction 1.5", "--area-fraction"},
      {"specimen --gradation {gradation} --pixel-mm 0.5 --cutoff-mm -1", "--cutoff-mm"},
      {"specimen --pixel-mm 0.5", "--image"},
      {"specimen --gradation {gradation} --pixel-mm 0.5 --void-fraction 0.9", "--void-fraction"},
      {"specimen --gradation {gradation} --pixel-mm 0.5 --void-fraction -0.1", "--void-fraction"},
      // lab: the synthetic specimen's void keys
      {"lab idt --materials {mixture} --specimen "
       "synthetic:gradation={gradation},pixel_mm=2,void_fraction=0.9",
       "void_fraction"},
      {"lab idt --materials {mixture} --specimen "
       "synthetic:gradation={gradation},pixel_mm=2,void_fraction=abc",
       "void_fraction"},
      {"lab idt --materials {mixture} --specimen "
       "synthetic:gradation={gradation},pixel_mm=2,void_fraction=0.1,"
       "void_placement=foam",
       "void_placement"},
      // lab: the quiet-interval rate must be faster than the converged one, and quiet for >= 1 step
      {"lab idt --materials {mixture} --specimen synthetic:gradation={gradation},pixel_mm=2 "
       "--velocity-mm-s 6.25 --fast-velocity-mm-s 5",
       "--fast-velocity-mm-s"},
      {"lab idt --materials {mixture} --specimen synthetic:gradation={gradation},pixel_mm=2 "
       "--fast-velocity-mm-s 100 --quiet-steps 0",
       "--quiet-steps"},
      // calibrate cores: an empty seed list is not seed 0 (CLI11 read '' as 0)
      {"calibrate cores --materials {aggregate} --seeds ''", "--seeds"},
  };
}

}  // namespace

TEST_CASE("every conflicting or out-of-range option of the table is refused cleanly",
          "[cli][reliability]") {
  const auto table = bad_options_table();
  const auto& row = table[static_cast<std::size_t>(
      GENERATE(range(0, static_cast<int>(bad_options_table().size()))))];
  const std::string args = expand(row.args) + " --out out";
  CAPTURE(args);
  ScratchDir dir;
  const auto r = run_mixlab(args, dir.path());
  require_clean_refusal(r, dir.path() / "out", row.mention);
}

// `dem ucs` and `lab ucs` read --specimen lattice:... through one parser (appkit/lattice_spec.h):
// a text one refuses the other refuses in the same words, with one rule for repeated keys and one
// range for nx and ny.
TEST_CASE("dem ucs and lab ucs refuse the same bad lattice spec with the same one line",
          "[cli][reliability]") {
  const std::string lattice = data_file("materials/lattice.toml").string();
  const auto spec =
      GENERATE(as<std::string>{}, "lattice:nx=10,ny=10,nx=12,pixel_mm=1",
               "lattice:nx=1,ny=10,pixel_mm=1", "lattice:nx=10,ny=100001,pixel_mm=1",
               "lattice:nx=10,ny=10,pixel_mm=1,nz=2", "lattice:nx=10,ny=10,pixel_mm",
               "lattice:nx=10,ny=10,pixel_mm=nan", "lattice:nx=100000,ny=100000,pixel_mm=1");
  CAPTURE(spec);
  ScratchDir dir;
  const std::string tail = " --materials '" + lattice + "' --specimen '" + spec + "' --out out";
  const auto dem = run_mixlab("dem ucs" + tail, dir.path());
  const auto lab = run_mixlab("lab ucs" + tail, dir.path());
  require_clean_refusal(dem, dir.path() / "out", "--specimen");
  require_clean_refusal(lab, dir.path() / "out", "--specimen");
  CHECK(dem.err == lab.err);
}
