# The Python module: the extension `_flexmech` (pybind11, Debian
# pybind11-dev) inside the pure-Python package `flexmech`, both put together in
# the build tree at ${FLEXMECH_PYTHON_DIR}/flexmech so that
#   PYTHONPATH=build/python python3 -c 'import flexmech'
# works right after the build, and installed under
# PREFIX/lib/python3/dist-packages (Debian python3 reads /usr/lib/python3/dist-packages).
# Python3 (Debian's /usr/bin/python3) was found in ../CMakeLists.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(FLEXMECH_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "where the build puts the flexmech package")
set(FLEXMECH_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the python3 the module is built for (its tests run it)")
set(package_dir ${FLEXMECH_PYTHON_DIR}/flexmech)

# NO_EXTRAS: no link-time optimisation (minutes of linking on two cores for no
# measurable gain: the work is in the libraries).
pybind11_add_module(flexmech_python MODULE NO_EXTRAS flexmech_py.cpp)
target_link_libraries(flexmech_python PRIVATE flexmech_commands)
target_compile_options(flexmech_python PRIVATE -Wall -Wextra)
set(FLEXMECH_PYTHON_INSTALL_DIR lib/python3/dist-packages/flexmech
    CACHE STRING "where `cmake --install` puts the flexmech Python package (relative to the prefix)")
# Installed, the module finds libflexmech*.so relative to itself, wherever the prefix is
# (cmake --install --prefix P chooses it after the build).
file(RELATIVE_PATH module_to_libdir /prefix/${FLEXMECH_PYTHON_INSTALL_DIR} /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(flexmech_python PROPERTIES
  OUTPUT_NAME _flexmech
  LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  INSTALL_RPATH "$ORIGIN/${module_to_libdir}")

# The pure-Python files, copied whenever they change (a build step, not a
# configure step, so that editing plots.py needs no re-configure).
set(python_sources __init__.py plots.py)
set(copied)
foreach(f ${python_sources})
  add_custom_command(OUTPUT ${package_dir}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/flexmech/${f} ${package_dir}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flexmech/${f})
  list(APPEND copied ${package_dir}/${f})
endforeach()
add_custom_target(flexmech_python_package ALL DEPENDS ${copied})
add_dependencies(flexmech_python flexmech_python_package)

install(TARGETS flexmech_python LIBRARY DESTINATION ${FLEXMECH_PYTHON_INSTALL_DIR})
list(TRANSFORM python_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/flexmech/)
install(FILES ${python_sources} DESTINATION ${FLEXMECH_PYTHON_INSTALL_DIR})
