// End-to-end tests of the specsimp command-line tool (exit codes, messages, JSON).
#include <specsimp/io.h>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / "specsimp_cli_test";
  fs::create_directories(dir);
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  const std::string cmd = std::string(SPECSIMP_CLI) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

std::string data(const std::string& name) { return specsimp::test::data_path(name); }

}  // namespace

TEST(Cli, HelpEverywhere) {
  for (const char* cmd : {"--help", "info --help", "eval --help"}) {
    const CliRun r = run(cmd);
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
}

TEST(Cli, InfoOnBunny) {
  const CliRun r = run("info " + data("bunny.off") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"vertices\": 3485"), std::string::npos);
  EXPECT_NE(r.out.find("\"genus\": 0"), std::string::npos);
  EXPECT_NE(r.out.find("\"components\": 1"), std::string::npos);
}

TEST(Cli, UsageErrorExits2WithOneLine) {
  const CliRun r = run("info");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  const CliRun r2 = run("frobnicate");
  EXPECT_EQ(r2.code, 2);
  EXPECT_EQ(count_lines(r2.err), 1) << r2.err;
}

TEST(Cli, InputErrorExits1WithOneLine) {
  const CliRun r = run("info /nonexistent/mesh.obj");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/mesh.obj"), std::string::npos);
}

TEST(Cli, EvalAgainstItselfWithIdentity) {
  const Eigen::Index n = 3485;
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  const std::string p = (fs::temp_directory_path() / "specsimp_identity.mtx").string();
  specsimp::write_matrix_market(p, I);
  const CliRun r = run("eval " + data("bunny.off") + " " + data("bunny.off") + " --P " + p +
                    " --k 30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto pos = r.out.find("\"CD\": ");
  ASSERT_NE(pos, std::string::npos);
  const double cd = std::atof(r.out.c_str() + pos + 6);
  EXPECT_LT(cd, 1e-8);
  for (const char* key : {"\"CL\"", "\"levd15\"", "\"eig_rel_err_15\"", "\"eig_rel_err_100\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
}

TEST(Cli, EvalWithClosestPointProjection) {
  const CliRun r = run("eval " + data("sphere.obj") + " " + data("sphere.obj") + " --k 20");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("closest-point"), std::string::npos);
}

TEST(Cli, EvalWrongSizedProjectionIsInputError) {
  Eigen::SparseMatrix<double> I(10, 10);
  I.setIdentity();
  const std::string p = (fs::temp_directory_path() / "specsimp_small.mtx").string();
  specsimp::write_matrix_market(p, I);
  const CliRun r = run("eval " + data("bunny.off") + " " + data("bunny.off") + " --P " + p);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
}
