// Registers the language-model scorer "lm" (src/nova/assoc/lm/lm_scorer_factory.hpp) for
// `nova track --scorer lm --model DIR [--adapter DIR]` and the benchmarks. Compiled into the
// on-demand module libnova_lm.so, so the registration runs when `nova` (or the API) loads it.
#include "nova/assoc/lm/lm_scorer_factory.hpp"

NOVA_REGISTER_SCORER("lm", nova::make_lm_scorer);
