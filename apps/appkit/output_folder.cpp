#include "appkit/output_folder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <stdexcept>

#include <fmt/core.h>

#include "appkit/atomic_file.h"

namespace mixlab::apps {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& option, const fs::path& dir, const std::string& why) {
  throw std::invalid_argument(
      fmt::format("{} {}: cannot write results there: {}", option, dir.string(), why));
}

// Creates `dir` and its missing parents one by one, so that every failure names the folder and
// the reason, and records the folders it made (innermost first).
std::vector<fs::path> create_folders(const fs::path& dir, const std::string& option) {
  std::vector<fs::path> missing;
  fs::path p = dir;
  std::error_code ec;
  while (!p.empty()) {
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st))
        refuse(option, dir,
               p == dir ? "it is a file, not a folder"
                        : fmt::format("'{}' is a file, not a folder", p.string()));
      break;
    }
    missing.push_back(p);
    const fs::path parent = p.parent_path();
    if (parent == p) break;
    p = parent;
  }
  std::vector<fs::path> created;
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
      const int err = errno;
      for (const fs::path& c : created) fs::remove(c, ec);
      refuse(option, dir,
             fmt::format("cannot create folder '{}': {}", it->string(), std::strerror(err)));
    }
    created.insert(created.begin(), *it);
  }
  return created;
}

// Writes and removes a 4 KiB probe file in `dir`; the reason on failure, empty on success.
std::string probe(const fs::path& dir) {
  const fs::path file = dir / fmt::format(".mixlab-probe-{}", ::getpid());
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return std::strerror(errno);
  const std::string block(4096, '\n');
  std::string why;
  if (const int err = write_all(fd, block); err != 0) why = std::strerror(err);
  if (::close(fd) != 0 && why.empty()) why = std::strerror(errno);
  std::error_code ec;
  fs::remove(file, ec);
  return why;
}

}  // namespace

bool name_matches(const std::string& name, const std::string& pattern) {
  // Iterative glob with '*' only: the last star's position is remembered for backtracking.
  std::size_t n = 0, p = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (p < pattern.size() && pattern[p] == name[n]) {
      ++p, ++n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

OutputFolder::OutputFolder(fs::path dir, std::string option)
    : dir_(std::move(dir)), uncaught_(std::uncaught_exceptions()) {
  if (dir_.empty()) refuse(option, dir_, "the path is empty");
  created_ = create_folders(dir_, option);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec))
    before_.insert(entry.path().filename().string());
  if (ec) {
    for (const fs::path& c : created_) fs::remove(c, ec);
    refuse(option, dir_, ec.message());
  }
  const std::string why = probe(dir_);
  if (!why.empty()) {
    for (const fs::path& c : created_) fs::remove(c, ec);
    refuse(option, dir_, why);
  }
}

OutputFolder::~OutputFolder() {
  if (std::uncaught_exceptions() <= uncaught_) return;  // a normal return keeps everything
  std::error_code ec;
  std::vector<fs::path> remove;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (before_.count(name)) continue;
    bool keep = false;
    for (const std::string& pattern : keep_) keep = keep || name_matches(name, pattern);
    if (!keep) remove.push_back(entry.path());
  }
  for (const fs::path& p : remove) fs::remove_all(p, ec);
  for (const fs::path& c : created_) {
    if (!fs::is_empty(c, ec) || ec) break;
    fs::remove(c, ec);
  }
}

WritingFiles::WritingFiles() {
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &block, &old_);
}

WritingFiles::~WritingFiles() {
  ::sigprocmask(SIG_SETMASK, &old_, nullptr);
}

void check_output_file(const fs::path& file, const std::string& option) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) refuse(option, file, "it is a folder, not a file");
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const std::vector<fs::path> created = create_folders(dir, option);
  const std::string why = probe(dir);
  for (const fs::path& c : created) fs::remove(c, ec);
  if (!why.empty()) refuse(option, file, why);
}

}  // namespace mixlab::apps
