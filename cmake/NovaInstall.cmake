# `cmake --install build --prefix P` lays nova out as a package a CMake project finds with
# find_package(nova) (P/lib/cmake/nova), linking nova::api (the per-frame API, nova/nova.hpp):
#   P/bin/nova                       the command line
#   P/lib/libnova_*.so               the modules; P/lib/nova/libnova_lm.so the LM module (loaded on demand)
#   P/include/nova/...               the headers, as under src/
#   P/lib/cmake/nova/                novaConfig.cmake, novaTargets.cmake
# Only the torch-free modules are exported as targets: the language-model scorer is reached at run
# time through libnova_lm.so, so a program using the API never links libtorch itself.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(NOVA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/nova)

set(nova_exported nova_core nova_data nova_sim nova_track nova_assoc nova_eval nova_experiment nova_viz nova_api)
foreach(t ${nova_exported})  # nova::api, nova::core, ... rather than nova::nova_api
  string(REGEX REPLACE "^nova_" "" short ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS ${nova_exported} EXPORT novaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT novaTargets NAMESPACE nova:: DESTINATION ${NOVA_INSTALL_CMAKEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/src/nova DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
# The binary and what it loads, so that an installed tree also runs `nova`.
install(TARGETS nova nova_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(NOVA_WITH_TORCH)
  install(TARGETS nova_model nova_assoc_lm nova_train LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS nova_lm LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/nova)
endif()

configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/novaConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/novaConfig.cmake INSTALL_DESTINATION ${NOVA_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/novaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/novaConfig.cmake ${CMAKE_BINARY_DIR}/novaConfigVersion.cmake
        DESTINATION ${NOVA_INSTALL_CMAKEDIR})
