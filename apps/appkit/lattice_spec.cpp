#include "appkit/lattice_spec.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "appkit/key_values.h"
#include "appkit/limits.h"
#include "mixlab/dem/types.h"

namespace mixlab::apps {
namespace {

std::size_t lattice_disks(const KeyValues& kv, const std::string& option, const std::string& key) {
  const double n = kv.number(key);
  if (n != std::floor(n) || n < static_cast<double>(kMinLatticeDisks) ||
      n > static_cast<double>(kMaxLatticeDisks))
    throw std::invalid_argument(fmt::format("{}: {} is '{}', but must be a whole number in {}..{}",
                                            option, key, kv.text(key), kMinLatticeDisks,
                                            kMaxLatticeDisks));
  return static_cast<std::size_t>(n);
}

}  // namespace

dem::LatticeSpec parse_lattice_spec(const std::string& option, const std::string& text) {
  const std::string prefix = "lattice:";
  if (text.rfind(prefix, 0) != 0)
    throw std::invalid_argument(fmt::format(
        "{} '{}' is not lattice:nx=N,ny=N,pixel_mm=P[,phase=matrix|aggregate]", option, text));
  const std::string where = option + " lattice";
  const KeyValues kv =
      parse_key_values(where, text.substr(prefix.size()), {"nx", "ny", "pixel_mm", "phase"});
  dem::LatticeSpec spec;
  spec.nx = lattice_disks(kv, where, "nx");
  spec.ny = lattice_disks(kv, where, "ny");
  const double pixel_mm = kv.number("pixel_mm");
  if (!(pixel_mm > 0.0))
    throw std::invalid_argument(
        fmt::format("{}: pixel_mm is {}, but must be > 0", where, kv.text("pixel_mm")));
  spec.spacing = pixel_mm * 1e-3;
  const std::string phase = kv.text_or("phase", "matrix");
  if (phase != "matrix" && phase != "aggregate")
    throw std::invalid_argument(
        fmt::format("{}: phase is '{}', but must be matrix or aggregate", where, phase));
  spec.phase = dem::parse_phase(phase);
  check_specimen_size(
      option + " " + text,
      estimate_specimen(static_cast<double>(spec.nx), static_cast<double>(spec.ny), 1.0, true));
  return spec;
}

}  // namespace mixlab::apps
