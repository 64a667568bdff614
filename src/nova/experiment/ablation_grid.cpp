#include "nova/experiment/ablation_grid.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

namespace nova {
namespace {

const std::vector<std::string> kGridKeys = {"table", "title", "preset", "scorer", "expect", "variants"};
const std::vector<std::string> kVariantKeys = {"name", "set", "paper"};
const std::vector<std::string> kPaperColumns = {"All", "Base", "Novel", "MOTA", "IDS"};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void check_keys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& where) {
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw Error(where + key + ": unknown key (allowed: " + joined(allowed) + ")");
  }
}

std::string scalar(const YAML::Node& node, const std::string& where, bool required) {
  if (!node) {
    if (required) throw Error(where + ": missing");
    return "";
  }
  if (!node.IsScalar() || node.Scalar().empty()) throw Error(where + ": expected a non-empty string");
  return node.Scalar();
}

}  // namespace

std::string slug_of(const std::string& name) {
  std::string s;
  for (unsigned char c : name) {
    if (std::isalnum(c)) s += static_cast<char>(std::tolower(c));
    else if (!s.empty() && s.back() != '_') s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s.empty() ? "variant" : s;
}

AblationGrid load_ablation_grid(const std::string& path) {
  const std::string text = read_text_file(path);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": YAML: " + e.msg);
  }
  if (!doc || !doc.IsMap()) throw Error(path + ": an ablation grid must be a YAML mapping");
  check_keys(doc, kGridKeys, path + ": ");
  AblationGrid g;
  g.path = path;
  g.table = scalar(doc["table"], path + ": table", true);
  g.title = scalar(doc["title"], path + ": title", true);
  g.expect = scalar(doc["expect"], path + ": expect", false);
  if (doc["scorer"]) g.scorer = scalar(doc["scorer"], path + ": scorer", true);
  const std::string base = scalar(doc["preset"], path + ": preset", true);
  g.preset = (std::filesystem::path(path).parent_path() / base).lexically_normal().string();
  if (!std::filesystem::is_regular_file(g.preset))
    throw Error(path + ": preset: " + g.preset + " is not a file");
  const YAML::Node vs = doc["variants"];
  if (!vs || !vs.IsSequence() || vs.size() == 0) throw Error(path + ": variants: expected a non-empty list");
  std::set<std::string> names, slugs;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const std::string where = path + ": variants[" + std::to_string(i) + "]";
    if (!vs[i].IsMap()) throw Error(where + ": expected a mapping with name, set, paper");
    check_keys(vs[i], kVariantKeys, where + ".");
    AblationVariant v;
    v.name = scalar(vs[i]["name"], where + ".name", true);
    v.slug = slug_of(v.name);
    if (!names.insert(v.name).second) throw Error(where + ".name: '" + v.name + "' appears twice");
    if (!slugs.insert(v.slug).second)
      throw Error(where + ".name: '" + v.name + "' has the same folder name (" + v.slug + ") as an earlier row");
    v.set = vs[i]["set"] ? YAML::Clone(vs[i]["set"]) : YAML::Node(YAML::NodeType::Map);
    if (v.set.IsNull()) v.set = YAML::Node(YAML::NodeType::Map);
    if (!v.set.IsMap()) throw Error(where + ".set: expected a mapping of preset keys");
    if (v.set["extends"]) throw Error(where + ".set.extends: a variant extends the grid's preset only");
    if (const YAML::Node p = vs[i]["paper"]) {
      if (!p.IsMap()) throw Error(where + ".paper: expected a mapping column: value");
      check_keys(p, kPaperColumns, where + ".paper.");
      for (const auto& kv : p) {
        const std::string col = kv.first.Scalar();
        double x = NAN;
        try {
          if (kv.second.IsScalar()) x = kv.second.as<double>();
        } catch (const YAML::Exception&) {
        }
        if (!std::isfinite(x)) throw Error(where + ".paper." + col + ": expected a number");
        v.paper[col] = x;
      }
    }
    g.variants.push_back(std::move(v));
  }
  return g;
}

