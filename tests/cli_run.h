// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running the specsimp command-line tool from a test.
#include <filesystem>
#include <string>

namespace specsimp::test {

struct CliRun {
  int code = -1;     ///< exit code, -1 if killed by a signal
  std::string out;   ///< standard output
  std::string err;   ///< standard error
};

/// Runs `specsimp ARGS` (through the shell) and captures its output.
CliRun run_cli(const std::string& args);

/// Number of '\n' in `s`.
int count_lines(const std::string& s);

/// A fresh, empty directory for one test's files (unique per process).
std::filesystem::path fresh_dir(const std::string& name);

/// The whole contents of a file ("" if it cannot be read).
std::string slurp(const std::filesystem::path& path);

}  // namespace specsimp::test
