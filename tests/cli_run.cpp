// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_run.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace specsimp::test {

namespace fs = std::filesystem;

namespace {

/// The process's scratch directory (scratch_path()). Removed by the process that made
/// it only: a forked child that returns through exit() must not take it away.
class ScratchDir {
 public:
  ScratchDir()
      : owner_(::getpid()),
        path_(fs::temp_directory_path() / ("specsimp_test_" + std::to_string(owner_))) {
    fs::remove_all(path_);  // a left-over of an earlier process with this pid
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    if (::getpid() != owner_) return;
    const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
    if (unit && unit->Failed()) {
      std::fprintf(stderr, "test files kept in %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  pid_t owner_;
  fs::path path_;
};

}  // namespace

fs::path scratch_path(const std::string& name) {
  static const ScratchDir dir;
  return dir.path() / name;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun run_cli(const std::string& args, const std::string& shell_setup) {
  // Unique per call (the scratch directory is the process's own).
  static int calls = 0;
  const std::string tag = std::to_string(++calls);
  const fs::path out = scratch_path("out_" + tag + ".txt"),
                 err = scratch_path("err_" + tag + ".txt");
  const std::string run = std::string(SPECSIMP_CLI) + " " + args;
  const std::string cmd = (shell_setup.empty() ? run : "(" + shell_setup + "; exec " + run + ")") +
                          " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = scratch_path(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace specsimp::test
