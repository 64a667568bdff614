#pragma once
// The language-model module, libnova_lm.so: the commands and the `lm` scorer that need libtorch,
// kept out of the `nova` binary so that commands which never touch a tensor start in milliseconds
// (apps/nova/CMakeLists.txt). Loading it runs its static registrations (NOVA_COMMAND,
// NOVA_SUBCOMMAND, NOVA_REGISTER_SCORER) into the registries the binary already holds.
#include <string>

namespace nova::cli {

// Loads the module once (later calls return the first outcome). Returns "" when it is loaded,
// else why not (not built, not found beside the binary, or the loader's message).
const std::string& load_lm_module();
// Where the module is looked for: beside the binary, then ../lib/nova/ (an installed tree).
std::string lm_module_path();

}  // namespace nova::cli
