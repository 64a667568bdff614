#pragma once
// The language-model scorer ("lm") lives in the on-demand module libnova_lm.so, which needs
// libtorch (apps/nova/CMakeLists.txt). A program using the API loads it only when it asks for a
// scorer that is not built in, as the `nova` binary does.
#include <string>

namespace nova {

// Loads the module once: $NOVA_LM_MODULE when set, else beside this library — apps/nova/ in the
// build tree, nova/ in an installed lib/. Returns "" when loaded, else why not (later calls
// return the first outcome).
const std::string& load_lm_module_for_api();

// Loads the module at `path` (RTLD_GLOBAL, so libtorch's plugins resolve against it); "" when
// loaded, else why not (missing, or the loader's message). The `nova` binary uses it too.
std::string open_lm_module(const std::string& path);

}  // namespace nova
