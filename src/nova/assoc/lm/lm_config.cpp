#include "nova/assoc/lm/lm_config.hpp"

#include <filesystem>
#include <sstream>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

namespace nova {

namespace {

model::GeometryMode parse_geometry(const std::string& v, const std::string& where) {
  if (v == "box") return model::GeometryMode::BoxToken;
  if (v == "text") return model::GeometryMode::Text;
  throw Error(where + ": expected box or text, got '" + v + "'");
}

bool parse_bool(const std::string& v, const std::string& where) {
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  throw Error(where + ": expected true or false, got '" + v + "'");
}

std::string format_number(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

int parse_count(const std::string& v, const std::string& where) {
  try {
    size_t n = 0;
    const int x = std::stoi(v, &n);
    if (n == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw Error(where + ": expected an integer, got '" + v + "'");
}

double parse_number(const std::string& v, const std::string& where) {
  try {
    size_t n = 0;
    const double x = std::stod(v, &n);
    if (n == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw Error(where + ": expected a number, got '" + v.substr(0, 80) + "'");
}

}  // namespace

LmConfig parse_lm_config(const DatasetPreset& preset, const std::map<std::string, std::string>& overrides) {
  LmConfig c;
  const YAML::Node n = preset.section("lm");
  const std::string& path = preset.path;
  check_known_keys(n, path, "lm",
                   {"model", "adapter", "hybrid", "geometry", "bf16", "threads", "max_tokens_per_forward",
                    "max_candidates_per_row", "kinematic_prior", "tracker"});
  std::string geometry = "box";
  read_optional(n, "model", c.model_dir, path, "lm");
  read_optional(n, "adapter", c.adapter_dir, path, "lm");
  read_optional(n, "hybrid", c.scorer.prompt.hybrid, path, "lm");
  read_optional(n, "geometry", geometry, path, "lm");
  read_optional(n, "bf16", c.scorer.bf16, path, "lm");
  read_optional(n, "threads", c.scorer.threads, path, "lm");
  read_optional(n, "max_tokens_per_forward", c.scorer.max_tokens_per_forward, path, "lm");
  read_optional(n, "max_candidates_per_row", c.scorer.max_candidates_per_row, path, "lm");
  c.scorer.prompt.geometry = parse_geometry(geometry, path + ": lm.geometry");
  if (const YAML::Node kp = n ? n["kinematic_prior"] : YAML::Node(); kp && !kp.IsNull()) {
    const std::string where = "lm.kinematic_prior";
    if (!kp.IsMap()) throw Error(path + ": " + where + ": expected a map {weight, veto, veto_margin, suppress_vetoed}");
    check_known_keys(kp, path, where, {"weight", "veto", "veto_margin", "suppress_vetoed"});
    PriorFusion f;
    read_optional(kp, "weight", f.weight, path, where);
    read_optional(kp, "veto", f.veto, path, where);
    read_optional(kp, "veto_margin", f.veto_margin, path, where);
    read_optional(kp, "suppress_vetoed", f.suppress_vetoed, path, where);
    if (const std::string e = prior_fusion_error(f); !e.empty()) throw Error(path + ": " + where + "." + e);
    c.kinematic_prior = f;
  }
  // A relative model path in a preset is relative to the repository root the preset lives in
  // (configs/..), so `nova track` works from any directory.
  auto anchor = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative())
      p = (std::filesystem::path(path).parent_path().parent_path() / p).lexically_normal().string();
  };
  anchor(c.model_dir);
  anchor(c.adapter_dir);
  for (const auto& [k, v] : overrides) {
    const std::string where = "--scorer-opt " + k;
    if (k == "model") c.model_dir = v;
    else if (k == "adapter") c.adapter_dir = v;
    else if (k == "bf16") c.scorer.bf16 = parse_bool(v, where);
    else if (k == "hybrid") c.scorer.prompt.hybrid = parse_bool(v, where);
    else if (k == "geometry") c.scorer.prompt.geometry = parse_geometry(v, where);
    else if (k == "threads") c.scorer.threads = parse_count(v, where);
    else if (k == "max_tokens_per_forward") c.scorer.max_tokens_per_forward = parse_count(v, where);
    else if (k == "max_candidates_per_row") c.scorer.max_candidates_per_row = parse_count(v, where);
    else if ((k == "veto" || k == "weight" || k == "veto_margin") && c.kinematic_prior) {
      // The prior-fusion settings (lm.kinematic_prior), for grids without editing the preset.
      const double x = parse_number(v, where);
      (k == "veto" ? c.kinematic_prior->veto : k == "weight" ? c.kinematic_prior->weight : c.kinematic_prior->veto_margin) = x;
      if (const std::string e = prior_fusion_error(*c.kinematic_prior); !e.empty()) throw Error(where + ": " + e);
    }
    else throw Error(where + ": unknown lm scorer option");
  }
  if (c.scorer.max_tokens_per_forward < 64) throw Error(path + ": lm.max_tokens_per_forward: must be >= 64");
  if (c.scorer.max_candidates_per_row < 1) throw Error(path + ": lm.max_candidates_per_row: must be >= 1");
  if (c.model_dir.empty()) throw Error(path + ": lm.model: no model directory (give --model DIR)");
  return c;
}

std::string format_lm_config(const LmConfig& c) {
  std::string s = "lm:\n";
  s += "  model: " + c.model_dir + "\n";
  s += "  adapter: " + (c.adapter_dir.empty() ? std::string("none") : c.adapter_dir) + "\n";
  s += std::string("  hybrid: ") + (c.scorer.prompt.hybrid ? "true" : "false") + "\n";
  s += std::string("  geometry: ") + (c.scorer.prompt.geometry == model::GeometryMode::BoxToken ? "box" : "text") + "\n";
  s += "  history: " + std::to_string(c.scorer.prompt.history_length) + "\n";
  s += std::string("  bf16: ") + (c.scorer.bf16 ? "true" : "false") + "\n";
  s += "  threads: " + std::to_string(c.scorer.threads) + "\n";
  s += "  max_tokens_per_forward: " + std::to_string(c.scorer.max_tokens_per_forward) + "\n";
  s += "  max_candidates_per_row: " + std::to_string(c.scorer.max_candidates_per_row) + "\n";
  if (c.kinematic_prior)
    s += "  kinematic_prior: {weight: " + format_number(c.kinematic_prior->weight) +
         ", veto: " + format_number(c.kinematic_prior->veto) +
         ", veto_margin: " + format_number(c.kinematic_prior->veto_margin) +
         ", suppress_vetoed: " + (c.kinematic_prior->suppress_vetoed ? "true" : "false") + "}\n";
  else
    s += "  kinematic_prior: none\n";
  return s;
}

}  // namespace nova
