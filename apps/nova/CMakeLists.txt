# The `nova` executable: every cmd_*.cpp here registers one subcommand.
#
# Start-up: libtorch (and what it pulls in) costs ~0.7 s and ~160 MB to load, so the files that
# need it — the commands `train`, `model`, `bench lm`, `bench train` and the `lm` scorer — are
# built into a separate module, libnova_lm.so, next to the binary. `nova` loads it only when a
# command or scorer it does not know is asked for (lm_module.cpp); `nova eval`, `simulate`,
# `track --scorer kinematic` and `version` never touch it.
file(GLOB nova_cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(nova_lm_srcs "")
foreach(src ${nova_cli_srcs})
  file(STRINGS ${src} uses_torch REGEX "#include [<\"](torch/|nova/model/|nova/train/|nova/assoc/lm/)")
  if(uses_torch)
    list(REMOVE_ITEM nova_cli_srcs ${src})
    list(APPEND nova_lm_srcs ${src})
  endif()
endforeach()
list(REMOVE_ITEM nova_cli_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

# The flag parser, the command registries and the helpers shared by both sides.
add_library(nova_cli SHARED ${nova_cli_srcs})
target_link_libraries(nova_cli PUBLIC nova_core nova_data nova_sim nova_track nova_assoc nova_experiment nova_eval
                      nova_viz nova_api ${CMAKE_DL_LIBS})
target_include_directories(nova_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(nova_cli PRIVATE -Wall -Wextra -Wno-unused-parameter -fno-semantic-interposition)
if(NOVA_WITH_TORCH)
  target_compile_definitions(nova_cli PRIVATE NOVA_WITH_TORCH=1)
endif()

add_executable(nova main.cpp)
target_link_libraries(nova PRIVATE nova_cli)
target_compile_options(nova PRIVATE -Wall -Wextra -Wno-unused-parameter)

if(NOVA_WITH_TORCH)
  add_library(nova_lm MODULE ${nova_lm_srcs})
  target_link_libraries(nova_lm PRIVATE nova_cli nova_model nova_assoc_lm nova_train)
  target_compile_options(nova_lm PRIVATE -Wall -Wextra -Wno-unused-parameter)
  # Beside the binary, where lm_module.cpp looks for it; built whenever `nova` is.
  set_target_properties(nova_lm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(nova nova_lm)
endif()
