#include "nova/data/preset.hpp"

#include <filesystem>
#include <map>
#include <set>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/config_keys.hpp"

namespace nova {

YAML::Node DatasetPreset::section(const std::string& name) const {
  if (root && root[name]) return root[name];
  return YAML::Node();
}

void check_known_keys(const YAML::Node& node, const std::string& path, const std::string& section,
                      const std::vector<std::string>& allowed) {
  if (!node) return;
  if (!node.IsMap()) throw Error(path + ": " + section + ": expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) throw Error(path + ": " + (section.empty() ? "" : section + ".") + key + ": unknown key");
  }
}

namespace {
// yaml-cpp keeps both entries of a repeated key and answers lookups with the first: a preset that
// sets `tracker:` twice would run with half of what it says. Keys must be plain names. Line
// numbers are 1-based.
void reject_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& where) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      // A key that is a mapping, a list or empty (YAML's `? [a, b]` form) names no setting, and
      // every reader after this one takes keys as strings (found by fuzz_preset).
      if (!kv.first.IsScalar())
        throw error_at(path, kv.first.Mark().line + 1,
                       (where.empty() ? std::string("a key") : "a key in '" + where + "'") + " is not a plain name");
      const std::string key = kv.first.Scalar();
      const std::string at = where.empty() ? key : where + "." + key;
      if (!seen.insert(key).second)
        throw error_at(path, kv.first.Mark().line + 1, "duplicate key '" + at + "'");
      reject_duplicate_keys(kv.second, path, at);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) reject_duplicate_keys(node[i], path, where + "[" + std::to_string(i) + "]");
  }
}
}  // namespace

namespace {

YAML::Node read_preset_document(const std::string& path) {
  std::string text;
  try {
    text = read_text_file(path);  // names the path for a missing file or a directory
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (the preset)");
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw error_at(path, e.mark.line + 1, std::string("YAML: ") + e.msg);
  }
  reject_duplicate_keys(doc, path, "");
  if (!doc || !doc.IsMap()) throw Error(path + ": preset must be a YAML mapping");
  return doc;
}

// `over` merged onto `target`: mappings key by key (recursively), anything else replaced; a key
// whose value is null (`~`) is removed, so a child can drop a block its parent has.
void merge_onto(YAML::Node target, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& mine = static_cast<const YAML::Node&>(target)[key];
    if (kv.second.IsNull()) target.remove(key);
    else if (kv.second.IsMap() && mine && mine.IsMap()) merge_onto(target[key], kv.second);
    else target[key] = YAML::Clone(kv.second);
  }
}

constexpr int kMaxExtendsDepth = 8;

// One name per file, for cycle detection (the path itself where it cannot be resolved).
std::string file_identity(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : c.string();
}

// The preset document with its `extends:` chain resolved (the parent's path is relative to the
// child's folder); `chain` holds the files being read, to report a cycle.
YAML::Node resolve_preset_document(const std::string& path, std::vector<std::string>& chain) {
  YAML::Node doc = read_preset_document(path);
  const YAML::Node ext = doc["extends"];
  if (!ext) return doc;
  if (!ext.IsScalar() || ext.Scalar().empty()) throw Error(path + ": extends: expected the path of a preset");
  const std::filesystem::path parent = (std::filesystem::path(path).parent_path() / ext.Scalar()).lexically_normal();
  const std::string canonical = file_identity(parent);
  for (const std::string& c : chain)
    if (c == canonical) throw Error(path + ": extends: " + ext.Scalar() + " extends this preset again (a cycle)");
  if (static_cast<int>(chain.size()) >= kMaxExtendsDepth)
    throw Error(path + ": extends: more than " + std::to_string(kMaxExtendsDepth) + " presets deep");
  chain.push_back(canonical);
  YAML::Node merged;
  try {
    merged = YAML::Clone(resolve_preset_document(parent.string(), chain));
  } catch (const Error& e) {
    throw Error(path + ": extends: " + e.what());
  }
  doc.remove("extends");
  merge_onto(merged, doc);
  return merged;
}

// The preset's own keys (the class split); every other top-level key is a module's section.
struct PresetHeader {
  std::string dataset;
  std::vector<std::string> classes, base, novel;
  std::map<std::string, std::string> aliases;
};

const std::vector<std::string> kSectionNames = {"tracker", "kinematic", "lm",     "eval",    "sim",
                                                "train",   "detector",  "oracle"};

// `label: class` pairs, written as a flow mapping.
ConfigKey<PresetHeader> aliases_key() {
  return {"aliases", "{label: class}", "detector labels read as one of the classes (e.g. `van: car`)",
          [](const YAML::Node& n, const KeyContext& at, PresetHeader& h) {
            if (!n.IsMap()) throw at.error("expected a mapping of label: class");
            h.aliases.clear();
            for (const auto& kv : n) {
              const std::string label = read_config_string(kv.first, at);
              h.aliases[label] = read_config_string(kv.second, KeyContext{at.path, at.where, at.key + "." + label});
            }
          },
          [](const PresetHeader& h) -> std::optional<std::string> {
            std::string out;
            for (const auto& [label, cls] : h.aliases) out += (out.empty() ? "" : ", ") + label + ": " + cls;
            return "{" + out + "}";
          }};
}

const ConfigKeys<PresetHeader>& header_keys() {
  static const ConfigKeys<PresetHeader> keys = {
      string_key<PresetHeader>("dataset", [](PresetHeader& h) -> std::string& { return h.dataset; },
                               "kitti \\| nuscenes \\| v2x", "", "the dataset layout and protocol (required)"),
      string_list_key<PresetHeader>("classes", [](PresetHeader& h) -> std::vector<std::string>& { return h.classes; },
                                    "the classes tracked and evaluated (required)"),
      aliases_key(),
      string_list_key<PresetHeader>("base", [](PresetHeader& h) -> std::vector<std::string>& { return h.base; },
                                    "classes named in training (the paper's Base)"),
      string_list_key<PresetHeader>("novel", [](PresetHeader& h) -> std::vector<std::string>& { return h.novel; },
                                    "classes never named in training (Novel: shown to the LM as `Unknown`)"),
  };
  return keys;
}

}  // namespace

std::string preset_header_reference() {
  return "| key | values | default | what it does |\n|---|---|---|---|\n" + header_keys().reference_rows();
}

DatasetPreset load_preset(const std::string& path) {
  DatasetPreset p;
  p.path = path;
  std::vector<std::string> chain = {file_identity(path)};
  p.root = resolve_preset_document(path, chain);
  check_known_keys(p.root, path, "", joined_names({header_keys().names(), kSectionNames}));
  PresetHeader h;
  header_keys().apply(p.root, path, "", h);
  p.dataset = h.dataset;
  if (p.dataset.empty()) throw Error(path + ": dataset: missing");
  if (h.classes.empty()) throw Error(path + ": classes: missing or empty");
  try {
    p.split = ClassSplit(h.classes, h.aliases, h.base, h.novel);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return p;
}

}  // namespace nova
