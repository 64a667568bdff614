#pragma once
// The language-model scorer's factory ("lm" in the scorer registry; apps/nova/scorer_lm.cpp
// registers it): loads the model (and merges an adapter), checks that its Base/Novel split and
// geometry frame are the preset's, and wires it as the preset's lm: section says — alone, with the
// preset's `tracker:` section and `lm.tracker:` on top (docs/design.md §1.5), or refining the
// kinematic scorer (lm.kinematic_prior, assoc/prior_fused_scorer.hpp), which then keeps its own
// lifecycle (tracker: + kinematic.tracker:) with `lm.tracker:` on top.
#include <optional>

#include "nova/assoc/scorer_registry.hpp"
#include "nova/model/prompt.hpp"

namespace nova {

// The geometry frame a preset's models must have: its train.geometry_frame, when it states one
// (nullopt otherwise). The scorer refuses a model in another frame; `nova model init` gives a new
// model this one. Throws "PRESET: train.geometry_frame: unknown geometry frame ..." on a bad word.
std::optional<model::GeometryFrame> preset_geometry_frame(const DatasetPreset& preset);

// Options: model, adapter, and the `--scorer-opt` keys of lm_config.hpp. Throws nova::Error (one
// line) on a missing or mismatched model.
ScorerSetup make_lm_scorer(const ScorerContext& context);

}  // namespace nova
