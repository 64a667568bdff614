#pragma once
// The crossval tests' stand-in for a trained model: its "directory" is the string
// "trained:a,b,..." naming the sequences it was trained on, so a probe scorer can refuse to track
// any of them (a planted fold-specific artefact that a leak would trigger).
#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace nova::testing {

inline std::string model_trained_on(const std::vector<std::string>& training) {
  std::string m = "trained:";
  for (const auto& t : training) m += t + ",";
  return m;
}

// The sequences a model_trained_on() string names.
inline std::set<std::string> sequences_trained_on(const std::string& model) {
  std::set<std::string> seen;
  for (std::size_t start = model.find(':') + 1; start < model.size();) {
    const std::size_t end = std::min(model.find(',', start), model.size());
    seen.insert(model.substr(start, end - start));
    start = end + 1;
  }
  return seen;
}

}  // namespace nova::testing
