# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module `specsimp` (pybind11): a compiled part, specsimp._specsimp, and the
# pure Python package around it (python/specsimp/*.py: keyword arguments, checks of the
# arrays, scipy.sparse results, the exception classes).
#
# From the build tree:  PYTHONPATH=BUILD/python /usr/bin/python3 -c "import specsimp"
# Installed by `make install PREFIX=DIR` into DIR/SPECSIMP_PYTHON_INSTALL_DIR, or by
# `pip install .` (setup.py: SPECSIMP_PYTHON_WHEEL, below).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # The system interpreter: the one with numpy and scipy (Debian packages).
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "specsimp: Python module not built (needs pybind11-dev and python3-dev; "
                 "scripts/install-deps installs them)")
  return()
endif()

# For tests/CMakeLists.txt (python_test): the interpreter the module is built for.
set(SPECSIMP_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")

# Relative to the install prefix: where the interpreter looks for packages of that prefix
# (Debian: lib/python3.X/dist-packages, which /usr/local's python3 searches).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE SPECSIMP_DEFAULT_PYTHON_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX REPLACE "^local/" "" SPECSIMP_DEFAULT_PYTHON_DIR "${SPECSIMP_DEFAULT_PYTHON_DIR}")
set(SPECSIMP_PYTHON_INSTALL_DIR "${SPECSIMP_DEFAULT_PYTHON_DIR}" CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the prefix")

set(SPECSIMP_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/specsimp)
pybind11_add_module(_specsimp MODULE NO_EXTRAS module.cpp convert.cpp)
target_link_libraries(_specsimp PRIVATE specsimp::specsimp)
target_compile_options(_specsimp PRIVATE ${SPECSIMP_WARNINGS})
file(RELATIVE_PATH SPECSIMP_LIBDIR_FROM_PYTHON
     ${CMAKE_INSTALL_PREFIX}/${SPECSIMP_PYTHON_INSTALL_DIR}/specsimp ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(_specsimp PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${SPECSIMP_PYTHON_PACKAGE_DIR}
  INSTALL_RPATH "$ORIGIN/${SPECSIMP_LIBDIR_FROM_PYTHON}")

# The pure Python part is copied beside the compiled one in the build tree.
set(SPECSIMP_PYTHON_SOURCES __init__.py _errors.py _arrays.py __init__.pyi py.typed)
foreach(f IN LISTS SPECSIMP_PYTHON_SOURCES)
  configure_file(specsimp/${f} ${SPECSIMP_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
  list(APPEND SPECSIMP_PYTHON_FILES ${CMAKE_CURRENT_SOURCE_DIR}/specsimp/${f})
endforeach()

add_dependencies(specsimp_installables _specsimp)
install(TARGETS _specsimp LIBRARY DESTINATION ${SPECSIMP_PYTHON_INSTALL_DIR}/specsimp)
install(FILES ${SPECSIMP_PYTHON_FILES} DESTINATION ${SPECSIMP_PYTHON_INSTALL_DIR}/specsimp)

# A wheel (setup.py runs `cmake --install BUILD --component wheel --prefix BUILD_LIB`): the
# compiled module and libspecsimp, under its soname, in the package directory, where the
# module finds it by RPATH $ORIGIN; setuptools adds the pure Python files. The library's
# own dependencies (TBB, CGAL's GMP and MPFR, METIS, CHOLMOD) stay the system's.
if(SPECSIMP_PYTHON_WHEEL)
  set_property(TARGET _specsimp PROPERTY INSTALL_RPATH "$ORIGIN")
  install(TARGETS _specsimp LIBRARY DESTINATION specsimp COMPONENT wheel EXCLUDE_FROM_ALL)
  install(FILES $<TARGET_FILE:specsimp> DESTINATION specsimp COMPONENT wheel EXCLUDE_FROM_ALL
          RENAME libspecsimp.so.${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
endif()
