#include "nuscenes_eval_inputs.hpp"

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

namespace nova::cli {

std::vector<std::string> parse_scene_list(const std::string& arg) {
  std::vector<std::string> out;
  if (!arg.empty() && arg[0] == '@') {
    for (const auto& line : read_lines(arg.substr(1)))
      for (auto f : split_fields(line, " \t,", true)) out.emplace_back(f);
  } else {
    for (auto f : split_fields(arg, ",", true)) out.emplace_back(f);
  }
  if (out.empty()) throw Error("--scenes: no scene names given");
  return out;
}

NuScenesEvalOptions nuscenes_eval_options(const Args& args) {
  NuScenesEvalOptions o;
  o.dataroot = args.get("gt");
  o.version = args.get("version");
  o.eval_set = args.get("eval-set");
  if (args.has("scenes")) o.scenes = parse_scene_list(args.get("scenes"));
  o.results_path = args.get("results");
  return o;
}

}  // namespace nova::cli
