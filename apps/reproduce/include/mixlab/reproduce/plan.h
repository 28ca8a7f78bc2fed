#pragma once
// The runs behind the reproduction report: each is one mixlab command (the same a user would type,
// written into the report beside the section that reads it) with its own output folder under
// OUT/steps/<id>. Independent runs, so they are scheduled on a pool of worker processes, longest
// first, and an interrupted report continues from the runs that finished.
#include <filesystem>
#include <string>
#include <vector>

namespace mixlab::reproduce {

struct Job {
  std::string id;                 // folder name under steps/, e.g. "cracks-granite"
  std::vector<std::string> args;  // mixlab arguments, without --out, --json, --quiet
  bool sweep = false;             // a sweep: an unfinished one continues with --resume
  double cost = 1.0;              // expected IDT runs (scheduling only: longest first)
  bool quiet = true;              // the command takes --quiet (crush prints no progress)
};

struct PlanOptions {
  double pixel_mm = 2.0;             // the specimens' pixel size: 2 (quick), 1 (full) or 0.5
  int variability_repeats = 3;       // draws per mixture of the strength-scatter study
  int blend_repeats = 2;             // blends per soft percentage of table 4.1
  std::filesystem::path data_dir;    // the shipped data (appkit data_dir())
  std::filesystem::path inputs_dir;  // where prepare_inputs() writes the generated materials
};

/// The jobs of a report at `options.pixel_mm`. Their inputs are the files prepare_inputs() writes
/// into options.inputs_dir (run it before the jobs).
std::vector<Job> reproduce_plan(const PlanOptions& options);

/// Writes the generated inputs into options.inputs_dir: `verify-<case>.toml`, each chapter V
/// verify config (data/examples/verify/) at options.pixel_mm with the preset calibrated there (the
/// 2 mm preset, converted, where there is none); and for each aggregate other than hard
/// limestone, `predicted-<aggregate>.toml`, the hard-limestone Superpave-C preset with its
/// aggregate (stiffness, density and AA contact) replaced by that aggregate's preset: the matrix
/// calibrated once, the aggregate swapped alone. Returns the aggregates written. Throws
/// std::runtime_error naming a preset that is missing at the pixel size.
std::vector<std::string> prepare_inputs(const PlanOptions& options);

}  // namespace mixlab::reproduce
