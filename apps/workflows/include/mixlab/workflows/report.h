#pragma once
// The verification's output folder and its report:
//   report.json       every number (VerifyData::report plus "inputs" and "provenance")
//   load_curve.csv, forces.csv, breakage.csv, analytic.csv, strengths.csv, specimen.png
//   figures/*.svg, figures/*.png (force-displacement, force histogram with g, strength, P(Fbar))
//   report.html       self-contained: inline SVG, the specimen picture as a data: URI, no network
// build_report() makes the figures and report.html from report.json and the CSVs only, so
// `mixlab report DIR` rebuilds the same page without re-running the DEM. All files are written
// atomically (appkit/atomic_file.h).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "mixlab/workflows/config.h"
#include "mixlab/workflows/verify.h"

namespace mixlab::workflows {

/// The resolved config as JSON (units in the key names, as in the file).
nlohmann::json config_json(const VerifyConfig& config);

/// Writes report.json (with `provenance` added under "provenance") and the tables into `dir`.
void write_verification(const std::filesystem::path& dir, VerifyData data,
                        const nlohmann::json& provenance);

/// Rebuilds figures/ and report.html in `dir` from report.json and the CSVs; returns the path of
/// report.html. Throws std::invalid_argument naming the file when report.json or a CSV is missing
/// or lacks a section, std::runtime_error when gnuplot fails.
std::filesystem::path build_report(const std::filesystem::path& dir);

}  // namespace mixlab::workflows
