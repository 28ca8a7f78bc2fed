#include "appkit/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "mixlab/dem/atomic_file.h"

namespace mixlab::apps {
namespace fs = std::filesystem;

fs::path temporary_sibling(const fs::path& path) {
  return dem::temporary_sibling(path);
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
  dem::write_file_atomic(path, content);
}

}  // namespace mixlab::apps
