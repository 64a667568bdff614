#pragma once
// Dataset presets (configs/<dataset>.yaml): class names, aliases, the Base/Novel split, and one
// YAML section per module (tracker, kinematic, lm, eval, sim, train) that the module parses itself.
// Unknown top-level keys are errors, so a typo never silently falls back to a default.
//
// A preset may state only what differs from another: `extends: kitti.yaml` (a path relative to
// this preset's folder) reads that preset first and merges this one onto it — mappings key by key,
// lists and values replaced, a key set to `~` removed. Chains are allowed (8 deep, no cycles); the
// merged document is what every section parser sees, and errors name the extending file.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nova/data/class_split.hpp"

namespace nova {

struct DatasetPreset {
  std::string path;      // file it was read from
  std::string dataset;   // "kitti", "nuscenes", "v2x"
  ClassSplit split;
  YAML::Node root;       // the whole document, for printing the effective config
  // Section by name (e.g. "tracker"); a null node when absent.
  YAML::Node section(const std::string& name) const;
};

DatasetPreset load_preset(const std::string& path);
// Markdown table of the preset's own keys (dataset, classes, aliases, base, novel).
std::string preset_header_reference();

// Helpers for module section parsers: throw "path: section.key: message" errors.
void check_known_keys(const YAML::Node& node, const std::string& path, const std::string& section,
                      const std::vector<std::string>& allowed);


}  // namespace nova
