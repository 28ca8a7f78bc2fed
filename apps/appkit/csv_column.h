#pragma once
// Reads one numeric column (and optionally a group column) of a CSV file with a header row,
// through fast-cpp-csv-parser. Lines starting with '#' and blank lines are skipped. Every problem
// is a std::invalid_argument whose message names the file, the line and the column:
//   missing file, empty file, header only, unknown column (the message lists the columns there
//   are), a non-numeric or non-finite cell, a missing cell (unless skip_missing).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mixlab::apps {

struct CsvColumnOptions {
  std::optional<std::string> group_column;  // also read this column as text, one label per value
  bool skip_missing = false;                // drop rows whose value cell is empty
};

struct CsvColumn {
  std::string path;
  std::string column;
  std::vector<double> values;
  std::vector<std::string> groups;  // same length as values when a group column was asked for
  std::size_t skipped_missing = 0;  // rows dropped by skip_missing
};

CsvColumn read_csv_column(const std::filesystem::path& path, const std::string& column,
                          const CsvColumnOptions& options = {});

/// The value in `column` of the first row whose `key_column` is `row` (a keyed table such as seed
/// table 3.2); none when no row with a value there has that key. rows_with_values, if given, gets
/// the keys of the rows that have a value in `column` when none matches.
std::optional<double> find_table_value(const std::filesystem::path& table,
                                       const std::string& key_column, const std::string& row,
                                       const std::string& column,
                                       std::vector<std::string>* rows_with_values = nullptr);

/// The column names of a CSV file's header row (first non-comment, non-blank line).
std::vector<std::string> read_csv_header(const std::filesystem::path& path);

}  // namespace mixlab::apps
