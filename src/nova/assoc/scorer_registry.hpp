#pragma once
// Scorer registry: `nova track --scorer NAME` (and the benchmarks) build a PairScorer by name.
// A factory gets the preset and the command line's scorer options and returns the scorer together
// with its effective TrackerConfig (the preset's `tracker:` section plus the scorer's own overrides),
// so each scorer decides its lifecycle and feasibility rule from its own config section.
//
// Built in: "kinematic" and "oracle" (listed explicitly in scorer_registry.cpp). Scorers living in
// other libraries (the LM scorer, src/nova/assoc/lm/) register statically from a file of the
// program, e.g. apps/nova/scorer_lm.cpp, compiled into the on-demand module libnova_lm.so:
//
//   #include "nova/assoc/scorer_registry.hpp"
//   static nova::ScorerSetup make_lm(const nova::ScorerContext& ctx) {
//     nova::ScorerSetup s;
//     s.tracker = nova::tracker_config_from_preset(ctx.preset, "lm");   // tracker: + lm.tracker:
//     s.scorer = std::make_unique<LmScorer>(...ctx.option("model")...);
//     s.description = "...effective lm config...";
//     return s;
//   }
//   NOVA_REGISTER_SCORER("lm", make_lm);
//
// Scorer options come from the command line (`nova track --model DIR --adapter DIR ...`); a factory
// reads the ones it needs with ctx.option(name) and should reject missing ones with nova::Error.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nova/data/preset.hpp"
#include "nova/track/gt_matching.hpp"
#include "nova/track/pair_scorer.hpp"
#include "nova/track/tracker_config.hpp"

namespace nova {

struct ScorerContext {
  const DatasetPreset& preset;
  std::map<std::string, std::string> options;  // command-line scorer options by flag name
  // The option's value; throws nova::Error naming the flag when it is missing or empty.
  std::string option(const std::string& name) const;
  bool has_option(const std::string& name) const;
};

struct ScorerSetup {
  std::unique_ptr<PairScorer> scorer;
  std::optional<GtTie> gt_tie;  // set: the caller loads labels and ties every sequence first
  TrackerConfig tracker;     // effective tracker settings for this scorer
  std::string description;   // effective scorer settings, YAML-like, printed at the start of a run
};

using ScorerFactory = std::function<ScorerSetup(const ScorerContext&)>;

// All scorers by name (built-ins first, then those registered at start-up).
std::map<std::string, ScorerFactory>& scorer_registry();
void register_scorer(const std::string& name, ScorerFactory factory);
// Throws nova::Error listing the known scorers when `name` is not one.
ScorerSetup make_scorer(const std::string& name, const ScorerContext& context);
// True when `name` is registered (after trying the loader, below).
bool has_scorer(const std::string& name);
// Asked once, the first time a name is not registered: may load code that registers more scorers
// (the `nova` binary loads its language-model module, which holds "lm"). Returns "" on success,
// else why it could not, which the unknown-scorer error then quotes.
using ScorerLoader = std::function<std::string()>;
void set_scorer_loader(ScorerLoader loader);

// "a=1,b=2" → {a: 1, b: 2} added to `out` (later keys win); `where` prefixes errors
// ("nova track: --scorer-opt: expected key=value, got 'x'").
void parse_scorer_options(const std::string& text, const std::string& where, std::map<std::string, std::string>& out);

// The preset's `tracker:` section with `<scorer_section>.tracker:` applied on top.
TrackerConfig tracker_config_from_preset(const DatasetPreset& preset, const std::string& scorer_section);
// Applies `<scorer_section>.tracker:` (when present) on top of `config`.
void apply_scorer_tracker_section(const DatasetPreset& preset, const std::string& scorer_section,
                                  TrackerConfig& config);

struct ScorerRegistrar {
  ScorerRegistrar(const std::string& name, ScorerFactory factory) { register_scorer(name, std::move(factory)); }
};

// A scorer on the kinematic scorer's motion model (kinematic.noise / kinematic.report) may not set
// its own: throws nova::Error naming `<scorer_section>.tracker.motion` (or `.report`) when it does.
void reject_motion_keys(const DatasetPreset& preset, const std::string& scorer_section);

// The built-in kinematic scorer's factory (also used by benchmarks and tests).
ScorerSetup make_kinematic_scorer(const ScorerContext& context);
// The built-in oracle (assoc/oracle_scorer.hpp): the kinematic scorer's motion, lifecycle and
// gates, association by GT identity. The tie comes from the preset's optional section
//   oracle: {match: iou_3d | centre_distance, iou: 0.25, distance: 2.0, same_class: false}
// (default: centre_distance 2 m for nuScenes presets, else iou_3d 0.25, as the training labels).
ScorerSetup make_oracle_scorer(const ScorerContext& context);


}  // namespace nova

#define NOVA_SCORER_CONCAT_INNER(a, b) a##b
#define NOVA_SCORER_CONCAT(a, b) NOVA_SCORER_CONCAT_INNER(a, b)
#define NOVA_REGISTER_SCORER(name, factory) \
  static ::nova::ScorerRegistrar NOVA_SCORER_CONCAT(nova_scorer_registrar_, __LINE__)(name, factory)
