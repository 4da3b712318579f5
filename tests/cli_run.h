// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running the specsimp command-line tool from a test.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace specsimp::test {

struct CliRun {
  int code = -1;     ///< exit code, -1 if killed by a signal
  std::string out;   ///< standard output
  std::string err;   ///< standard error
};

/// Runs `specsimp ARGS` (through the shell) and captures its output. `shell_setup`, when
/// given, runs first in the same shell (a limit: "ulimit -f 1").
CliRun run_cli(const std::string& args, const std::string& shell_setup = "");

/// Number of '\n' in `s`.
int count_lines(const std::string& s);

/// A fresh, empty directory for one test's files: `name` in this process's scratch
/// directory (scratch_path()).
std::filesystem::path fresh_dir(const std::string& name);

/// `name` in this process's scratch directory, TMPDIR/specsimp_test_PID, made on first
/// use and removed with everything in it when the process ends, unless a test failed:
/// then it stays for a look, and stderr says where.
std::filesystem::path scratch_path(const std::string& name);

/// The whole contents of a file ("" if it cannot be read).
std::string slurp(const std::filesystem::path& path);

/// Expects exit `code`, exactly one line on stderr, containing every one of `needles`.
inline void expect_one_line(const CliRun& r, int code, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << r.err;
}

}  // namespace specsimp::test
