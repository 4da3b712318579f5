// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_run.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace specsimp::test {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun run_cli(const std::string& args, const std::string& shell_setup) {
  const fs::path dir = fs::temp_directory_path() / "specsimp_cli_test";
  fs::create_directories(dir);
  // Unique per process and call: CTest runs test cases in parallel processes.
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const fs::path out = dir / ("out_" + tag + ".txt"), err = dir / ("err_" + tag + ".txt");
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
  const fs::path dir =
      fs::temp_directory_path() / ("specsimp_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace specsimp::test
