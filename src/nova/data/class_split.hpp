#pragma once
// Class names of a dataset preset: canonicalisation, aliases and the Base/Novel split that
// hybrid prompting and Base/Novel reporting use (docs/design.md §1.1–1.2).
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace nova {

enum class ClassGroup { Base, Novel, Unlisted };

class ClassSplit {
 public:
  ClassSplit() = default;
  // Throws nova::Error when base/novel name a class outside `classes`, overlap, or an alias
  // targets an unknown class.
  ClassSplit(std::vector<std::string> classes, std::map<std::string, std::string> aliases,
             std::vector<std::string> base, std::vector<std::string> novel);

  // Lower case, spaces and '-' → '_', then aliases resolved ("Person_sitting" → "pedestrian").
  std::string canonical(std::string_view raw) const;
  ClassGroup group(std::string_view canonical_label) const;
  bool is_known(std::string_view canonical_label) const;
  // The label hybrid prompting shows: Base labels as is, everything else "Unknown".
  std::string prompt_label(std::string_view canonical_label, bool hybrid = true) const;

  const std::vector<std::string>& classes() const { return classes_; }
  const std::vector<std::string>& base() const { return base_; }
  const std::vector<std::string>& novel() const { return novel_; }
  const std::map<std::string, std::string>& aliases() const { return aliases_; }

 private:
  std::vector<std::string> classes_;
  std::map<std::string, std::string> aliases_;
  std::vector<std::string> base_, novel_;
  std::set<std::string, std::less<>> base_set_, novel_set_, known_set_;
};

// Lower case, spaces and '-' → '_' (no alias resolution).
std::string normalise_label(std::string_view raw);

}  // namespace nova
