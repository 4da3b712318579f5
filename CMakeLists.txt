# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(specsimp VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPECSIMP_BUILD_TESTS "Build the unit tests" ON)
option(SPECSIMP_WERROR "Treat warnings as errors" OFF)
option(SPECSIMP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SPECSIMP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies ASan + UBSan)" OFF)
option(SPECSIMP_BUILD_PYTHON
       "Build the Python module (pybind11; skipped when pybind11 or the interpreter is missing)" ON)
option(SPECSIMP_PYTHON_WHEEL
       "Install rules of a Python wheel (component `wheel`, used by setup.py): the module and libspecsimp side by side"
       OFF)

# Instruction set of the library's own code: the fast engine's O(k) vector updates gain
# 10-15 % from AVX2 + FMA (camel -> 250 vertices, bench/results/speed.md notes). "auto":
# -march=x86-64-v3 when the compiler takes it and the build machine runs it (the library
# then needs such a CPU); "native", "none", or any other -march value. The flag is PRIVATE
# to libspecsimp: the CLI, the tests and a consumer's code are compiled without it, and
# what crosses the API is safe whatever flags they use (see "Eigen's memory layout" below).
set(SPECSIMP_ARCH "auto" CACHE STRING "Target instruction set: auto, native, none or a -march value")
set(SPECSIMP_ARCH_FLAGS "")
if(SPECSIMP_ARCH STREQUAL "auto")
  include(CheckCXXCompilerFlag)
  include(CheckCXXSourceRuns)
  check_cxx_compiler_flag(-march=x86-64-v3 SPECSIMP_HAVE_X86_64_V3_FLAG)
  if(SPECSIMP_HAVE_X86_64_V3_FLAG)
    check_cxx_source_runs([=[
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
               __builtin_cpu_supports("bmi2") ? 0 : 1;
      }]=] SPECSIMP_HOST_RUNS_X86_64_V3)
  endif()
  if(SPECSIMP_HAVE_X86_64_V3_FLAG AND SPECSIMP_HOST_RUNS_X86_64_V3)
    set(SPECSIMP_ARCH_FLAGS -march=x86-64-v3)
  endif()
elseif(NOT SPECSIMP_ARCH STREQUAL "none")
  set(SPECSIMP_ARCH_FLAGS -march=${SPECSIMP_ARCH})
endif()

