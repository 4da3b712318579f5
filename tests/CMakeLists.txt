# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)

set(SPECSIMP_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# What the tests share: meshes built in code, data paths, running the CLI. Built once.
add_library(specsimp_test_support STATIC test_meshes.cpp cli_run.cpp)
target_link_libraries(specsimp_test_support PUBLIC specsimp::specsimp)
target_include_directories(specsimp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(specsimp_test_support PUBLIC
  SPECSIMP_TEST_DATA_DIR="${SPECSIMP_TEST_DATA_DIR}"
  SPECSIMP_CLI="$<TARGET_FILE:specsimp_cli>")

# specsimp_add_test(NAME [SLOW]): one gtest executable from NAME.cpp. SLOW labels its tests
# `slow` (seconds each): `make test-quick` (ctest -LE slow) leaves them out.
function(specsimp_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE specsimp_test_support GTest::gtest GTest::gtest_main)
  if("SLOW" IN_LIST ARGN)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS slow)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

specsimp_add_test(mesh_test)
specsimp_add_test(repair_test)
specsimp_add_test(edit_mesh_test)
specsimp_add_test(io_test)
specsimp_add_test(io_errors_test)
specsimp_add_test(matrix_market_test)
specsimp_add_test(ply_layouts_test)
specsimp_add_test(attributes_test)
specsimp_add_test(files_test)
specsimp_add_test(operators_test)
specsimp_add_test(degenerate_faces_test)
specsimp_add_test(eigen_test)
specsimp_add_test(metrics_test)
specsimp_add_test(closest_point_test)
specsimp_add_test(partition_test)
specsimp_add_test(candidate_queue_test)
specsimp_add_test(plan_test)
specsimp_add_test(options_test)
specsimp_add_test(simplify_test SLOW)
specsimp_add_test(global_stage_test SLOW)
specsimp_add_test(polish_test SLOW)
specsimp_add_test(own_part_test)
specsimp_add_test(hierarchy_test SLOW)
specsimp_add_test(simplify_adversarial_test SLOW)
specsimp_add_test(progress_test SLOW)
specsimp_add_test(fast_estimators_test)
specsimp_add_test(spin_team_test)
specsimp_add_test(geometric_term_test SLOW)
specsimp_add_test(step_weight_test SLOW)
specsimp_add_test(key_seed_test)
specsimp_add_test(scale_invariant_test SLOW)
specsimp_add_test(baselines_test)
specsimp_add_test(keep_test SLOW)
specsimp_add_test(cli_test)
specsimp_add_test(cli_robustness_test)
specsimp_add_test(cli_many_test)
specsimp_add_test(cli_hierarchy_test)
specsimp_add_test(compare_test SLOW)
target_link_libraries(compare_test PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
add_dependencies(compare_test specsimp_cli)
add_dependencies(cli_test specsimp_cli)
target_link_libraries(options_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(options_test specsimp_cli)
# The progress line and closing words of `simplify`: on a pseudo-terminal end to end, and
# their text from apps/progress_line.cpp itself.
specsimp_add_test(cli_progress_test)
add_dependencies(cli_progress_test specsimp_cli)
target_sources(cli_progress_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/progress_line.cpp)
target_include_directories(cli_progress_test PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_robustness_test specsimp_cli)
add_dependencies(cli_many_test specsimp_cli)
add_dependencies(cli_hierarchy_test specsimp_cli)
target_link_libraries(cli_many_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(cli_hierarchy_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(cli_robustness_test PRIVATE nlohmann_json::nlohmann_json)
specsimp_add_test(cli_safety_test)
add_dependencies(cli_safety_test specsimp_cli)
target_link_libraries(cli_safety_test PRIVATE nlohmann_json::nlohmann_json)
specsimp_add_test(report_html_cli_test)
add_dependencies(report_html_cli_test specsimp_cli)
target_compile_definitions(report_html_cli_test PRIVATE
  SPECSIMP_TEST_REPORT_TEMPLATE=$<BOOL:${SPECSIMP_HAVE_REPORT_TEMPLATE}>)

# The picture script of `specsimp compare` and its package scripts/specsimp_plots/
# (Python: numpy, scipy, matplotlib), alone and run by the CLI's compare.
set(SPECSIMP_PLOTS_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python interpreter with numpy, scipy and matplotlib, for scripts/specsimp_plots.py")
add_test(NAME plots_test
  COMMAND ${SPECSIMP_PLOTS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.py
          --script ${PROJECT_SOURCE_DIR}/scripts/specsimp_plots.py
          --cli $<TARGET_FILE:specsimp_cli>)
set_tests_properties(plots_test PROPERTIES TIMEOUT 600 LABELS slow)

# The Python module (python/): its pytest suite, against the module of this build tree.
if(TARGET _specsimp)
  add_test(NAME python_test
    COMMAND ${SPECSIMP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_test PROPERTIES TIMEOUT 600 LABELS slow ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SPECSIMP_CLI=$<TARGET_FILE:specsimp_cli>;SPECSIMP_BUILD_DIR=${PROJECT_BINARY_DIR};SPECSIMP_PYTHON_INSTALL_DIR=${SPECSIMP_PYTHON_INSTALL_DIR}")
endif()

# The HTML report in a real browser (web/test/report_test.mjs): headless Chromium
# (Debian's chromium, SwiftShader WebGL) driven by playwright-core from web/node_modules,
# both installed by scripts/install-deps. Needs the report template (see the top-level
# CMakeLists.txt); not in sanitizer or fuzz builds (the browser is not what they check).
if(SPECSIMP_HAVE_REPORT_TEMPLATE AND NOT SPECSIMP_SANITIZE AND NOT SPECSIMP_FUZZ)
  add_test(NAME report_html_test
    COMMAND ${SPECSIMP_NODE} ${PROJECT_SOURCE_DIR}/web/test/report_test.mjs
            --cli $<TARGET_FILE:specsimp_cli> --data ${SPECSIMP_TEST_DATA_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/report_html_test)
  set_tests_properties(report_html_test PROPERTIES TIMEOUT 180 LABELS slow)
endif()

# The installed package as a new user meets it (package/package_test.sh): install into
# a temporary prefix, out-of-tree consumers through find_package and pkg-config, one
# under ASan, the installed CLI. Not in sanitizer or fuzz builds: a consumer of their
# instrumented library would need the sanitizer runtimes.
if(NOT SPECSIMP_SANITIZE AND NOT SPECSIMP_FUZZ)
  set(SPECSIMP_PACKAGE_STEPS install cmake pkgconfig asan cli)
  foreach(step IN LISTS SPECSIMP_PACKAGE_STEPS)
    add_test(NAME package_${step}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.sh ${step}
              ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package ${PROJECT_VERSION})
    set_tests_properties(package_${step} PROPERTIES LABELS "package;slow" TIMEOUT 300
                                                    FIXTURES_REQUIRED specsimp_package)
  endforeach()
  set_tests_properties(package_install PROPERTIES FIXTURES_SETUP specsimp_package
                                                  FIXTURES_REQUIRED "")
endif()
# The library example of docs/library.md is tests/package/main.cpp, verbatim.
add_test(NAME package_readme_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/readme_example_test.sh)
set_tests_properties(package_readme_example PROPERTIES LABELS package)
# The README's command-line quick start, as written, with this build's CLI (not in sanitizer
# or fuzz builds: what it checks is the README, not memory errors).
if(NOT SPECSIMP_SANITIZE AND NOT SPECSIMP_FUZZ)
  add_test(NAME readme_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/readme_cli_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(readme_cli PROPERTIES LABELS "package;slow" TIMEOUT 600)
endif()
if(TARGET _specsimp)
  # The README's Python quick start, as written, with the module of this build tree.
  add_test(NAME readme_python
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/readme_python_test.sh ${SPECSIMP_PYTHON_EXECUTABLE})
  set_tests_properties(readme_python PROPERTIES LABELS package TIMEOUT 300
                                                ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  # `pip install` of a clean copy of the source into a virtual environment, then the pytest
  # suite and the README's Python quick start against the installed package
  # (package/pip_install_test.sh; its CMake build directory is kept in pip/cmake).
  if(NOT SPECSIMP_SANITIZE AND NOT SPECSIMP_FUZZ)
    add_test(NAME package_pip_install
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/pip_install_test.sh
              ${CMAKE_CURRENT_BINARY_DIR}/pip $<TARGET_FILE:specsimp_cli>)
    set_tests_properties(package_pip_install PROPERTIES LABELS "package;slow" TIMEOUT 1800)
  endif()
endif()
