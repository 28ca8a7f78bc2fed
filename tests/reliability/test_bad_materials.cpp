// Hostile TOML for the materials file (dem/include/mixlab/dem/materials.h), checked on the
// library, which every command that takes --materials calls: each bad file throws DemInputError
// (the CLI's exit code 2) with a one-line message that names the file and the key.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "mixlab/dem/errors.h"
#include "mixlab/dem/materials.h"

using mixlab::test::data_file;

namespace {

std::string shipped_lattice() {
  std::ifstream in(data_file("materials/lattice.toml"), std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The shipped file with one substitution (which must apply: the table is about that one change).
std::string with(const std::string& from, const std::string& to) {
  std::string text = shipped_lattice();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

struct BadToml {
  const char* name;
  std::string from, to;
  const char* mention;
};

std::vector<BadToml> bad_toml_table() {
  return {
      {"unknown key", "ks_N_per_m = 2.0e8", "ks_N_per_m = 2.0e8\ncolour = 3", "matrix.colour"},
      {"unknown table", "[wall]", "[walls]", "unknown table"},
      {"key without unit", "kn_N_per_m = 2.0e8", "kn = 2.0e8", "write kn_N_per_m"},
      {"wrong type (string)", "kn_N_per_m = 2.0e8", "kn_N_per_m = \"2.0e8\"", "expected a number"},
      {"wrong type (boolean)", "bond_normal_N = 100.0", "bond_normal_N = true",
       "expected a number"},
      {"wrong type (array)", "density_kg_per_m3 = 2400.0", "density_kg_per_m3 = [2400.0]",
       "expected a number"},
      {"table where a value belongs", "[wall]", "[wall.kn_N_per_m]\n[wall2]", "wall"},
      {"negative stiffness", "kn_N_per_m = 2.0e8", "kn_N_per_m = -2.0e8", "must be > 0"},
      {"zero stiffness", "kn_N_per_m = 2.0e8", "kn_N_per_m = 0.0", "must be > 0"},
      {"zero density", "density_kg_per_m3 = 2400.0", "density_kg_per_m3 = 0", "must be > 0"},
      {"negative bond strength", "bond_normal_N = 100.0", "bond_normal_N = -100.0", "must be >= 0"},
      {"negative friction", "friction_coefficient = 0.0 ", "friction_coefficient = -0.1 ",
       "must be >= 0"},
      {"NaN value", "kn_N_per_m = 2.0e8", "kn_N_per_m = nan", "must be > 0"},
      {"infinite value", "bond_shear_N = 400.0", "bond_shear_N = inf", "must be >= 0"},
      {"missing key", "bond_shear_N = 80.0", "", "missing key bond_shear_N"},
      {"the same quantity twice", "bond_normal_N = 400.0",
       "bond_normal_N = 400.0\nbond_normal_kN = 0.4", "given twice"},
      {"not TOML", "[matrix]", "[matrix", "line"},
      {"duplicate key (TOML error)", "ks_N_per_m = 2.0e8", "ks_N_per_m = 2.0e8\nks_N_per_m = 3e8",
       "line"},
      // Absurd but positive: a density of 2.7 is 2.7 g/cm^3 written in kg/m^3 (1000x too light),
      // and a friction coefficient of 500 is no material. The format states units in the key so
      // that such slips are caught; a plausibility range must refuse them.
      {"absurd density (g/cm^3 in a kg/m^3 key)", "density_kg_per_m3 = 2700.0",
       "density_kg_per_m3 = 2.7", "density_kg_per_m3"},
      {"absurd friction coefficient", "friction_coefficient = 0.5\nbond_normal_N = 400.0",
       "friction_coefficient = 500\nbond_normal_N = 400.0", "friction_coefficient"},
  };
}

}  // namespace

TEST_CASE("the shipped lattice materials file parses (the base of the bad-TOML table)",
          "[dem][reliability]") {
  const auto m = mixlab::dem::parse_materials(shipped_lattice(), "lattice.toml");
  CHECK(m.phase[0].present);
  CHECK(m.phase[1].present);
}

TEST_CASE("every bad materials file of the table throws DemInputError with one line naming the key",
          "[dem][reliability]") {
  const auto table = bad_toml_table();
  const auto& row = table[static_cast<std::size_t>(GENERATE(range(0, 20)))];
  CAPTURE(row.name);
  const std::string text = with(row.from, row.to);
  std::string message;
  try {
    (void)mixlab::dem::parse_materials(text, "bad.toml");
    FAIL_CHECK("parse_materials accepted the file");
  } catch (const mixlab::dem::DemInputError& e) {
    message = e.what();
  }
  CAPTURE(message);
  CHECK(message.rfind("bad.toml: ", 0) == 0);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(message.find(row.mention) != std::string::npos);
}
