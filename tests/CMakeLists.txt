find_package(GTest REQUIRED)
include(GoogleTest)

set(SPECSIMP_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

function(specsimp_add_test name)
  add_executable(${name} ${name}.cpp test_meshes.cpp)
  target_link_libraries(${name} PRIVATE specsimp::specsimp GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SPECSIMP_TEST_DATA_DIR="${SPECSIMP_TEST_DATA_DIR}"
    SPECSIMP_CLI="$<TARGET_FILE:specsimp_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

specsimp_add_test(mesh_test)
specsimp_add_test(repair_test)
specsimp_add_test(edit_mesh_test)
specsimp_add_test(io_test)
specsimp_add_test(operators_test)
specsimp_add_test(eigen_test)
specsimp_add_test(metrics_test)
specsimp_add_test(closest_point_test)
specsimp_add_test(partition_test)
specsimp_add_test(simplify_test)
specsimp_add_test(simplify_adversarial_test)
specsimp_add_test(baselines_test)
specsimp_add_test(cli_test)
specsimp_add_test(compare_test)
target_link_libraries(compare_test PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
add_dependencies(compare_test specsimp_cli)
add_dependencies(cli_test specsimp_cli)

# The picture script of `specsimp compare` (Python: numpy, scipy, matplotlib).
set(SPECSIMP_PLOTS_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python interpreter with numpy, scipy and matplotlib, for scripts/specsimp_plots.py")
add_test(NAME plots_test
  COMMAND ${SPECSIMP_PLOTS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.py
          --script ${PROJECT_SOURCE_DIR}/scripts/specsimp_plots.py)
set_tests_properties(plots_test PROPERTIES TIMEOUT 600)
