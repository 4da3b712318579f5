# SPDX-License-Identifier: GPL-3.0-or-later
# A project outside specsimp's tree that uses the installed package as docs/library.md says
# (built by package_test.sh, never by specsimp's own build): main.cpp is docs/library.md's
# library example.
cmake_minimum_required(VERSION 3.20)
project(specsimp_consumer LANGUAGES CXX)

find_package(specsimp 0.2 CONFIG REQUIRED)

add_executable(readme_example main.cpp)
target_link_libraries(readme_example PRIVATE specsimp::specsimp)
