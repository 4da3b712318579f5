# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets (fuzz/README.md). Configured only with -DSPECSIMP_FUZZ=ON and clang:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DSPECSIMP_FUZZ=ON
# The top-level CMakeLists.txt instruments everything with
# -fsanitize=fuzzer-no-link,address,undefined; the targets link libFuzzer's main.
set(SPECSIMP_FUZZ_TARGETS
  fuzz_read_obj fuzz_read_off fuzz_read_ply fuzz_read_stl fuzz_read_mtx fuzz_simplify)
foreach(name ${SPECSIMP_FUZZ_TARGETS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE specsimp::specsimp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE ${SPECSIMP_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
