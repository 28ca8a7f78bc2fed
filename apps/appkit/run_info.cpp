#include "appkit/run_info.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/chrono.h>
#include <fmt/core.h>

namespace mixlab::apps {

namespace {
// An address inside this object file, for dladdr().
const int own_anchor = 0;
}  // namespace

std::filesystem::path own_file() {
  namespace fs = std::filesystem;
  Dl_info info{};
  if (::dladdr(&own_anchor, &info) != 0 && info.dli_fname != nullptr) {
    const fs::path p(info.dli_fname);
    // For the main program glibc reports its argv[0] (or nothing): /proc/self/exe is exact.
    if (p.is_absolute() && p.filename().string().find(".so") != std::string::npos) return p;
  }
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("MIXLAB_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!fs::is_directory(env))
      throw std::invalid_argument(
          fmt::format("MIXLAB_DATA_DIR is '{}', which is not a folder", env));
    return fs::path(env);
  }
  const fs::path self = own_file();
  const fs::path source(MIXLAB_SOURCE_DATA_DIR);
  const fs::path build_tree(MIXLAB_BUILD_TREE);
  const auto [end, ignored] =
      std::mismatch(build_tree.begin(), build_tree.end(), self.begin(), self.end());
  if (end == build_tree.end() && fs::is_directory(source)) return source;  // a build-tree program
  fs::path dir = self.parent_path();
  for (int level = 0; level < 5 && !dir.empty(); ++level, dir = dir.parent_path()) {
    if (fs::is_directory(dir / "share" / "mixlab" / "materials")) return dir / "share" / "mixlab";
    if (dir == dir.root_path()) break;
  }
  if (fs::is_directory(source)) return source;
  throw std::runtime_error(fmt::format(
      "cannot find mixlab's data folder: no share/mixlab above {} and no {} (set MIXLAB_DATA_DIR)",
      self.string(), source.string()));
}

namespace {
std::string utc_now(const char* format) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, format, &tm);
  return buffer;
}
}  // namespace

std::filesystem::path default_out_dir(const std::string& subcommand) {
  return std::filesystem::path("out") / (subcommand + "-" + utc_now("%Y%m%d-%H%M%S"));
}

std::string process_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : raw)
    if (c == '\0') c = ' ';
  while (!raw.empty() && raw.back() == ' ') raw.pop_back();
  return raw;
}

nlohmann::json run_info(const nlohmann::json& config) {
  return {{"program", "mixlab"},
          {"version", MIXLAB_VERSION},
          {"command", process_command_line()},
          {"started_utc", utc_now("%Y-%m-%dT%H:%M:%SZ")},
          {"config", config}};
}

std::string to_json_text(const nlohmann::json& document) {
  return document.dump(2) + "\n";
}

}  // namespace mixlab::apps
