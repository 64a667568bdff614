#include "nova/assoc/lm/model_ensemble.hpp"

#include <algorithm>
#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/json_util.hpp"

namespace nova {

std::vector<std::string> model_member_dirs(const std::string& model_dir) {
  namespace fs = std::filesystem;
  const fs::path list = fs::path(model_dir) / "ensemble.json";
  if (!fs::exists(list)) return {model_dir};
  const std::string where = list.string();
  const Json j = read_json_file(where);
  if (!j.is_object() || !j.contains("members") || !j["members"].is_array() || j["members"].empty())
    throw Error(where + ": expected {\"members\": [\"DIR\", ...]} with at least one member");
  if (j.size() != 1) throw Error(where + ": only the key \"members\" is known");
  if (j["members"].size() > static_cast<size_t>(kMaxEnsembleMembers))
    throw Error(where + ": " + std::to_string(j["members"].size()) + " members, at most " +
                std::to_string(kMaxEnsembleMembers));
  std::vector<std::string> names, dirs;
  for (size_t i = 0; i < j["members"].size(); ++i) {
    const auto& m = j["members"][i];
    const std::string field = where + ": members[" + std::to_string(i) + "]";
    if (!m.is_string()) throw Error(field + ": expected a directory name");
    const std::string name = m.get<std::string>();
    if (const std::string problem = file_name_problem(name); !problem.empty())
      throw Error(field + " '" + name.substr(0, 60) + "': " + problem);
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw Error(field + " '" + name + "': listed twice");
    const fs::path dir = fs::path(model_dir) / name;
    if (!fs::is_directory(dir)) throw Error(field + " '" + name + "': no such model directory");
    if (fs::exists(dir / "ensemble.json")) throw Error(field + " '" + name + "': is itself an ensemble");
    names.push_back(name);
    dirs.push_back(dir.string());
  }
  return dirs;
}

}  // namespace nova
