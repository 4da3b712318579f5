# SPDX-License-Identifier: GPL-3.0-or-later
# specsimp: every set-up step lives here and in scripts/install-deps.
BUILD  ?= build
JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
PREFIX ?= /usr/local

.PHONY: all deps configure cli build test test-quick sanitize fuzz-short demo install wheel docs clean

all: build

deps:
	./scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

# The library and the command-line tool only (no tests, no benchmarks).
cli: configure
	cmake --build $(BUILD) -j $(JOBS) --target specsimp_cli

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The edit-build-test loop: every test but those labelled slow (tests/CMakeLists.txt).
test-quick: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -LE slow

# ASan + UBSan build of the tests (build-asan/), see scripts/ci-sanitize.
sanitize: deps
	./scripts/ci-sanitize

# About a minute of libFuzzer over every target on the committed corpus (build-fuzz/).
fuzz-short: deps
	./scripts/fuzz -s 10

demo: cli
	./scripts/demo $(BUILD)

# Headers, libspecsimp.so, the CLI, its plots script and the HTML report's page, the CMake
# package, specsimp.pc and the Python module (docs/library.md, "Installing"): builds what it
# installs (specsimp_installables), whatever was built before.
install: configure
	cmake --build $(BUILD) -j $(JOBS) --target specsimp_installables
	cmake --install $(BUILD) --prefix $(PREFIX)

# The Python package as a wheel in dist/ (pyproject.toml, setup.py; docs/python.md).
wheel: deps
	/usr/bin/python3 -m build --wheel --no-isolation --outdir dist .

# The C++ API reference from the public headers (include/specsimp) into $(BUILD)/docs/html
# (doxygen; docs/Doxyfile). Fails on any undocumented or misdocumented declaration.
docs:
	./scripts/install-deps docs
	mkdir -p $(BUILD)/docs
	SPECSIMP_DOCS_OUT=$(BUILD)/docs doxygen docs/Doxyfile
	@echo "docs: $(BUILD)/docs/html/index.html"

clean:
	rm -rf $(BUILD)
