cmake_minimum_required(VERSION 3.22)
project(nova VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
# Installed binaries find the modules beside them: bin/ → lib/, lib/ → lib/, lib/nova/ → lib/.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN;$ORIGIN/..")

option(NOVA_WITH_TORCH "Build the language-model scorer, model and training (needs libtorch)" ON)
option(NOVA_BUILD_TESTS "Build the unit tests" ON)
option(NOVA_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# A sanitizer build of everything, e.g. -DNOVA_SANITIZE=address,undefined (README: "Sanitizer build").
set(NOVA_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list for every target (empty: none)")
if(NOVA_SANITIZE)
  add_compile_options(-fsanitize=${NOVA_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=${NOVA_SANITIZE})
endif()

find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCRE2 REQUIRED IMPORTED_TARGET libpcre2-8)

if(NOVA_WITH_TORCH)
  find_package(Torch QUIET)
  if(NOT Torch_FOUND)
    message(WARNING "libtorch not found: building without the LM scorer (NOVA_WITH_TORCH=OFF)")
    set(NOVA_WITH_TORCH OFF)
  endif()
endif()

# Where tests find the shared KITTI data (they skip when it is absent).
set(NOVA_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared datasets folder")

include(cmake/NovaModule.cmake)
if(NOVA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Modules, in dependency order: core <- data <- {sim, track, eval}; track <- assoc; model <- {assoc_lm, train}.
nova_module(core)
nova_module(data DEPS nova_core yaml-cpp nlohmann_json::nlohmann_json)
nova_module(sim DEPS nova_data)
nova_module(track DEPS nova_data)
nova_module(assoc DEPS nova_track)
nova_module(eval DEPS nova_data)
nova_module(experiment DEPS nova_assoc)
nova_module(viz DEPS nova_eval nova_data)
# The public per-frame API (nova/nova.hpp): OnlineTracker on the scorer registry.
nova_module(api DEPS nova_assoc nova_data ${CMAKE_DL_LIBS})
if(NOVA_WITH_TORCH)
  nova_module(model DEPS nova_data PkgConfig::PCRE2 TORCH)
  find_package(ICU REQUIRED COMPONENTS uc)  # NFC normalisation in the tokenizer
  target_link_libraries(nova_model PUBLIC ICU::uc)
  target_precompile_headers(nova_model PRIVATE <torch/torch.h>)
  # The language-model PairScorer: src/nova/assoc/lm/ (kept apart so assoc/ stays torch-free).
  nova_module(assoc_lm DIR assoc/lm DEPS nova_model nova_assoc TORCH)
  nova_module(train DEPS nova_model nova_assoc TORCH)
endif()

add_subdirectory(apps/nova)
# Python bindings (python/): on by default when Debian's python3-dev and pybind11-dev are found.
option(NOVA_BUILD_PYTHON "Build the Python module (import nova)" ON)
if(NOVA_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(NOVA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(cmake/NovaInstall.cmake)
add_subdirectory(bench)
if(NOVA_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
