// End-to-end tests of the specsimp command-line tool (exit codes, messages, JSON).
#include <specsimp/io.h>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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
  // Unique per process and call: CTest runs test cases in parallel processes.
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const std::string out = (dir / ("out_" + tag + ".txt")).string(),
                    err = (dir / ("err_" + tag + ".txt")).string();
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
  const std::string p =
      (fs::temp_directory_path() / ("specsimp_identity_" + std::to_string(::getpid()) + ".mtx")).string();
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
  const std::string p =
      (fs::temp_directory_path() / ("specsimp_small_" + std::to_string(::getpid()) + ".mtx")).string();
  specsimp::write_matrix_market(p, I);
  const CliRun r = run("eval " + data("bunny.off") + " " + data("bunny.off") + " --P " + p);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
}

TEST(Cli, SimplifyWritesMeshProjectionAndReport) {
  const fs::path dir = fs::temp_directory_path() / ("specsimp_cli_simplify_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "s.obj").string(), p = (dir / "s.mtx").string(),
                    rep = (dir / "s.json").string();
  const CliRun r = run("simplify " + data("sphere.obj") + " -o " + out + " --target 300 --P " + p +
                       " --report " + rep + " --eval-k 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const specsimp::Mesh m = specsimp::read_mesh(out);
  EXPECT_EQ(m.num_vertices(), 300);
  const Eigen::SparseMatrix<double> P = specsimp::read_matrix_market(p);
  EXPECT_EQ(P.rows(), 300);
  EXPECT_EQ(P.cols(), 642);
  const Eigen::VectorXd sums = P * Eigen::VectorXd::Ones(P.cols());
  EXPECT_LT((sums.array() - 1.0).abs().maxCoeff(), 1e-12);
  std::ifstream in(rep);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* key : {"\"parameters\"", "\"levels\"", "\"eigensolves\"", "\"seconds\"",
                          "\"metrics\"", "\"CL\"", "\"reached_target\": true"})
    EXPECT_NE(ss.str().find(key), std::string::npos) << key;
}

TEST(Cli, SimplifyRefusesNonManifoldAndRepairsOrientation) {
  const fs::path dir = fs::temp_directory_path() / ("specsimp_cli_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Three triangles on one edge.
  const std::string nm = (dir / "nm.off").string();
  std::ofstream(nm) << "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  const std::string out = (dir / "o.obj").string();
  fs::remove(out);
  const CliRun r = run("simplify " + nm + " -o " + out + " --target 4");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("edge (0, 1)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A quad whose two triangles disagree: repaired with a warning.
  const std::string un = (dir / "un.off").string();
  std::ofstream(un) << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 3 2\n";
  const CliRun r2 = run("simplify " + un + " -o " + out + " --target 3 -q");
  EXPECT_EQ(r2.code, 0) << r2.err;
  EXPECT_NE(r2.err.find("flipped 1 faces"), std::string::npos) << r2.err;
  EXPECT_TRUE(fs::exists(out));
}
