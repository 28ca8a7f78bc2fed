#include "mixlab/reproduce/report.h"

#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "appkit/atomic_file.h"
#include "appkit/csv_text.h"
#include "appkit/html.h"
#include "appkit/run_info.h"
#include "mixlab/reproduce/items.h"

namespace mixlab::reproduce {
namespace fs = std::filesystem;

namespace {

// The steps an item reads: those whose id starts with one of its prefixes.
std::vector<std::string> steps_of(const ItemSpec& spec, const std::vector<Job>& jobs) {
  std::vector<std::string> out;
  for (const auto& j : jobs)
    for (const auto& p : spec.step_prefixes)
      if (j.id.rfind(p, 0) == 0) {
        out.push_back(j.id);
        break;
      }
  return out;
}

// An item is built when at least one of its steps finished (the builder says what a missing one
// costs); with none, it is not_run with the first failure.
Item build_item(const ItemSpec& spec, const StepOutputs& steps, const ReportInput& in) {
  const auto ids = steps_of(spec, in.jobs);
  std::string failure;
  bool any = spec.step_prefixes.empty();
  for (const auto& id : ids) {
    if (steps.finished(id)) any = true;
    for (const auto& o : in.outcomes)
      if (o.id == id && !o.finished && failure.empty())
        failure = fmt::format("step {} failed (exit {}): {}", id, o.exit_code, o.error);
  }
  if (!any)
    return not_run_item(spec.id, spec.title,
                        failure.empty() ? std::string("none of its steps ran") : failure);
  Item item;
  try {
    item = spec.build(steps);
  } catch (const std::exception& e) {
    item =
        not_run_item(spec.id, spec.title, std::string("its inputs could not be read: ") + e.what());
  }
  item.id = spec.id;
  item.title = spec.title;
  item.steps = ids;
  if (!failure.empty()) item.notes.push_back(failure);
  return item;
}

std::string verdict_badge(Verdict v) {
  static const std::map<Verdict, const char*> colour{{Verdict::reproduced, "#2e7d32"},
                                                     {Verdict::partly, "#b26a00"},
                                                     {Verdict::not_reproduced, "#c62828"},
                                                     {Verdict::not_run, "#616161"}};
  return fmt::format(
      "<span style=\"background:{};color:#fff;padding:.1em .5em;border-radius:.3em\">{}</span>",
      colour.at(v), to_string(v));
}

std::map<std::string, int> counts(const Report& r) {
  std::map<std::string, int> c;
  for (Verdict v : all_verdicts) c[to_string(v)] = 0;
  for (const auto& item : r.items) ++c[to_string(item.verdict)];
  return c;
}

std::string item_html(const Item& item, const nlohmann::json& steps) {
  std::string b = fmt::format("<h2 id=\"{}\">{}</h2>\n<p>{} <code>{}</code></p>\n",
                              apps::html_escape(item.id), apps::html_escape(item.title),
                              verdict_badge(item.verdict), apps::html_escape(item.id));
  if (!item.reason.empty())
    b += "<p class=\"note\"><b>Reason.</b> " + apps::html_escape(item.reason) + "</p>\n";
  if (!item.rule.empty()) b += "<p><b>Rule.</b> " + apps::html_escape(item.rule) + "</p>\n";
  if (!item.table.header.empty()) b += apps::html_table(item.table.header, item.table.rows);
  if (!item.figures.empty()) {
    b += "<div class=\"figures\">\n";
    for (const auto& f : item.figures)
      if (fs::exists(f)) b += apps::inline_svg(f);
    b += "</div>\n";
  }
  for (const auto& n : item.notes) b += "<p>" + apps::html_escape(n) + "</p>\n";
  if (!item.steps.empty()) {
    b += "<p>Computed from:</p>\n<ul>\n";
    for (const auto& id : item.steps)
      for (const auto& s : steps)
        if (s["id"] == id)
          b += "<li><code>" + apps::html_escape(s["command"].get<std::string>()) + "</code></li>\n";
    b += "</ul>\n";
  }
  return b;
}

std::string report_html(const Report& r) {
  std::string b = "<h1>mixlab reproduce: the seed, table by table</h1>\n";
  b += fmt::format(
      "<p>Specimens at {} mm pixels, shares-convention presets (docs/mixture-model.md). The seed: "
      "E. M. A. Mahmoud, <i>Discrete Element Modeling of Influences of Aggregate Gradation and "
      "Aggregate Properties on Fracture in Asphalt Mixes</i>, PhD thesis, Texas A&amp;M "
      "University, 2009. Wall time {:.0f} s (the steps' own times add to {:.0f} s of wall time and "
      "{:.0f} s of CPU).</p>\n",
      r.pixel_mm, r.wall_s, r.steps_wall_s, r.steps_cpu_s);
  std::vector<std::vector<std::string>> rows;
  const auto c = counts(r);
  for (Verdict v : all_verdicts) rows.push_back({to_string(v), std::to_string(c.at(to_string(v)))});
  b += apps::html_table({"verdict", "items"}, rows);
  rows.clear();
  for (const auto& item : r.items) rows.push_back({item.id, item.title, to_string(item.verdict)});
  b += apps::html_table({"id", "section", "verdict"}, rows);
  for (const auto& item : r.items) b += item_html(item, r.steps);
  return apps::html_page("mixlab reproduce", b);
}

}  // namespace

Report build_report(const ReportInput& in) {
  Report r;
  r.pixel_mm = in.plan.pixel_mm;
  r.wall_s = in.wall_s;
  std::map<std::string, bool> finished;
  for (std::size_t i = 0; i < in.jobs.size(); ++i) {
    const auto& o = in.outcomes.at(i);
    finished[o.id] = o.finished;
    r.steps_wall_s += o.wall_s;
    r.steps_cpu_s += o.cpu_s;
    r.steps.push_back({{"id", o.id},
                       {"command", job_command(in.jobs[i], in.plan.data_dir, in.out_dir)},
                       {"finished", o.finished},
                       {"wall_s", o.wall_s},
                       {"cpu_s", o.cpu_s},
                       {"process", o.process}});
  }
  const StepOutputs steps(in.out_dir / "steps", in.plan.data_dir, finished);
  for (const auto& spec : item_specs()) r.items.push_back(build_item(spec, steps, in));
  return r;
}

nlohmann::json report_json(const Report& r) {
  nlohmann::json j{
      {"pixel_mm", r.pixel_mm}, {"items", nlohmann::json::array()}, {"counts", counts(r)},
      {"wall_s", r.wall_s},     {"steps_wall_s", r.steps_wall_s},   {"steps_cpu_s", r.steps_cpu_s},
      {"steps", r.steps}};
  for (const auto& item : r.items) j["items"].push_back(to_json(item));
  return j;
}

void write_report(const Report& r, const fs::path& out) {
  for (const auto& item : r.items)
    if (!item.csv_name.empty() && !item.table.header.empty())
      apps::write_file_atomic(out / item.csv_name,
                              apps::csv_text(item.table.header, item.table.rows));
  apps::write_file_atomic(out / "report.json", apps::to_json_text(report_json(r)));
  apps::write_file_atomic(out / "report.html", report_html(r));
}

std::string summary_text(const Report& r) {
  const auto c = counts(r);
  std::string s = fmt::format(
      "reproduced {}, partly {}, not_reproduced {}, not_run {} ({} items, "
      "{:.0f} s)\n",
      c.at("reproduced"), c.at("partly"), c.at("not_reproduced"), c.at("not_run"), r.items.size(),
      r.wall_s);
  for (const auto& item : r.items)
    s += fmt::format("  {:<22} {:<15} {}\n", item.id, to_string(item.verdict), item.title);
  return s;
}

}  // namespace mixlab::reproduce
