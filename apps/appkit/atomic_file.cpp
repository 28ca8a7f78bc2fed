#include "appkit/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

namespace mixlab::apps {
namespace fs = std::filesystem;

fs::path temporary_sibling(const fs::path& path) {
  // The counter only has to be unique within this process; the pid separates processes.
  static std::atomic<unsigned> counter{0};
  return path.parent_path() /
         fmt::format(".{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter++);
}

void commit_file(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) {
    fs::remove(from, ec);
    throw std::runtime_error(fmt::format("{}: cannot rename the finished file into place: {}",
                                         to.string(), ec.message()));
  }
}

int write_all(int fd, std::string_view content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  return 0;
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  std::error_code ec;
  if (!path.parent_path().empty()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("{}: cannot create folder: {}", path.parent_path().string(), ec.message()));
  }
  const fs::path tmp = temporary_sibling(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(
        fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
  if (const int err = write_all(fd, content); err != 0) {
    ::close(fd);
    fs::remove(tmp, ec);
    throw std::runtime_error(
        fmt::format("{}: write failed: {}", path.string(), std::strerror(err)));
  }
  const int synced = ::fsync(fd);
  const int sync_errno = errno;
  const int closed = ::close(fd);
  if (synced != 0 || closed != 0) {
    const int err = synced != 0 ? sync_errno : errno;
    fs::remove(tmp, ec);
    throw std::runtime_error(
        fmt::format("{}: flush failed: {}", path.string(), std::strerror(err)));
  }
  commit_file(tmp, path);
}

}  // namespace mixlab::apps
