// Registers the language-model scorer "lm" (src/nova/assoc/lm/lm_scorer_factory.hpp) for
// `nova track --scorer lm --model DIR [--adapter DIR]` and the benchmarks. Compiled into the
// on-demand module libnova_lm.so, so the registration runs when `nova` (or the API) loads it.
#include "nova/assoc/lm/lm_scorer_factory.hpp"

NOVA_REGISTER_SCORER("lm", nova::make_lm_scorer);

// `nova config keys` lists the `lm:` keys from the table that parses them.
#include "nova/assoc/lm/lm_config.hpp"
#include "nova/data/config_keys.hpp"

namespace {
const bool lm_reference_registered = [] {
  nova::config_reference_registry()["lm"] = {
      "`lm:` — the language-model scorer (src/nova/assoc/lm/lm_config.cpp; `--scorer-opt key=value` takes the same "
      "keys)",
      nova::lm_config_reference};
  return true;
}();
}  // namespace
