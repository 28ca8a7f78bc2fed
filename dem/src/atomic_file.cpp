#include "mixlab/dem/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <string>
#include <system_error>
#include <thread>

#include "mixlab/dem/errors.h"

namespace mixlab::dem {
namespace {

void sync_folder(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    throw DemOutputError(dir.string() +
                         ": cannot open the folder to sync it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0)
    throw DemOutputError(dir.string() + ": fsync of the folder failed: " + std::strerror(err));
}

}  // namespace

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  const std::size_t thread = std::hash<std::thread::id>{}(std::this_thread::get_id());
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp-";
  name += std::to_string(static_cast<long long>(::getpid()));
  name += '-';
  name += std::to_string(thread);
  return path.parent_path() / name;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  std::error_code ec;
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::filesystem::create_directories(dir, ec);
  if (ec) throw DemOutputError(path.string() + ": cannot create the folder: " + ec.message());
  const std::filesystem::path tmp = temporary_sibling(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw DemOutputError(path.string() + ": cannot write: " + std::strerror(errno));
  std::size_t done = 0;
  bool ok = true;
  int err = 0;
  while (ok && done < content.size()) {
    const ::ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok)
      done += static_cast<std::size_t>(n);
    else
      err = n < 0 ? errno : EIO;
  }
  if (ok && ::fsync(fd) != 0) ok = false, err = errno;
  if (::close(fd) != 0 && ok) ok = false, err = errno;
  if (!ok) {
    std::filesystem::remove(tmp, ec);
    throw DemOutputError(path.string() + ": write failed: " + std::strerror(err));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw DemOutputError(path.string() + ": cannot rename the temporary file into place: " + why);
  }
  // The rename is durable only once the folder's entry is on disk.
  sync_folder(dir);
}

}  // namespace mixlab::dem
