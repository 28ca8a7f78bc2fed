#pragma once
// One section of the reproduction report: a seed table or figure set beside mixlab's numbers,
// with a verdict decided by a rule the section states.
//
// Verdicts:
//   reproduced      each number within the section's stated tolerance, or each ranking equal
//   partly          the direction or ordering holds, the size does not
//   not_reproduced  neither
//   not_run         the section could not be computed; `reason` says what is missing
// Every verdict other than `reproduced` carries a reason measured in the section (or cited).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mixlab::reproduce {

enum class Verdict { reproduced, partly, not_reproduced, not_run };

inline constexpr Verdict all_verdicts[] = {Verdict::reproduced, Verdict::partly,
                                           Verdict::not_reproduced, Verdict::not_run};

/// "reproduced", "partly", "not_reproduced", "not_run".
const char* to_string(Verdict v);

/// A table of the section: header and rows of text cells (numbers already formatted).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Item {
  std::string id;     // e.g. "table_3_3": the key of report.json
  std::string title;  // e.g. "Table 3.3: IDT strengths of the calibrated mixtures"
  Verdict verdict = Verdict::not_run;
  std::string reason;              // empty only when reproduced
  std::string rule;                // how the verdict is decided, in one or two sentences
  std::vector<std::string> steps;  // the reproduce steps (folders under steps/) it reads
  std::vector<std::string> notes;  // findings worth a sentence (computed, not written by hand)
  Table table;                     // seed beside mixlab, with the differences
  std::string csv_name;            // the table's CSV in the output folder (e.g. table_3_3.csv)
  std::vector<std::filesystem::path> figures;      // SVG files of the steps, inlined in the page
  nlohmann::json data = nlohmann::json::object();  // the item's numbers for report.json
};

/// The item's report.json entry: {"id", "title", "verdict", "reason", "rule", "steps", "notes",
/// "table": {"header", "rows"}} plus the members of `data`.
nlohmann::json to_json(const Item& item);

/// An item that could not be computed: verdict not_run with `reason`.
Item not_run_item(std::string id, std::string title, std::string reason);

}  // namespace mixlab::reproduce
