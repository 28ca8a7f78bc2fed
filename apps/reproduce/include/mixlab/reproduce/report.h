#pragma once
// The reproduction report: the items (item.h) computed from the finished steps, written as
// OUT/report.html (one self-contained page, inline SVG), OUT/report.json and OUT/<item>.csv.
//
// report.json: {"pixel_mm", "items": [{"id", "title", "verdict", "reason", ...}], "counts":
// {verdict: n}, "wall_s" (this invocation), "steps_wall_s" and "steps_cpu_s" (the steps' own wall
// and CPU times, summed), "steps": [{"id", "command", "finished", "wall_s", "cpu_s", "process"}]}:
// "process" is the host/pid that ran the step ("" when an earlier run did).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mixlab/reproduce/item.h"
#include "mixlab/reproduce/jobs.h"
#include "mixlab/reproduce/plan.h"

namespace mixlab::reproduce {

struct ReportInput {
  PlanOptions plan;
  std::vector<Job> jobs;
  std::vector<JobOutcome> outcomes;  // one per job, same order
  std::filesystem::path out_dir;     // OUT: steps/ and inputs/ are inside
  double wall_s = 0.0;               // this invocation so far
};

struct Report {
  double pixel_mm = 2.0;
  std::vector<Item> items;
  nlohmann::json steps = nlohmann::json::array();
  double wall_s = 0.0;
  double steps_wall_s = 0.0;
  double steps_cpu_s = 0.0;
};

/// Every item, each from the steps it needs; an item whose steps failed is not_run with the
/// failure as its reason.
Report build_report(const ReportInput& input);

nlohmann::json report_json(const Report& report);

/// report.html, report.json and each item's CSV into `out`, atomically.
void write_report(const Report& report, const std::filesystem::path& out);

/// "reproduced 5, partly 6, not_reproduced 3, not_run 2 (17 items, 1234 s)\n" and one line per
/// item.
std::string summary_text(const Report& report);

}  // namespace mixlab::reproduce
