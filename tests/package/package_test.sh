#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The installed package, used as a new user would use it (CTest label "package"):
#   package_test.sh STEP BUILD_DIR WORK_DIR VERSION
#   install    `make install BUILD=BUILD_DIR PREFIX=WORK_DIR/prefix` (the README's command),
#              check the installed tree and run the installed CLI on bunny (the reference
#              for the consumers)
#   cmake      out-of-tree consumer (this directory) with find_package(specsimp CONFIG)
#   pkgconfig  the same main.cpp built with `pkg-config --cflags --libs specsimp`
#   asan       main.cpp under AddressSanitizer + UBSan, no -march, and abi_probe.cpp with
#              -march=native, against the installed (uninstrumented) library; a consumer
#              compiled without the package's flags is refused at compile time
#   cli        the installed CLI: --version, and `compare` drawing its pictures with the
#              installed plots script
# The consumers are compiled without any -march flag, whatever libspecsimp was built
# with: each runs the library example of docs/library.md (main.cpp) on tests/data/bunny.off and must print
# the metrics and write the mesh the installed `specsimp simplify --repair` does.
set -euo pipefail

STEP=$1 BUILD=$2 WORK=$3 VERSION=$4
SRC=$(cd "$(dirname "$0")/../.." && pwd)
PREFIX=$WORK/prefix
MESH=$SRC/tests/data/bunny.off
TARGET=600

fail() {
  echo "package test ($STEP): $*" >&2
  exit 1
}

# The metrics line of a run's output ("||C||_L ...").
metrics() { grep '^||C||_L ' "$1" || fail "no metrics line in $1"; }

# Runs a consumer executable on the mesh and compares it with the installed CLI's run.
check_consumer() {
  local exe=$1 name=$2
  "$exe" "$MESH" "$TARGET" "$WORK/$name.obj" >"$WORK/$name.txt" 2>"$WORK/$name.err" ||
    fail "$exe exited with $? ($(tail -n 1 "$WORK/$name.err"))"
  [ "$(metrics "$WORK/$name.txt")" = "$(metrics "$WORK/cli.txt")" ] ||
    fail "$name metrics differ from the CLI's: $(metrics "$WORK/$name.txt") vs $(metrics "$WORK/cli.txt")"
  cmp -s "$WORK/$name.obj" "$WORK/cli.obj" || fail "$name wrote another mesh than the CLI"
  echo "$name: $(metrics "$WORK/$name.txt") (the CLI's)"
}

pkg_config() { PKG_CONFIG_PATH=$(dirname "$(find "$PREFIX" -name specsimp.pc)") pkg-config "$@" specsimp; }

