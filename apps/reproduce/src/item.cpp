#include "mixlab/reproduce/item.h"

namespace mixlab::reproduce {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::reproduced:
      return "reproduced";
    case Verdict::partly:
      return "partly";
    case Verdict::not_reproduced:
      return "not_reproduced";
    case Verdict::not_run:
      return "not_run";
  }
  return "not_run";
}

nlohmann::json to_json(const Item& item) {
  nlohmann::json j = item.data;
  j["id"] = item.id;
  j["title"] = item.title;
  j["verdict"] = to_string(item.verdict);
  j["reason"] = item.reason;
  j["rule"] = item.rule;
  j["steps"] = item.steps;
  j["notes"] = item.notes;
  j["table"] = {{"header", item.table.header}, {"rows", item.table.rows}};
  if (!item.csv_name.empty()) j["csv"] = item.csv_name;
  return j;
}

Item not_run_item(std::string id, std::string title, std::string reason) {
  Item item;
  item.id = std::move(id);
  item.title = std::move(title);
  item.verdict = Verdict::not_run;
  item.reason = std::move(reason);
  return item;
}

}  // namespace mixlab::reproduce
