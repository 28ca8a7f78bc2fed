#pragma once
// CSV text of a table (RFC 4180): one header line, one line per row, "\n" line ends; a cell that
// holds a comma, a double quote or a line break is quoted, with its quotes doubled.
//
// Every table a command writes goes through CsvWriter (row by row) or csv_text (all rows at
// once). A number enters a table as text of a stated form, csv_number (N significant digits) or
// csv_exact (the shortest text that reads back as the same double), so no table changes its
// digits by accident: CsvWriter::row refuses a bare double at compile time.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

namespace mixlab::apps {

inline std::string csv_cell_text(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

/// `v` with `significant` significant digits (printf's %.Ng: 9 for measured quantities, 17 to
/// keep every bit).
inline std::string csv_number(double v, int significant) {
  return fmt::format("{:.{}g}", v, significant);
}

/// The shortest text that reads back as exactly `v` (fmt's default form of a double).
inline std::string csv_exact(double v) {
  return fmt::format("{}", v);
}

/// A CSV table built row by row. The header fixes the number of cells of every row.
class CsvWriter {
 public:
  /// Throws std::invalid_argument when `header` is empty.
  explicit CsvWriter(const std::vector<std::string>& header) : width_(header.size()) {
    if (header.empty()) throw std::invalid_argument("CsvWriter: the header has no column");
    line(header);
  }

  /// One row of text cells. Throws std::logic_error when it has not the header's cell count.
  CsvWriter& row(const std::vector<std::string>& cells) {
    if (cells.size() != width_)
      throw std::logic_error(
          fmt::format("CsvWriter: a row of {} cells under a header of {}", cells.size(), width_));
    line(cells);
    ++rows_;
    return *this;
  }

  /// One row of cells given one by one: text (std::string, string literals) or integers; a
  /// double must come as csv_number or csv_exact text.
  template <class... Cells>
  CsvWriter& cells(const Cells&... cells) {
    return row(std::vector<std::string>{cell_text(cells)...});
  }

  std::size_t rows() const { return rows_; }
  const std::string& text() const { return text_; }

 private:
  template <class T>
  static std::string cell_text(const T& v) {
    static_assert(!std::is_floating_point_v<T>,
                  "CsvWriter: give a double as csv_number(v, digits) or csv_exact(v)");
    if constexpr (std::is_integral_v<T>)
      return fmt::format("{}", v);
    else
      return std::string(std::string_view(v));
  }

  void line(const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) text_ += ',';
      text_ += csv_cell_text(cells[i]);
    }
    text_ += '\n';
  }

  std::size_t width_ = 0, rows_ = 0;
  std::string text_;
};

/// The whole table at once: `header` and `rows` (each of the header's width).
inline std::string csv_text(const std::vector<std::string>& header,
                            const std::vector<std::vector<std::string>>& rows) {
  CsvWriter w(header);
  for (const auto& r : rows) w.row(r);
  return w.text();
}

}  // namespace mixlab::apps
