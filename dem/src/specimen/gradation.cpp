#include "mixlab/dem/specimen/gradation.h"

#include <cmath>
#include <string>

#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

using detail::message;

Gradation::Gradation(std::vector<double> sieve_m, std::vector<double> percent_passing)
    : sieve_m_(std::move(sieve_m)), percent_passing_(std::move(percent_passing)) {
  if (sieve_m_.size() != percent_passing_.size()) {
    throw SpecimenInputError(message("Gradation: ", sieve_m_.size(), " sieve sizes but ",
                                     percent_passing_.size(),
                                     " percents passing; one percent per sieve is needed"));
  }
  if (sieve_m_.size() < 2) {
    throw SpecimenInputError(
        message("Gradation: ", sieve_m_.size(), " sieve(s), but at least 2 are needed"));
  }
  for (std::size_t i = 0; i < sieve_m_.size(); ++i) {
    const double s = sieve_m_[i];
    const double p = percent_passing_[i];
    if (!std::isfinite(s) || s <= 0.0) {
      throw SpecimenInputError(message("Gradation: sieve ", i + 1, " (data row ", i + 1, ") is ",
                                       s * 1e3, " mm, but sizes must be > 0"));
    }
    if (!std::isfinite(p) || p < 0.0 || p > 100.0) {
      throw SpecimenInputError(message("Gradation: percent passing at ", s * 1e3, " mm (data row ",
                                       i + 1, ") is ", p, ", but must be in [0, 100]"));
    }
    if (i > 0 && !(s < sieve_m_[i - 1])) {
      throw SpecimenInputError(
          message("Gradation: sieve sizes must be strictly descending, but row ", i + 1, " (",
                  s * 1e3, " mm) follows ", sieve_m_[i - 1] * 1e3, " mm"));
    }
    if (i > 0 && p > percent_passing_[i - 1]) {
      throw SpecimenInputError(
          message("Gradation: percent passing increases as the size falls: ", p, " % at ", s * 1e3,
                  " mm (data row ", i + 1, ") but ", percent_passing_[i - 1], " % at ",
                  sieve_m_[i - 1] * 1e3, " mm"));
    }
  }
  if (percent_passing_.front() != 100.0) {
    throw SpecimenInputError(
        message("Gradation: the largest sieve (", sieve_m_.front() * 1e3, " mm) passes ",
                percent_passing_.front(),
                " %, but must pass 100 % so that every particle has a known size"));
  }
}

double Gradation::percent_passing_at(double size_m) const {
  if (!(size_m <= sieve_m_.front() && size_m >= sieve_m_.back())) {
    throw SpecimenInputError(message("Gradation::percent_passing_at: size is ", size_m * 1e3,
                                     " mm, but must be within the sieves ", sieve_m_.back() * 1e3,
                                     "..", sieve_m_.front() * 1e3, " mm"));
  }
  for (std::size_t i = 0; i + 1 < sieve_m_.size(); ++i) {
    const double upper = sieve_m_[i];
    const double lower = sieve_m_[i + 1];
    if (size_m == upper) return percent_passing_[i];
    if (size_m >= lower) {
      const double t = std::log(size_m / lower) / std::log(upper / lower);
      return percent_passing_[i + 1] + t * (percent_passing_[i] - percent_passing_[i + 1]);
    }
  }
  return percent_passing_.back();
}

std::vector<double> coarse_sieves(const Gradation& gradation, double cutoff_m) {
  const auto& sieves = gradation.sieve_m();
  if (!(cutoff_m < sieves.front() && cutoff_m >= sieves.back())) {
    throw SpecimenInputError(message(
        "coarse_sieves: cutoff is ", cutoff_m * 1e3, " mm, but must be >= the smallest sieve (",
        sieves.back() * 1e3, " mm) and below the largest (", sieves.front() * 1e3, " mm)"));
  }
  if (gradation.percent_passing_at(cutoff_m) >= 100.0) {
    throw SpecimenInputError(message("coarse_sieves: 100 % passes the cutoff ", cutoff_m * 1e3,
                                     " mm, so there is no coarse aggregate"));
  }
  std::vector<double> result;
  for (const double s : sieves) {
    if (s > cutoff_m) result.push_back(s);
  }
  result.push_back(cutoff_m);
  return result;
}

std::vector<double> percent_passing_by_area(const std::vector<GrainSize>& grains,
                                            const std::vector<double>& sieve_m) {
  double total = 0.0;
  for (const auto& g : grains) total += g.area_m2;
  std::vector<double> result;
  result.reserve(sieve_m.size());
  for (const double s : sieve_m) {
    double passing = 0.0;
    for (const auto& g : grains) {
      if (g.equivalent_diameter_m < s) passing += g.area_m2;
    }
    result.push_back(total > 0.0 ? 100.0 * passing / total : 0.0);
  }
  return result;
}

std::vector<SieveRow> compare_gradation(const std::vector<GrainSize>& grains,
                                        const Gradation& gradation, double cutoff_m) {
  const std::vector<double> sieves = coarse_sieves(gradation, cutoff_m);
  const std::vector<double> achieved = percent_passing_by_area(grains, sieves);
  const double p_cut = gradation.percent_passing_at(cutoff_m);
  std::vector<SieveRow> rows;
  for (std::size_t i = 0; i < sieves.size(); ++i) {
    const double p = gradation.percent_passing_at(sieves[i]);
    rows.push_back({sieves[i], p, 100.0 * (p - p_cut) / (100.0 - p_cut), achieved[i]});
  }
  return rows;
}

}  // namespace mixlab::dem::specimen
