#include "mixlab/dem/specimen/raster.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

std::string_view to_string(Phase phase) {
  switch (phase) {
    case Phase::outside:
      return "outside";
    case Phase::air_void:
      return "void";
    case Phase::matrix:
      return "matrix";
    case Phase::aggregate:
      return "aggregate";
  }
  return "unknown";
}

namespace {

void check_raster_arguments(int width, int height, double pixel_size_m, std::size_t count) {
  if (width <= 0 || height <= 0) {
    throw SpecimenInputError("Raster: width x height is " + std::to_string(width) + " x " +
                             std::to_string(height) + ", but both must be > 0");
  }
  if (!std::isfinite(pixel_size_m) || pixel_size_m <= 0.0) {
    throw SpecimenInputError(detail::message("Raster: pixel_size_m is ", pixel_size_m,
                                             " m, but must be finite and > 0"));
  }
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (count != expected) {
    throw SpecimenInputError("Raster: phases has " + std::to_string(count) + " entries, but " +
                             std::to_string(width) + " x " + std::to_string(height) + " = " +
                             std::to_string(expected) + " were expected");
  }
}

}  // namespace

Raster::Raster(int width, int height, double pixel_size_m, std::vector<Phase> phases)
    : width_(width), height_(height), pixel_size_m_(pixel_size_m), phases_(std::move(phases)) {
  check_raster_arguments(width, height, pixel_size_m, phases_.size());
  std::vector<std::int32_t> labels(phases_.size(), 0);
  for (std::size_t i = 0; i < phases_.size(); ++i)
    if (phases_[i] == Phase::aggregate) labels[i] = 1;
  grains_ = label_components(width_, height_, labels, &grain_count_);
}

Raster::Raster(int width, int height, double pixel_size_m, std::vector<Phase> phases,
               const std::vector<std::int32_t>& labels)
    : width_(width), height_(height), pixel_size_m_(pixel_size_m), phases_(std::move(phases)) {
  check_raster_arguments(width, height, pixel_size_m, phases_.size());
  if (labels.size() != phases_.size())
    throw SpecimenInputError("Raster: labels has " + std::to_string(labels.size()) +
                             " entries, but the raster has " + std::to_string(phases_.size()));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if ((phases_[i] == Phase::aggregate) != (labels[i] > 0))
      throw SpecimenInputError("Raster: pixel " + std::to_string(i) + " is " +
                               std::string(to_string(phases_[i])) + " with grain label " +
                               std::to_string(labels[i]) +
                               ", but aggregate pixels need a label > 0 and others 0");
  }
  grains_ = label_components(width_, height_, labels, &grain_count_);
}

std::vector<std::int32_t> label_components(int width, int height,
                                           const std::vector<std::int32_t>& labels, int* count) {
  std::vector<std::int32_t> ids(labels.size(), 0);
  std::int32_t next = 0;
  std::vector<std::size_t> stack;
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t start = 0; start < labels.size(); ++start) {
    if (labels[start] == 0 || ids[start] != 0) continue;
    ids[start] = ++next;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int col = static_cast<int>(i % w);
      const int row = static_cast<int>(i / w);
      const int nb[4][2] = {{col - 1, row}, {col + 1, row}, {col, row - 1}, {col, row + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= width || q[1] >= height) continue;
        const std::size_t j = static_cast<std::size_t>(q[1]) * w + static_cast<std::size_t>(q[0]);
        if (ids[j] == 0 && labels[j] == labels[start]) {
          ids[j] = next;
          stack.push_back(j);
        }
      }
    }
  }
  if (count) *count = next;
  return ids;
}

GrainContacts grain_contacts(const Raster& raster) {
  GrainContacts out;
  out.contacts.assign(static_cast<std::size_t>(raster.grain_count()), 0);
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  const auto edge = [&](std::int32_t a, std::int32_t b) {
    if (a == 0 || b == 0 || a == b) return;
    ++out.contact_edges;
    pairs.emplace_back(std::min(a, b), std::max(a, b));
  };
  for (int row = 0; row < raster.height(); ++row) {
    for (int col = 0; col < raster.width(); ++col) {
      const std::int32_t g = raster.grain(col, row);
      if (col + 1 < raster.width()) edge(g, raster.grain(col + 1, row));
      if (row + 1 < raster.height()) edge(g, raster.grain(col, row + 1));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  out.touching_pairs = pairs.size();
  for (const auto& [a, b] : pairs) {
    ++out.contacts[static_cast<std::size_t>(a - 1)];
    ++out.contacts[static_cast<std::size_t>(b - 1)];
  }
  out.contact_length_m = static_cast<double>(out.contact_edges) * raster.pixel_size_m();
  return out;
}

double GrainContacts::mean_contacts(const std::vector<bool>& counted) const {
  std::size_t n = 0;
  double sum = 0.0;
  for (std::size_t k = 0; k < contacts.size() && k < counted.size(); ++k) {
    if (!counted[k]) continue;
    ++n;
    sum += contacts[k];
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

double PhaseCounts::aggregate_fraction() const {
  return inside() == 0 ? 0.0 : static_cast<double>(aggregate) / static_cast<double>(inside());
}

double PhaseCounts::void_fraction() const {
  return inside() == 0 ? 0.0 : static_cast<double>(air_void) / static_cast<double>(inside());
}

PhaseCounts count_phases(const Raster& raster) {
  PhaseCounts counts;
  for (const Phase phase : raster.phases()) {
    switch (phase) {
      case Phase::outside:
        ++counts.outside;
        break;
      case Phase::air_void:
        ++counts.air_void;
        break;
      case Phase::matrix:
        ++counts.matrix;
        break;
      case Phase::aggregate:
        ++counts.aggregate;
        break;
    }
  }
  return counts;
}

std::vector<GrainSize> grain_sizes(const Raster& raster) {
  std::vector<GrainSize> sizes(static_cast<std::size_t>(raster.grain_count()));
  for (std::size_t i = 0; i < sizes.size(); ++i) sizes[i].grain = static_cast<std::int32_t>(i + 1);
  for (const std::int32_t grain : raster.grains()) {
    if (grain > 0) ++sizes[static_cast<std::size_t>(grain - 1)].pixels;
  }
  for (auto& size : sizes) {
    size.area_m2 = static_cast<double>(size.pixels) * raster.pixel_area_m2();
    size.equivalent_diameter_m = std::sqrt(4.0 * size.area_m2 / std::numbers::pi);
  }
  return sizes;
}

std::vector<DiskSeed> disk_seeds(const Raster& raster) {
  std::vector<DiskSeed> seeds;
  const double p = raster.pixel_size_m();
  const double half_width = 0.5 * raster.width();
  const double half_height = 0.5 * raster.height();
  for (int row = 0; row < raster.height(); ++row) {
    for (int col = 0; col < raster.width(); ++col) {
      const Phase phase = raster.phase(col, row);
      if (phase != Phase::aggregate && phase != Phase::matrix) continue;
      seeds.push_back({(col + 0.5 - half_width) * p, (half_height - row - 0.5) * p, 0.5 * p, phase,
                       raster.grain(col, row)});
    }
  }
  return seeds;
}

}  // namespace mixlab::dem::specimen
