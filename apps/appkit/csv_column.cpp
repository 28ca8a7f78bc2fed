#include "appkit/csv_column.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include <csv.h>
#include <fmt/core.h>
#include <fmt/ranges.h>

namespace mixlab::apps {
namespace {

using Reader1 = io::CSVReader<1, io::trim_chars<' ', '\t', '\r'>, io::double_quote_escape<',', '"'>,
                              io::throw_on_overflow, io::single_and_empty_line_comment<'#'>>;
using Reader2 = io::CSVReader<2, io::trim_chars<' ', '\t', '\r'>, io::double_quote_escape<',', '"'>,
                              io::throw_on_overflow, io::single_and_empty_line_comment<'#'>>;

bool is_blank_or_comment(std::string_view line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  std::string out(s.substr(b, e - b + 1));
  if (out.size() >= 2 && out.front() == '"' && out.back() == '"')
    out = out.substr(1, out.size() - 2);
  return out;
}

// How a cell or a header name appears in an error message: at most kShown bytes, control bytes and
// invalid UTF-8 as \xNN. A message must stay one readable line even when the cell is a 10 MB run
// of digits or the "CSV" is a binary file.
constexpr std::size_t kShown = 60;

// Length of the valid UTF-8 sequence starting at s[i] (RFC 3629), or 0 if it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  if (c >= 0xC2 && c <= 0xDF)
    n = 2;
  else if (c >= 0xE0 && c <= 0xEF)
    n = 3;
  else if (c >= 0xF0 && c <= 0xF4)
    n = 4;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  return n;
}

std::string shown(std::string_view text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size() && out.size() < kShown) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += fmt::format("\\x{:02X}", c);
      ++i;
    }
  }
  if (i < text.size()) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

// True when a header line is not text: a control byte other than tab/CR, or invalid UTF-8.
bool is_binary(std::string_view line) {
  for (std::size_t i = 0; i < line.size();) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 && c != '\t' && c != '\r') return true;
    if (c == 0x7F) return true;
    if (c < 0x80) {
      ++i;
      continue;
    }
    const std::size_t n = utf8_length(line, i);
    if (n == 0) return true;
    i += n;
  }
  return false;
}

void require_readable(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::invalid_argument(fmt::format("{}: no such file", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument(fmt::format("{}: is a folder, expected a CSV file", path.string()));
}

// Parses a whole cell as a finite double; returns false for anything else ("12a", "1,5", "nan").
bool parse_finite(std::string_view cell, double& value) {
  const char* begin = cell.data();
  const char* end = cell.data() + cell.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

template <bool kWithGroup, class Reader>
void read_rows(Reader& reader, const std::filesystem::path& path, const std::string& column,
               const CsvColumnOptions& options, CsvColumn& out) {
  std::string value_cell;
  std::string group_cell;
  while (true) {
    bool more = false;
    if constexpr (!kWithGroup) {
      more = reader.read_row(value_cell);
    } else {
      more = reader.read_row(value_cell, group_cell);
    }
    if (!more) break;
    const unsigned line = reader.get_file_line();
    if (value_cell.empty()) {
      if (options.skip_missing) {
        ++out.skipped_missing;
        continue;
      }
      throw std::invalid_argument(
          fmt::format("{}:{}: column '{}' has an empty cell (use --skip-missing to drop such rows)",
                      path.string(), line, column));
    }
    double v = 0.0;
    if (!parse_finite(value_cell, v))
      throw std::invalid_argument(fmt::format("{}:{}: column '{}': '{}' is not a finite number",
                                              path.string(), line, column, shown(value_cell)));
    out.values.push_back(v);
    if constexpr (kWithGroup) out.groups.push_back(group_cell);
  }
}

}  // namespace

std::vector<std::string> read_csv_header(const std::filesystem::path& path) {
  require_readable(path);
  try {
    io::LineReader lines(path.string());
    while (char* raw = lines.next_line()) {
      const std::string_view line(raw);
      if (is_blank_or_comment(line)) continue;
      if (is_binary(line))
        throw std::invalid_argument(fmt::format(
            "{}: the first line is not text ('{}'); expected a CSV file with a header row",
            path.string(), shown(line)));
      std::vector<std::string> names;
      std::size_t start = 0;
      while (true) {
        const auto comma = line.find(',', start);
        names.push_back(
            trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      return names;
    }
  } catch (const io::error::base& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path.string(), e.what()));
  }
  throw std::invalid_argument(
      fmt::format("{}: the file is empty (expected a header row)", path.string()));
}

CsvColumn read_csv_column(const std::filesystem::path& path, const std::string& column,
                          const CsvColumnOptions& options) {
  const std::vector<std::string> header = read_csv_header(path);
  // A repeated name makes "the column x" ambiguous, whichever column is asked for.
  for (std::size_t i = 0; i < header.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (header[i] == header[j])
        throw std::invalid_argument(fmt::format(
            "{}: the header names column '{}' twice (columns {} and {}); names must be unique",
            path.string(), shown(header[i]), j + 1, i + 1));
  auto require_column = [&](const std::string& name) {
    for (const auto& h : header)
      if (h == name) return;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < header.size() && i < 20; ++i) names.push_back(shown(header[i]));
    if (header.size() > 20) names.push_back(fmt::format("... ({} columns)", header.size()));
    // A spreadsheet saved with ';' or tabs gives one column whose name holds the separator.
    const bool other_delimiter =
        header.size() == 1 && header.front().find_first_of(";\t") != std::string::npos;
    throw std::invalid_argument(fmt::format(
        "{}: no column '{}'; the columns are: {}{}", path.string(), shown(name),
        fmt::join(names, ", "),
        other_delimiter
            ? " (the header seems to use ';' or tabs; mixlab reads comma-separated files)"
            : ""));
  };
  require_column(column);
  if (options.group_column) require_column(*options.group_column);

  CsvColumn out;
  out.path = path.string();
  out.column = column;
  try {
    if (options.group_column) {
      Reader2 reader(path.string());
      reader.read_header(io::ignore_extra_column, column, *options.group_column);
      read_rows<true>(reader, path, column, options, out);
    } else {
      Reader1 reader(path.string());
      reader.read_header(io::ignore_extra_column, column);
      read_rows<false>(reader, path, column, options, out);
    }
  } catch (const io::error::base& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path.string(), e.what()));
  }
  if (out.values.empty())
    throw std::invalid_argument(
        fmt::format("{}: column '{}' has no values (header only?)", path.string(), column));
  return out;
}

std::optional<double> find_table_value(const std::filesystem::path& table,
                                       const std::string& key_column, const std::string& row,
                                       const std::string& column,
                                       std::vector<std::string>* rows_with_values) {
  CsvColumnOptions o;
  o.group_column = key_column;
  o.skip_missing = true;
  const CsvColumn c = read_csv_column(table, column, o);
  for (std::size_t k = 0; k < c.values.size(); ++k)
    if (c.groups[k] == row) return c.values[k];
  if (rows_with_values) *rows_with_values = c.groups;
  return std::nullopt;
}

}  // namespace mixlab::apps
