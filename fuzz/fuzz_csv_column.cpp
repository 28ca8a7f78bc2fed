// libFuzzer target: apps/appkit read_csv_header / read_csv_column on arbitrary bytes.
// The reader takes a path, so each input is written to one per-process scratch file first.
// Oracle: the only exception allowed to escape the reader is std::invalid_argument (the CLI's
// "bad input, exit 2"); anything else (another exception type, a crash, a sanitizer report, a
// hang caught by -timeout) is a finding. Successful reads must also keep the contract in
// csv_column.h: values are finite, and a group column gives one label per value.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "appkit/csv_column.h"

namespace {

const std::filesystem::path& scratch_file() {
  // One file per fuzzing process (libFuzzer -jobs/-workers run several processes).
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("mixlab-fuzz-csv-" + std::to_string(::getpid()) + ".csv");
  return path;
}

void check_contract(const mixlab::apps::CsvColumn& column, bool with_group) {
  for (const double v : column.values)
    if (!std::isfinite(v)) std::abort();  // the reader promises finite values
  if (with_group && column.groups.size() != column.values.size()) std::abort();
  if (column.values.empty()) std::abort();  // "header only" must have thrown
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  std::vector<std::string> header;
  try {
    header = mixlab::apps::read_csv_header(scratch_file());
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (header.empty()) return 0;
  // Read the first column alone, then with the last column as a group column: the two reader
  // instantiations (one and two columns) of csv_column.cpp.
  try {
    check_contract(mixlab::apps::read_csv_column(scratch_file(), header.front()), false);
  } catch (const std::invalid_argument&) {
  }
  if (header.size() >= 2) {
    mixlab::apps::CsvColumnOptions options;
    options.group_column = header.back();
    options.skip_missing = (size % 2) == 1;
    try {
      check_contract(mixlab::apps::read_csv_column(scratch_file(), header.front(), options), true);
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
