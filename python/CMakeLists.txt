# The Python module `nova`: build/python/nova/ (PYTHONPATH=build/python), installed to the
# interpreter's site-packages by `cmake --install`. Debian's interpreter and packages
# (python3-dev, pybind11-dev, python3-numpy): the `python3` first on PATH may be another one.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (Debian: pybind11-dev): the Python module is not built")
  return()
endif()
set(NOVA_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/nova)
pybind11_add_module(nova_python nova_module.cpp)
set_target_properties(nova_python PROPERTIES OUTPUT_NAME _nova LIBRARY_OUTPUT_DIRECTORY ${NOVA_PYTHON_DIR}
                      BUILD_RPATH "${CMAKE_BINARY_DIR};${CMAKE_BINARY_DIR}/apps/nova")
target_link_libraries(nova_python PRIVATE nova_api nova_cli)
target_compile_options(nova_python PRIVATE -Wall -Wextra -Wno-unused-parameter)
# The pure-Python part beside the extension, so the build tree imports like an installed one.
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/nova/${f} ${NOVA_PYTHON_DIR}/${f} COPYONLY)
endforeach()
set(NOVA_PYTHON_EXECUTABLE ${PYTHON_EXECUTABLE} CACHE INTERNAL "interpreter the module is built for (tests run it)")
execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'))"
                OUTPUT_VARIABLE NOVA_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
file(RELATIVE_PATH nova_python_to_lib /${NOVA_PYTHON_SITE}/nova /${CMAKE_INSTALL_LIBDIR})
set_target_properties(nova_python PROPERTIES INSTALL_RPATH "$ORIGIN/${nova_python_to_lib}")
install(TARGETS nova_python LIBRARY DESTINATION ${NOVA_PYTHON_SITE}/nova)
install(FILES nova/__init__.py nova/__init__.pyi nova/py.typed DESTINATION ${NOVA_PYTHON_SITE}/nova)
