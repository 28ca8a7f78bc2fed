#pragma once
// The sections of the reproduction report, each computed from the output folders of its steps
// (plan.h) and the seed's tables (data/seed-tables/). Each builder states its verdict rule in the
// item it returns (item.h); none prints.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mixlab/reproduce/item.h"

namespace mixlab::reproduce {

/// What the builders read: the finished steps' folders and JSON documents, and the seed tables.
class StepOutputs {
 public:
  StepOutputs(std::filesystem::path steps_dir, std::filesystem::path data_dir,
              std::map<std::string, bool> finished);
  /// The step ran to its end.
  bool finished(const std::string& id) const;
  /// The ids of the finished steps starting with `prefix` (e.g. "cracks-"), sorted.
  std::vector<std::string> finished_with(const std::string& prefix) const;
  /// The step's --json document (STEPS/id.json).
  nlohmann::json document(const std::string& id) const;
  /// A file of the step's output folder.
  std::filesystem::path file(const std::string& id, const std::string& name) const;
  /// data/seed-tables/<name>.
  std::filesystem::path seed_table(const std::string& name) const;
  const std::filesystem::path& data_dir() const { return data_dir_; }

 private:
  std::filesystem::path steps_, data_dir_;
  std::map<std::string, bool> finished_;
};

using ItemBuilder = std::function<Item(const StepOutputs&)>;

/// The builders in report order, each with the id and title of its item and the step-id
/// prefixes it needs (an item is not_run when none of its steps finished).
struct ItemSpec {
  std::string id, title;
  std::vector<std::string> step_prefixes;
  ItemBuilder build;
};
const std::vector<ItemSpec>& item_specs();

}  // namespace mixlab::reproduce
