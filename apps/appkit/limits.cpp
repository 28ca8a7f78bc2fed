#include "appkit/limits.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

#include "appkit/number_text.h"

namespace mixlab::apps {
namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

// MemAvailable in bytes, or 0 when /proc/meminfo does not have it.
double mem_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return 0.0;
}

std::string count_text(double n) {
  if (n < 1e6) return fmt::format("{:.0f}", n);
  return fmt::format("{:.3g}", n);
}

}  // namespace

std::string bytes_text(double bytes) {
  if (bytes >= kGiB) return fmt::format("{:.3g} GiB", bytes / kGiB);
  return fmt::format("{:.3g} MiB", bytes / (1024.0 * 1024.0));
}

MemoryLimit memory_limit() {
  if (const char* env = std::getenv("MIXLAB_MEMORY_LIMIT_GB"); env != nullptr && *env != '\0') {
    const auto gb = parse_finite_number(env);
    if (!gb || !(*gb > 0.0))
      throw std::invalid_argument(
          fmt::format("MIXLAB_MEMORY_LIMIT_GB is '{}', but must be a number of GiB > 0", env));
    return {*gb * kGiB, fmt::format("MIXLAB_MEMORY_LIMIT_GB={}", env)};
  }
  if (const double available = mem_available(); available > 0.0)
    return {0.5 * available, fmt::format("half of MemAvailable {}", bytes_text(available))};
  const double physical =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  return {0.5 * physical, fmt::format("half of the physical memory {}", bytes_text(physical))};
}

SpecimenEstimate estimate_specimen(double width_px, double height_px, double inside_fraction,
                                   bool dem) {
  SpecimenEstimate e;
  e.pixels = width_px * height_px;
  e.disks = e.pixels * inside_fraction;
  e.bonds = 2.0 * e.disks;
  e.bytes = kBaseBytes + (dem ? kDemBytesPerDisk * e.disks : kRasterBytesPerPixel * e.pixels);
  return e;
}

void check_specimen_size(const std::string& what, const SpecimenEstimate& e) {
  if (e.disks > kMaxDisks)
    throw std::invalid_argument(fmt::format(
        "{}: about {} disks and {} bonds, above the engine's cap of {} disks (32-bit contact "
        "indices); use a larger pixel size",
        what, count_text(e.disks), count_text(e.bonds), count_text(kMaxDisks)));
  const MemoryLimit limit = memory_limit();
  if (e.bytes > limit.bytes)
    throw std::invalid_argument(fmt::format(
        "{}: about {} disks and {} bonds need about {}, above the memory limit of {} ({}; set "
        "MIXLAB_MEMORY_LIMIT_GB to change it); use a larger pixel size",
        what, count_text(e.disks), count_text(e.bonds), bytes_text(e.bytes),
        bytes_text(limit.bytes), limit.source));
}

void check_count(const std::string& what, double count, double cap, const std::string& counted,
                 const std::string& why) {
  if (count > cap)
    throw std::invalid_argument(fmt::format("{}: {} {}, above the limit of {} ({})", what,
                                            count_text(count), counted, count_text(cap), why));
}

}  // namespace mixlab::apps
