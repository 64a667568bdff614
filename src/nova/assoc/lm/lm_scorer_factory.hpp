#pragma once
// The language-model scorer's factory ("lm" in the scorer registry; apps/nova/scorer_lm.cpp
// registers it): loads the model (and merges an adapter), checks that its Base/Novel split and
// geometry frame are the preset's, and wires it as the preset's lm: section says — alone, with the
// preset's `tracker:` section and `lm.tracker:` on top (docs/design.md §1.5), or refining the
// kinematic scorer (lm.kinematic_prior, assoc/prior_fused_scorer.hpp), which then keeps its own
// lifecycle (tracker: + kinematic.tracker:) with `lm.tracker:` on top.
#include "nova/assoc/scorer_registry.hpp"

namespace nova {

// Options: model, adapter, and the `--scorer-opt` keys of lm_config.hpp. Throws nova::Error (one
// line) on a missing or mismatched model.
ScorerSetup make_lm_scorer(const ScorerContext& context);

}  // namespace nova