std::string variant_preset_text(const AblationGrid& grid, const AblationVariant& v) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "extends" << YAML::Value
      << std::filesystem::absolute(grid.preset).lexically_normal().string();
  for (const auto& kv : v.set) out << YAML::Key << kv.first << YAML::Value << kv.second;
  out << YAML::EndMap;
  return "# " + grid.path + ": table " + grid.table + ", row '" + v.name + "' (written by nova ablate)\n" +
         out.c_str() + "\n";
}

AblationRowResult read_crossval_summary(const std::string& path, const std::string& scorer) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not crossval's summary.json (" + e.what() + ")");
  }
  const auto s = j.find("scorers");
  if (s == j.end() || !s->is_object() || !s->contains(scorer))
    throw Error(path + ": scorers." + scorer + ": missing (was the row run with another scorer?)");
  const auto& js = (*s)[scorer];
  AblationRowResult r;
  if (js.contains("frames_per_second") && js["frames_per_second"].is_number())
    r.frames_per_second = js["frames_per_second"].get<double>();
  if (!js.contains("rows") || !js["rows"].is_object()) throw Error(path + ": scorers." + scorer + ".rows: missing");
  for (auto it = js["rows"].begin(); it != js["rows"].end(); ++it)
    for (auto m = it.value().begin(); m != it.value().end(); ++m)
      if (m.value().contains("pooled") && m.value()["pooled"].is_number())
        r.rows[it.key()][m.key()] = m.value()["pooled"].get<double>();
  return r;
}

std::string render_ablation_table(const AblationGrid& grid, const std::string& metric,
                                  const std::vector<const AblationRowResult*>& results) {
  NOVA_ASSERT(results.size() == grid.variants.size());
  auto cell = [](const AblationRowResult* r, const std::string& row, const std::string& m, double scale,
                 const char* fmt) -> std::string {
    if (!r) return "–";
    auto it = r->rows.find(row);
    if (it == r->rows.end()) return "–";
    auto v = it->second.find(m);
    if (v == it->second.end() || !std::isfinite(v->second)) return "–";
    char buf[48];
    std::snprintf(buf, sizeof buf, fmt, v->second * scale);
    return buf;
  };
  auto with_paper = [](std::string ours, const AblationVariant& v, const std::string& col) {
    auto p = v.paper.find(col);
    if (p == v.paper.end()) return ours;
    char buf[48];
    std::snprintf(buf, sizeof buf, col == "IDS" ? " (paper %.0f)" : " (paper %.2f)", p->second);
    return ours + buf;
  };
  std::string s = "Table " + grid.table + " — " + grid.title + " (out-of-fold; " + metric + ", MOTA in %)\n\n";
  s += "Base preset: " + std::filesystem::path(grid.preset).filename().string() + "\n\n";
  s += "| variant | All " + metric + " | Base " + metric + " | Novel " + metric + " | MOTA | IDS | FPS |\n";
  s += "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < grid.variants.size(); ++i) {
    const AblationVariant& v = grid.variants[i];
    const AblationRowResult* r = results[i];
    char fps[32] = "–";
    if (r && r->frames_per_second > 0) std::snprintf(fps, sizeof fps, "%.1f", r->frames_per_second);
    s += "| " + v.name + " | " + with_paper(cell(r, "All", metric, 100, "%.2f"), v, "All") + " | " +
         with_paper(cell(r, "Base", metric, 100, "%.2f"), v, "Base") + " | " +
         with_paper(cell(r, "Novel", metric, 100, "%.2f"), v, "Novel") + " | " +
         with_paper(cell(r, "All", "MOTA", 100, "%.2f"), v, "MOTA") + " | " +
         with_paper(cell(r, "All", "IDS", 1, "%.0f"), v, "IDS") + " | " + fps + " |\n";
  }
  if (!grid.expect.empty()) s += "\nThe paper's direction: " + grid.expect + "\n";
  return s;
}

}  // namespace nova