case $STEP in
  install)
    rm -rf "$WORK"
    mkdir -p "$WORK"
    # From ctest under `make test`: this make is no child of that one's job server.
    env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS make -C "$SRC" install BUILD="$BUILD" PREFIX="$PREFIX" \
      >"$WORK/install.txt" 2>&1 || fail "make install exited with $? ($WORK/install.txt: $(tail -n 2 "$WORK/install.txt"))"
    (cd "$PREFIX" && find . -type f -o -type l | sort) >"$WORK/installed.txt"
    for f in bin/specsimp include/specsimp/simplify.h include/specsimp/version.h \
             include/specsimp/abi.h share/specsimp/specsimp_plots.py \
             share/specsimp/specsimp_plots/__init__.py share/specsimp/specsimp_plots/figures.py \
             cmake/specsimp/specsimpConfig.cmake cmake/specsimp/specsimpConfigVersion.cmake \
             cmake/specsimp/specsimpTargets.cmake pkgconfig/specsimp.pc libspecsimp.so; do
      grep -q "/$f\$" "$WORK/installed.txt" || fail "not installed: $f"
    done
    "$PREFIX/bin/specsimp" simplify "$MESH" -o "$WORK/cli.obj" --target "$TARGET" --repair \
      >"$WORK/cli.txt" || fail "the installed CLI exited with $?"
    cat "$WORK/installed.txt"
    ;;
  cmake)
    # No CMAKE_PREFIX_PATH entry but the package's, no flags but the defaults.
    cmake -S "$SRC/tests/package" -B "$WORK/cmake-consumer" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_CXX_FLAGS= >"$WORK/cmake-consumer.txt" ||
      fail "configuring the consumer failed ($WORK/cmake-consumer.txt)"
    cmake --build "$WORK/cmake-consumer" >>"$WORK/cmake-consumer.txt" 2>&1 ||
      fail "building the consumer failed ($WORK/cmake-consumer.txt)"
    check_consumer "$WORK/cmake-consumer/readme_example" cmake
    ;;
  pkgconfig)
    [ "$(pkg_config --modversion)" = "$VERSION" ] || fail "specsimp.pc has version $(pkg_config --modversion)"
    # shellcheck disable=SC2046  # the flags are words
    c++ -std=c++17 -O2 "$SRC/tests/package/main.cpp" -o "$WORK/pkgconfig_example" \
      $(pkg_config --cflags --libs) -Wl,-rpath,"$(pkg_config --variable=libdir)"
    check_consumer "$WORK/pkgconfig_example" pkgconfig
    ;;
  asan)
    # shellcheck disable=SC2046
    c++ -std=c++17 -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer \
      "$SRC/tests/package/main.cpp" -o "$WORK/asan_example" \
      $(pkg_config --cflags --libs) -Wl,-rpath,"$(pkg_config --variable=libdir)"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1 \
      check_consumer "$WORK/asan_example" asan
    ! grep -q "Sanitizer" "$WORK/asan.err" || fail "sanitizer report: $(grep -m 1 Sanitizer "$WORK/asan.err")"
    # Allocations crossing the API both ways, with this machine's own instruction set.
    # shellcheck disable=SC2046
    c++ -std=c++17 -O1 -g -march=native -fsanitize=address,undefined -fno-omit-frame-pointer \
      "$SRC/tests/package/abi_probe.cpp" -o "$WORK/abi_probe" \
      $(pkg_config --cflags --libs) -Wl,-rpath,"$(pkg_config --variable=libdir)"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1 \
      "$WORK/abi_probe" 2>"$WORK/abi_probe.err" || fail "abi_probe: $(head -n 1 "$WORK/abi_probe.err")"
    # Without the package's flags Eigen would lay out and allocate its objects otherwise.
    if c++ -std=c++17 -fsyntax-only "$SRC/tests/package/main.cpp" \
        -I"$(pkg_config --variable=includedir)" $(pkg-config --cflags eigen3) 2>"$WORK/refused.txt"; then
      fail "a consumer compiled without the package's flags was not refused"
    fi
    grep -q "specsimp: compile with -DEIGEN_MAX_ALIGN_BYTES=64" "$WORK/refused.txt" ||
      fail "refused without the abi.h message: $(head -n 1 "$WORK/refused.txt")"
    echo "asan: no sanitizer report; a consumer without the package's flags is refused"
    ;;
  cli)
    [ "$("$PREFIX/bin/specsimp" --version)" = "specsimp $VERSION" ] ||
      fail "specsimp --version says '$("$PREFIX/bin/specsimp" --version)'"
    # Pictures need the installed plots script: the installed CLI never looks in the
    # source tree, and SPECSIMP_PLOTS (the override) must not be set here.
    env -u SPECSIMP_PLOTS -u SPECSIMP_REPORT_TEMPLATE "$PREFIX/bin/specsimp" compare "$MESH" --target "$TARGET" \
      --methods uniform --out "$WORK/compare" -q 2>"$WORK/compare.err" ||
      fail "compare exited with $? ($(tail -n 1 "$WORK/compare.err"))"
    grep -q '"pictures": true' "$WORK/compare/report.json" ||
      fail "compare drew no pictures: $(cat "$WORK/compare.err")"
    [ -s "$WORK/compare/fmap_all.png" ] || fail "no fmap_all.png"
    # The HTML report needs the installed template (share/specsimp/report_template.html)
    # when the build made one (web/node_modules present, see CMakeLists.txt).
    if [ -f "$BUILD/report_template.html" ]; then
      [ -f "$PREFIX/share/specsimp/report_template.html" ] || fail "no installed report template"
      [ -f "$PREFIX/share/specsimp/licenses/three.js-LICENSE" ] || fail "no three.js licence"
      grep -q '"html": true' "$WORK/compare/report.json" ||
        fail "compare wrote no report.html: $(cat "$WORK/compare.err")"
      grep -q 'id="specsimp-data"' "$WORK/compare/report.html" || fail "report.html has no data"
    fi
    echo "cli: specsimp $VERSION; compare drew its pictures with the installed script"
    ;;
  *)
    fail "unknown step"
    ;;
esac
