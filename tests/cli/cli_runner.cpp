#include "cli_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace mixlab::test {
std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

ScratchDir::ScratchDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "mixlab-test-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = templ;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path ScratchDir::write(const std::string& name, const std::string& content) const {
  const auto p = path_ / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

CliResult run_mixlab(const std::string& args, const std::filesystem::path& cwd) {
  const auto out = cwd / ".stdout";
  const auto err = cwd / ".stderr";
  const std::string command = "cd '" + cwd.string() + "' && '" MIXLAB_EXE "' " + args + " > '" +
                              out.string() + "' 2> '" + err.string() + "' < /dev/null";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

int line_count(const std::string& text) {
  int n = 0;
  bool content = false;
  for (char c : text) {
    if (c == '\n') {
      n += content ? 1 : 0;
      content = false;
    } else if (c != ' ' && c != '\r' && c != '\t') {
      content = true;
    }
  }
  return n + (content ? 1 : 0);
}

std::filesystem::path data_file(const std::string& relative) {
  return std::filesystem::path(MIXLAB_SOURCE_DIR) / "data" / relative;
}

}  // namespace mixlab::test
