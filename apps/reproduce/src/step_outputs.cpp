#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common.h"
#include "mixlab/reproduce/items.h"

namespace mixlab::reproduce {
namespace fs = std::filesystem;

StepOutputs::StepOutputs(fs::path steps_dir, fs::path data_dir,
                         std::map<std::string, bool> finished)
    : steps_(std::move(steps_dir)),
      data_dir_(std::move(data_dir)),
      finished_(std::move(finished)) {}

bool StepOutputs::finished(const std::string& id) const {
  const auto it = finished_.find(id);
  return it != finished_.end() && it->second;
}

std::vector<std::string> StepOutputs::finished_with(const std::string& prefix) const {
  std::vector<std::string> out;
  for (const auto& [id, done] : finished_)
    if (done && id.rfind(prefix, 0) == 0) out.push_back(id);
  return out;
}

nlohmann::json StepOutputs::document(const std::string& id) const {
  return detail::read_json_file(steps_ / (id + ".json"));
}

fs::path StepOutputs::file(const std::string& id, const std::string& name) const {
  return steps_ / id / name;
}

fs::path StepOutputs::seed_table(const std::string& name) const {
  return data_dir_ / "seed-tables" / name;
}

}  // namespace mixlab::reproduce
