#include "nova/data/preset.hpp"

#include <filesystem>
#include <map>
#include <set>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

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

template <typename T>
void read_optional(const YAML::Node& node, const std::string& key, T& value, const std::string& path,
                   const std::string& section) {
  if (!node || !node[key]) return;
  try {
    value = node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw Error(path + ": " + section + "." + key + ": wrong type");
  }
}

template void read_optional<int>(const YAML::Node&, const std::string&, int&, const std::string&, const std::string&);
template void read_optional<double>(const YAML::Node&, const std::string&, double&, const std::string&,
                                    const std::string&);
template void read_optional<bool>(const YAML::Node&, const std::string&, bool&, const std::string&,
                                  const std::string&);
template void read_optional<std::string>(const YAML::Node&, const std::string&, std::string&, const std::string&,
                                         const std::string&);
template void read_optional<std::vector<std::string>>(const YAML::Node&, const std::string&,
                                                      std::vector<std::string>&, const std::string&,
                                                      const std::string&);

namespace {
// yaml-cpp keeps both entries of a repeated key and answers lookups with the first: a preset that
// sets `tracker:` twice would run with half of what it says. Line numbers are 1-based.
void reject_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& where) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "(complex key)";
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

}  // namespace

DatasetPreset load_preset(const std::string& path) {
  DatasetPreset p;
  p.path = path;
  std::vector<std::string> chain = {file_identity(path)};
  p.root = resolve_preset_document(path, chain);
  check_known_keys(p.root, path, "",
                   {"dataset", "classes", "aliases", "base", "novel", "tracker", "kinematic", "lm", "eval", "sim",
                    "train", "detector", "oracle"});
  read_optional(p.root, "dataset", p.dataset, path, "");
  if (p.dataset.empty()) throw Error(path + ": dataset: missing");
  std::vector<std::string> classes, base, novel;
  read_optional(p.root, "classes", classes, path, "");
  read_optional(p.root, "base", base, path, "");
  read_optional(p.root, "novel", novel, path, "");
  if (classes.empty()) throw Error(path + ": classes: missing or empty");
  std::map<std::string, std::string> aliases;
  if (p.root["aliases"]) {
    try {
      aliases = p.root["aliases"].as<std::map<std::string, std::string>>();
    } catch (const YAML::Exception&) {
      throw Error(path + ": aliases: expected a mapping of label: class");
    }
  }
  try {
    p.split = ClassSplit(classes, aliases, base, novel);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return p;
}

}  // namespace nova