# ---- dependencies (all from Debian packages; see scripts/install-deps) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenMesh: only bench/subdivide needs it (built when it is found).
find_package(OpenMesh QUIET)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(PNG REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

set(SPECSIMP_WARNINGS -Wall -Wextra -Wno-unused-parameter)
if(SPECSIMP_WERROR)
  list(APPEND SPECSIMP_WARNINGS -Werror)
endif()
if(SPECSIMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPECSIMP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPECSIMP_FUZZ needs clang (CC=clang-14 CXX=clang++-14 cmake ...)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the library ----
# libspecsimp is a shared library: its private dependencies (TBB, CGAL with GMP and MPFR,
# METIS, CHOLMOD) are linked into it, so a consumer links libspecsimp and Eigen
# only and the installed package finds nothing but Eigen again. (A static libspecsimp
# would make every consumer link and find each of those itself.)
set(BUILD_SHARED_LIBS ON)
add_library(specsimp
  src/mesh/mesh.cpp
  src/mesh/repair.cpp
  src/mesh/prepare.cpp
  src/mesh/attributes.cpp
  src/mesh/edit_mesh.cpp
  src/mesh/projection_tracker.cpp
  src/mesh/input_surface.cpp
  src/errors.cpp
  src/io/text.cpp
  src/io/file.cpp
  src/io/obj.cpp
  src/io/off.cpp
  src/io/ply.cpp
  src/io/stl.cpp
  src/io/read_mesh.cpp
  src/io/write_mesh.cpp
  src/io/matrix_market.cpp
  src/operators/operators.cpp
  src/eigen/eigen.cpp
  src/metrics/metrics.cpp
  src/metrics/spectral_distance.cpp
  src/metrics/closest_point.cpp
  src/metrics/projection.cpp
  src/partition/partition.cpp
  src/simplify/plan.cpp
  src/simplify/own_part.cpp
  src/simplify/polish.cpp
  src/simplify/options.cpp
  src/simplify/simplify.cpp
  src/simplify/level_driver.cpp
  src/simplify/piece_work.cpp
  src/simplify/exact/exact_engine.cpp
  src/simplify/component_budget.cpp
  src/simplify/progress.cpp
  src/simplify/quadrics.cpp
  src/simplify/fast/fast_engine.cpp
  src/simplify/fast/fast_piece.cpp
  src/simplify/fast/ritz_basis.cpp
  src/simplify/fast/estimator.cpp
  src/simplify/fast/spin_team.cpp
  src/simplify/baselines/greedy.cpp
  src/simplify/baselines/qem.cpp
  src/job/dataset.cpp
  src/job/job.cpp
  src/job/report.cpp
)
add_library(specsimp::specsimp ALIAS specsimp)
target_sources(specsimp PRIVATE src/version.cpp)
configure_file(include/specsimp/version.h.in ${PROJECT_BINARY_DIR}/include/specsimp/version.h @ONLY)
target_include_directories(specsimp
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${SPECTRA_INCLUDE_DIR} ${METIS_INCLUDE_DIR} ${CHOLMOD_INCLUDE_DIR})
# The PUBLIC packages are found again by the installed package's specsimpConfig.cmake and
# required by specsimp.pc: keep SPECSIMP_PUBLIC_PACKAGES and SPECSIMP_PC_REQUIRES in step
# with this line.
target_link_libraries(specsimp
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb CGAL::CGAL nlohmann_json::nlohmann_json ${METIS_LIBRARY} ${CHOLMOD_LIBRARY})
set(SPECSIMP_PUBLIC_PACKAGES "Eigen3 3.3 NO_MODULE")  # find_dependency() arguments, one per entry
set(SPECSIMP_PC_REQUIRES "eigen3 >= 3.3")
# -fno-semantic-interposition: a shared library's own functions may be inlined into each
# other, as in a static one (nothing outside it replaces them: src/exports.map).
target_compile_options(specsimp PRIVATE ${SPECSIMP_WARNINGS} ${SPECSIMP_ARCH_FLAGS}
                                        -fno-semantic-interposition)
# The fast engine's hot loops of divisions and selects (the key's L_evd terms, the
# screening step) vectorise only without trapping math: it keeps the compiler from
# evaluating both sides of a select. It concerns the floating-point exception flags
# alone, which nothing reads, so every value stays the same. These two files include no
# CGAL code (CGAL's -frounding-math, which it needs, stays on).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/simplify/fast/fast_piece.cpp src/simplify/fast/estimator.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
# Only the API (namespace specsimp) is exported. The library's calls into its Eigen, CGAL and
# TBB template code then stay inside it: a consumer's copies of the same templates, compiled
# with its own flags (-O0, no -march), never replace them.
target_link_options(specsimp PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/exports.map)
set_property(TARGET specsimp APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/exports.map)
# Eigen's memory layout, the same on both sides of the API whatever the flags. Left to
# itself Eigen 3.4 aligns heap blocks and fixed-size members to 16 bytes in SSE2 code, 32
# under -mavx and 64 under -mavx512f, and allocates with plain malloc only at 16 bytes
# without -fsanitize=address (otherwise with its own allocator, which stores the block's
# start before it): a matrix that a -march=x86-64-v3 libspecsimp allocated and a consumer
# built without it freed was a "double free or corruption". Here, on every side: heap
# blocks 64-aligned through Eigen's allocator (freeing or resizing a block the other side
# allocated is then safe), fixed-size members 16-aligned (SSE2's layout).
# EIGEN_MAX_ALIGN_BYTES=16 would not do: AVX code still allocates 32-aligned blocks with
# Eigen's allocator then. include/specsimp/abi.h refuses a consumer compiled without these.
set(SPECSIMP_EIGEN_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=16)
# CGAL warns about Release builds without NDEBUG-style flags; CGAL_NDEBUG keeps its asserts off.
target_compile_definitions(specsimp PUBLIC ${SPECSIMP_EIGEN_DEFINITIONS} PRIVATE CGAL_NDEBUG)
target_compile_features(specsimp PUBLIC cxx_std_17)
set_target_properties(specsimp PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})  # 0.x: a minor release may break the ABI

# ---- the command-line tool ----
add_executable(specsimp_cli apps/specsimp.cpp apps/info.cpp apps/eval.cpp apps/simplify_command.cpp
  apps/simplify_many.cpp apps/report_json.cpp
  apps/compare.cpp apps/hks_colors.cpp apps/validators.cpp
  apps/report_html.cpp apps/progress_line.cpp)

# ---- what `make install` builds, checked before anything is installed ----
# `make install PREFIX=DIR` builds specsimp_installables first; a plain `cmake --install BUILD` after
# a partial build (`make cli`) stops here, before copying anything, naming what is missing
# (rather than installing half a prefix).
# (The CLI depends on the report template; python/CMakeLists.txt adds the module.)
add_custom_target(specsimp_installables)
add_dependencies(specsimp_installables specsimp specsimp_cli)
set(SPECSIMP_INSTALLED_FILES "$<TARGET_FILE:specsimp>;$<TARGET_FILE:specsimp_cli>")
string(APPEND SPECSIMP_INSTALLED_FILES "$<$<TARGET_EXISTS:_specsimp>:;$<TARGET_FILE:_specsimp>>")
string(APPEND SPECSIMP_INSTALLED_FILES
       "$<$<TARGET_EXISTS:specsimp_report_template>:;${PROJECT_BINARY_DIR}/report_template.html>")
install(CODE "
  foreach(f IN ITEMS ${SPECSIMP_INSTALLED_FILES})
    if(NOT EXISTS \"\${f}\")
      message(FATAL_ERROR \"specsimp: \${f} is not built; nothing was installed. Run \"
                          \"`make install PREFIX=DIR` or `cmake --build ${PROJECT_BINARY_DIR} \"
                          \"--target specsimp_installables` first.\")
    endif()
  endforeach()")

# `compare` draws its pictures with scripts/specsimp_plots.py (python3-matplotlib; the
# entry point of the package scripts/specsimp_plots/, installed beside it): the
# source tree's when the executable runs from this build directory, else the installed
# copy at this path relative to the executable.
file(RELATIVE_PATH SPECSIMP_PLOTS_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/specsimp/specsimp_plots.py)
# The HTML report's template (apps/report_html.h): web/src with three.js and uPlot, bundled
# by web/build.mjs (node, esbuild) from web/node_modules, which only scripts/install-deps
# fills (npm ci, versions pinned by web/package-lock.json): nothing is fetched here. Without
# web/node_modules the CLI writes everything but report.html, saying so in one line.
set(SPECSIMP_REPORT_TEMPLATE ${PROJECT_BINARY_DIR}/report_template.html)
file(RELATIVE_PATH SPECSIMP_REPORT_TEMPLATE_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/specsimp/report_template.html)
find_program(SPECSIMP_NODE node)
set(SPECSIMP_WEB_MODULES ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules)
if(SPECSIMP_NODE AND EXISTS ${SPECSIMP_WEB_MODULES}/.package-lock.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPECSIMP_WEB_MODULES}/.package-lock.json)
  add_custom_command(OUTPUT ${SPECSIMP_REPORT_TEMPLATE}
    COMMAND ${SPECSIMP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/build.mjs ${SPECSIMP_REPORT_TEMPLATE}
    DEPENDS web/build.mjs web/src/report.js web/src/report.css web/src/template.html
            web/package-lock.json ${SPECSIMP_WEB_MODULES}/.package-lock.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/web
    COMMENT "Bundling the HTML report template (web/build.mjs)" VERBATIM)
  add_custom_target(specsimp_report_template ALL DEPENDS ${SPECSIMP_REPORT_TEMPLATE})
  add_dependencies(specsimp_cli specsimp_report_template)
  install(FILES ${SPECSIMP_REPORT_TEMPLATE} DESTINATION ${CMAKE_INSTALL_DATADIR}/specsimp)
  install(FILES ${SPECSIMP_WEB_MODULES}/three/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/specsimp/licenses
          RENAME three.js-LICENSE)
  install(FILES ${SPECSIMP_WEB_MODULES}/uplot/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/specsimp/licenses
          RENAME uPlot-LICENSE)
  set(SPECSIMP_HAVE_REPORT_TEMPLATE ON)
else()
  message(WARNING "web/node_modules or node missing: `specsimp compare` and `simplify "
                  "--report-html` will not write report.html (run scripts/install-deps)")
  set(SPECSIMP_HAVE_REPORT_TEMPLATE OFF)
endif()
target_compile_definitions(specsimp_cli PRIVATE
  SPECSIMP_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SPECSIMP_SOURCE_PLOTS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/specsimp_plots.py"
  SPECSIMP_INSTALLED_PLOTS_SCRIPT="${SPECSIMP_PLOTS_FROM_BINDIR}"
  SPECSIMP_BUILD_REPORT_TEMPLATE="${SPECSIMP_REPORT_TEMPLATE}"
  SPECSIMP_INSTALLED_REPORT_TEMPLATE="${SPECSIMP_REPORT_TEMPLATE_FROM_BINDIR}")
# Installed, the CLI finds libspecsimp relative to itself, wherever the prefix is.
file(RELATIVE_PATH SPECSIMP_LIBDIR_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(specsimp_cli PROPERTIES
  OUTPUT_NAME specsimp
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/${SPECSIMP_LIBDIR_FROM_BINDIR}")
target_link_libraries(specsimp_cli PRIVATE specsimp::specsimp CLI11::CLI11
                                           nlohmann_json::nlohmann_json)
target_compile_options(specsimp_cli PRIVATE ${SPECSIMP_WARNINGS})

# ---- installation: make install PREFIX=DIR (docs/library.md) ----
include(CMakePackageConfigHelpers)
set(SPECSIMP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/specsimp)
install(TARGETS specsimp EXPORT specsimpTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS specsimp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/specsimp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/specsimp/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/specsimp)
# The plots entry point and its package beside it (scripts/specsimp_plots/).
install(PROGRAMS scripts/specsimp_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/specsimp)
install(DIRECTORY scripts/specsimp_plots DESTINATION ${CMAKE_INSTALL_DATADIR}/specsimp
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(EXPORT specsimpTargets NAMESPACE specsimp:: DESTINATION ${SPECSIMP_CMAKE_DIR})
set(SPECSIMP_FIND_DEPENDENCIES "")
foreach(package IN LISTS SPECSIMP_PUBLIC_PACKAGES)
  string(APPEND SPECSIMP_FIND_DEPENDENCIES "find_dependency(${package})\n")
endforeach()
configure_package_config_file(cmake/specsimpConfig.cmake.in
  ${PROJECT_BINARY_DIR}/specsimpConfig.cmake INSTALL_DESTINATION ${SPECSIMP_CMAKE_DIR})
# 0.x: a minor release may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/specsimpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/specsimpConfig.cmake
              ${PROJECT_BINARY_DIR}/specsimpConfigVersion.cmake
  DESTINATION ${SPECSIMP_CMAKE_DIR})
list(TRANSFORM SPECSIMP_EIGEN_DEFINITIONS PREPEND "-D" OUTPUT_VARIABLE SPECSIMP_PC_CFLAGS)
list(JOIN SPECSIMP_PC_CFLAGS " " SPECSIMP_PC_CFLAGS)
file(RELATIVE_PATH SPECSIMP_PREFIX_FROM_PCDIR ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" SPECSIMP_PREFIX_FROM_PCDIR "${SPECSIMP_PREFIX_FROM_PCDIR}")  # "../../" -> "../.."
configure_file(cmake/specsimp.pc.in ${PROJECT_BINARY_DIR}/specsimp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/specsimp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- the Python module (docs/python.md) ----
# Not in sanitizer or fuzz builds: an interpreter cannot load an ASan-instrumented
# extension without LD_PRELOAD of the sanitizer runtime.
if(SPECSIMP_BUILD_PYTHON AND NOT SPECSIMP_SANITIZE AND NOT SPECSIMP_FUZZ)
  add_subdirectory(python)
endif()

# ---- tests ----
if(SPECSIMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- fuzz targets (never part of `make test`; see fuzz/README.md) ----
if(SPECSIMP_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- benchmarks (never part of `make test`) ----
option(SPECSIMP_BUILD_BENCH "Build the benchmark tools" ON)
if(SPECSIMP_BUILD_BENCH)
  add_executable(rank_correlation bench/rank_correlation.cpp)
  target_link_libraries(rank_correlation PRIVATE specsimp::specsimp)
  add_executable(check_output bench/check_output.cpp)
  target_link_libraries(check_output PRIVATE specsimp::specsimp)
  set_target_properties(rank_correlation check_output PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  if(OpenMesh_FOUND)
    add_executable(subdivide bench/subdivide.cpp)
    target_link_libraries(subdivide PRIVATE specsimp::specsimp OpenMeshCore OpenMeshTools)
    set_target_properties(subdivide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  else()
    message(STATUS "OpenMesh not found: bench/subdivide is not built (apt-get install libopenmesh-dev)")
  endif()
endif()
