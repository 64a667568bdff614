nova_module_tests(core)
nova_module_tests(data)
nova_module_tests(sim DEPS nova_assoc nova_eval)
nova_module_tests(track)
nova_module_tests(assoc DEPS nova_eval)  # KITTI track + evaluate data test
nova_module_tests(eval DEPS nova_assoc)
nova_module_tests(viz)
nova_module_tests(experiment)
nova_module_tests(api)
# C++ tests of the command line's helpers (tests/cli/*.cpp; the *.sh there are the end-to-end tests below).
nova_module_tests(cli)
if(NOVA_WITH_TORCH)
  nova_module_tests(model LABELS torch)
  nova_module_tests(assoc_lm DIR assoc/lm LABELS torch)
  nova_module_tests(train LABELS torch)
endif()
# End-to-end tests of the nova command line (tests/cli/*.sh).
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME cli_${n} COMMAND bash ${t} $<TARGET_FILE:nova> ${CMAKE_SOURCE_DIR} ${NOVA_SHARED_DATA_DIR})
  set_tests_properties(cli_${n} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endforeach()
# The Python module's tests (tests/python/), with Debian's interpreter, when the module is built.
if(TARGET nova_python)
  add_test(NAME python_bindings COMMAND ${NOVA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(python_bindings PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;NOVA_BIN=$<TARGET_FILE:nova>;NOVA_SRC=${CMAKE_SOURCE_DIR};NOVA_SHARED_DATA=${NOVA_SHARED_DATA_DIR}")
endif()
# A sanitizer build (-DNOVA_SANITIZE): three tests cannot run as they are. Debian's python3 and the
# example project built against an installed nova are not instrumented, and an uninstrumented
# program that loads the sanitized libraries crashes before any nova code runs (the ASan runtime
# must come first); ASan's quarantine and shadow memory make peak RSS grow with everything
# allocated, so the streaming-memory bounds measure the sanitizer, not nova.
if(NOVA_SANITIZE)
  foreach(t cli_installed_package cli_streaming_memory python_bindings)
    if(TEST ${t})
      set_tests_properties(${t} PROPERTIES DISABLED TRUE)
    endif()
  endforeach()
endif()
