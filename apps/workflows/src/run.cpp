#include "mixlab/workflows/run.h"

#include <chrono>
#include <memory>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/run_info.h"
#include "mixlab/workflows/report.h"

namespace mixlab::workflows {

std::function<void(const VerifyProgress&)> progress_printer(std::FILE* stream) {
  struct State {
    std::chrono::steady_clock::time_point last{};
    std::string phase;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  };
  auto s = std::make_shared<State>();
  return [s, stream](const VerifyProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    const bool new_phase = p.phase != s->phase;
    if (!new_phase && now - s->last < std::chrono::milliseconds(200)) return;
    s->last = now;
    const bool running = p.phase == "unbreakable" || p.phase == "stages" || p.phase == "breakable";
    if (new_phase && !s->phase.empty()) fmt::print(stream, "\n");
    s->phase = p.phase;
    const double t = std::chrono::duration<double>(now - s->start).count();
    if (running)
      fmt::print(
          stream,
          "\r[{:6.1f} s] {:11s} step {:7d}  closure {:6.3f} mm  load {:8.1f} N  peak {:8.1f} N{}  ",
          t, p.phase, p.step, p.displacement_m * 1e3, p.load_n, p.peak_n,
          p.phase == "breakable" ? fmt::format("  broken AA {:5.1f} %", 100.0 * p.broken_fraction)
                                 : std::string());
    else
      fmt::print(stream, "[{:6.1f} s] {}", t, p.phase);
    std::fflush(stream);
  };
}

std::filesystem::path verify_to_folder(const VerifyConfig& config, const std::filesystem::path& out,
                                       const std::function<void(const VerifyProgress&)>& progress,
                                       nlohmann::json* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  VerifyData data = run_verification(config, progress);
  if (progress) progress({"writing report"});
  nlohmann::json info = apps::run_info(nlohmann::json::object());
  info.erase("config");  // the resolved config is under "inputs"
  info["seeds"] = {{"specimen", config.specimen.seed}, {"strength", config.strength.seed}};
  info["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary)
    *summary = {{"comparison", data.report["comparison"]},
                {"breakage_limits", data.report["breakage_limits"]}};
  write_verification(out, std::move(data), info);
  const auto html = build_report(out);
  nlohmann::json run = apps::run_info(config_json(config));
  run["report"] = html.string();
  apps::write_file_atomic(out / "run.json", apps::to_json_text(run));
  return html;
}

}  // namespace mixlab::workflows
