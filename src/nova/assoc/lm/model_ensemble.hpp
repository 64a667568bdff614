#pragma once
// A model directory is one model (config.json, model.safetensors, tokenizer.json,
// geo_components.safetensors) or an ensemble of models (ours): a directory whose ensemble.json
//   {"members": ["seed0", "seed1", "seed2"]}
// names member model directories inside it. The LM scorer asks every member the same questions
// and averages their p_yes (lm_scorer.hpp): trainings of one recipe that differ only in their seed
// disagree by a few points of AMOTA on a seed of scenes, and their mean varies less.
#include <string>
#include <vector>

namespace nova {

inline constexpr int kMaxEnsembleMembers = 16;

// The model directories to load: {model_dir} for a plain model, else the members (model_dir/name),
// in their listed order. Throws nova::Error (one line naming ensemble.json) on a malformed list, a
// member name that is not a plain name inside the directory, a missing or nested member, a name
// listed twice, or more than kMaxEnsembleMembers members.
std::vector<std::string> model_member_dirs(const std::string& model_dir);

}  // namespace nova
