// SPDX-License-Identifier: GPL-3.0-or-later
// End-to-end tests of the specsimp command-line tool (exit codes, messages, JSON).
#include <specsimp/io.h>
#include <specsimp/version.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

using specsimp::test::CliRun;
using specsimp::test::count_lines;
using specsimp::test::slurp;
CliRun run(const std::string& args) { return specsimp::test::run_cli(args); }

std::string data(const std::string& name) { return specsimp::test::data_path(name); }

}  // namespace

TEST(Cli, VersionIsTheLibrarysAndTheHeaders) {
  const CliRun r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("specsimp ") + specsimp::version() + "\n");
  EXPECT_STREQ(specsimp::version(), SPECSIMP_VERSION_STRING);
  EXPECT_EQ(SPECSIMP_VERSION_STRING, std::to_string(SPECSIMP_VERSION_MAJOR) + "." +
                                         std::to_string(SPECSIMP_VERSION_MINOR) + "." +
                                         std::to_string(SPECSIMP_VERSION_PATCH));
  EXPECT_EQ(SPECSIMP_VERSION, SPECSIMP_VERSION_MAJOR * 10000 + SPECSIMP_VERSION_MINOR * 100 +
                                  SPECSIMP_VERSION_PATCH);
}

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
      specsimp::test::scratch_path("identity.mtx").string();
  specsimp::write_matrix_market(p, I);
  const CliRun r = run("eval " + data("bunny.off") + " " + data("bunny.off") + " --P " + p +
                    " --k 30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto pos = r.out.find("\"CD\": ");
  ASSERT_NE(pos, std::string::npos);
  const double cd = std::atof(r.out.c_str() + pos + 6);
  EXPECT_LT(cd, 1e-8);
  for (const char* key : {"\"CL\"", "\"levd\"", "\"eig_rel_err_first\"", "\"eig_rel_err_all\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  // The diagonal heat kernel signature errors: one {t, err} per default time, 0 here.
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("hks_diag_err").size(), 3u);
  const double times[] = {0.001, 0.01, 0.1};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(j["hks_diag_err"][i].at("t").get<double>(), times[i]);
    EXPECT_LT(j["hks_diag_err"][i].at("err").get<double>(), 1e-8);
  }
  const CliRun text =
      run("eval " + data("bunny.off") + " " + data("bunny.off") + " --P " + p + " --k 30");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("diag. HKS rel. error (k=30): t=0.001 "), std::string::npos) << text.out;
}

TEST(Cli, EvalWithClosestPointProjection) {
  const CliRun r = run("eval " + data("sphere.obj") + " " + data("sphere.obj") + " --k 20");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("closest-point"), std::string::npos);
}

// The sphere's eigenvalues come in clusters of 1, 3, 5, 7, 9, ...: k = 20 cuts a
// cluster (a note), k = 16 falls between two.
TEST(Cli, EvalNotesACutThroughRepeatedEigenvalues) {
  const CliRun split = run("eval " + data("sphere.obj") + " " + data("sphere.obj") + " --k 20");
  ASSERT_EQ(split.code, 0) << split.err;
  EXPECT_NE(split.out.find("note: the input's eigenvalues 20 and 21"), std::string::npos)
      << split.out;
  const CliRun between =
      run("eval " + data("sphere.obj") + " " + data("sphere.obj") + " --k 16");
  ASSERT_EQ(between.code, 0) << between.err;
  EXPECT_EQ(between.out.find("note:"), std::string::npos) << between.out;
  const CliRun json = run("eval " + data("sphere.obj") + " " + data("sphere.obj") + " --k 16 --json");
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_GT(nlohmann::json::parse(json.out).at("cut_gap").get<double>(), 0.1);
  // simplify's closing evaluation says it too.
  const fs::path out = specsimp::test::scratch_path("cli_cut.off");
  const CliRun simp =
      run("simplify " + data("sphere.obj") + " -o " + out.string() + " --target 300 --eval-k 20");
  fs::remove(out);
  ASSERT_EQ(simp.code, 0) << simp.err;
  EXPECT_NE(simp.out.find("note: the input's eigenvalues 20 and 21"), std::string::npos)
      << simp.out;
}

TEST(Cli, EvalWrongSizedProjectionIsInputError) {
  Eigen::SparseMatrix<double> I(10, 10);
  I.setIdentity();
  const std::string p =
      specsimp::test::scratch_path("small.mtx").string();
  specsimp::write_matrix_market(p, I);
  const CliRun r = run("eval " + data("bunny.off") + " " + data("bunny.off") + " --P " + p);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
}

TEST(Cli, SimplifyWritesMeshProjectionAndReport) {
  const fs::path dir = specsimp::test::fresh_dir("cli_simplify");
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

TEST(Cli, ReportHasThePlanThatRan) {
  const fs::path dir = specsimp::test::fresh_dir("cli_plan");
  const std::string rep = (dir / "s.json").string();
  const CliRun r = run("simplify " + data("sphere.obj") + " -o " + (dir / "s.off").string() +
                       " --target 200 --partitions 2 --no-eval --report " + rep);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(specsimp::test::slurp(rep));
  const nlohmann::json& plan = report.at("plan");
  EXPECT_EQ(plan.at("method"), "fast");
  EXPECT_EQ(plan.at("input_vertices"), 642);
  EXPECT_EQ(plan.at("target"), 200);
  EXPECT_EQ(plan.at("k"), 30);
  EXPECT_EQ(plan.at("partitions"), 2);
  EXPECT_EQ(plan.at("global_stage"), true);
  EXPECT_EQ(plan.at("global_stage_from"), 400);
  EXPECT_EQ(plan.at("global_k"), 30);
  EXPECT_GE(plan.at("threads").get<int>(), 1);
  const nlohmann::json& levels = plan.at("levels");
  ASSERT_EQ(levels.size(), report.at("levels").size());
  for (size_t i = 0; i < levels.size(); ++i) {
    EXPECT_EQ(levels[i].at("target"), report["levels"][i].at("target")) << i;
    EXPECT_EQ(levels[i].at("k"), report["levels"][i].at("k")) << i;
    EXPECT_EQ(levels[i].at("global"), report["levels"][i].at("global")) << i;
  }
  EXPECT_EQ(levels.back().at("partitions"), 1);
  EXPECT_EQ(levels.back().at("cost_head"), 0);  // the global stage: plain L_evd
  EXPECT_EQ(plan.at("step_weight"), 0.0);       // partitioned: the marginal cost alone
  EXPECT_EQ(report.at("options").at("step_weight"), nullptr);
  EXPECT_EQ(plan.at("geometric_weight"), 300.0);  // partitioned
  EXPECT_EQ(report.at("options").at("geometric_weight"), nullptr);
  EXPECT_EQ(report.at("options").at("scale_invariant"), true);
  // One partition: the final stage, its options on the command line.
  const CliRun one = run("simplify " + data("sphere.obj") + " -o " + (dir / "t.off").string() +
                         " --target 150 --final-stage 2 --cost-head 10 --no-eval --report " + rep);
  ASSERT_EQ(one.code, 0) << one.err;
  const nlohmann::json final_plan = nlohmann::json::parse(specsimp::test::slurp(rep)).at("plan");
  EXPECT_EQ(final_plan.at("step_weight"), 2.0);  // one partition
  EXPECT_EQ(final_plan.at("geometric_weight"), 30.0);
  ASSERT_EQ(final_plan.at("levels").size(), 2u);
  EXPECT_EQ(final_plan["levels"][0].at("target"), 300);
  EXPECT_EQ(final_plan["levels"][1].at("k"), 50);  // 2k, at most target / 3
  EXPECT_EQ(final_plan["levels"][1].at("cost_head"), 10);
  EXPECT_NE(run("simplify " + data("sphere.obj") + " -o " + (dir / "u.off").string() +
                " --target 150 --cost-head -2")
                .code,
            0);
  const CliRun stepped = run("simplify " + data("sphere.obj") + " -o " + (dir / "v.off").string() +
                             " --target 150 --step-weight 0.5 --no-eval --report " + rep);
  ASSERT_EQ(stepped.code, 0) << stepped.err;
  EXPECT_EQ(nlohmann::json::parse(specsimp::test::slurp(rep)).at("plan").at("step_weight"), 0.5);
  const CliRun raw =
      run("simplify " + data("sphere.obj") + " -o " + (dir / "r.off").string() +
          " --target 150 --raw-eigenvalues --geometric-weight 50 --no-eval --report " + rep);
  ASSERT_EQ(raw.code, 0) << raw.err;
  const nlohmann::json raw_report = nlohmann::json::parse(specsimp::test::slurp(rep));
  EXPECT_EQ(raw_report.at("options").at("scale_invariant"), false);
  EXPECT_EQ(raw_report.at("plan").at("geometric_weight"), 50.0);
  EXPECT_NE(specsimp::test::slurp((dir / "r.off").string()),
            specsimp::test::slurp((dir / "v.off").string()));
  const CliRun bad = run("simplify " + data("sphere.obj") + " -o " + (dir / "w.off").string() +
                         " --target 150 --step-weight -0.5");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--step-weight: expected a number in [0, 1e+12]"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir / "w.off"));
}

TEST(Cli, SurfaceCheckCanBeTurnedOff) {
  EXPECT_NE(run("simplify --help").out.find("--no-surface-check"), std::string::npos);
  const fs::path dir = specsimp::test::fresh_dir("cli_surface");
  const std::string out = (dir / "s.obj").string(), rep = (dir / "s.json").string();
  for (const char* flag : {"", " --no-surface-check"}) {
    const CliRun r = run("simplify " + data("sphere.obj") + " -o " + out +
                         " --target 300 --method uniform --no-eval --report " + rep + flag);
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(rep);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(ss.str().find(*flag ? "\"surface_check\": false" : "\"surface_check\": true"),
              std::string::npos)
        << flag;
  }
}

TEST(Cli, SimplifyRefusesNonManifoldAndRepairsOrientation) {
  const fs::path dir = specsimp::test::fresh_dir("cli_bad");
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
  EXPECT_NE(r2.err.find("flipped 1 face"), std::string::npos) << r2.err;
  EXPECT_TRUE(fs::exists(out));
}

// ---- bad input, repairs and parameters (issue 6) -----------------------------------

namespace {

/// A fresh directory for one test's files.
fs::path test_dir(const std::string& name) { return specsimp::test::fresh_dir("cli_" + name); }

std::string write_text(const fs::path& dir, const std::string& name, const std::string& text) {
  const std::string p = (dir / name).string();
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// The mesh as an OFF text.
std::string off_text(const specsimp::Mesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << m.num_vertices() << " " << m.num_faces() << " 0\n";
  for (specsimp::Index v = 0; v < m.num_vertices(); ++v)
    s << m.V(v, 0) << " " << m.V(v, 1) << " " << m.V(v, 2) << "\n";
  for (specsimp::Index f = 0; f < m.num_faces(); ++f)
    s << "3 " << m.F(f, 0) << " " << m.F(f, 1) << " " << m.F(f, 2) << "\n";
  return s.str();
}

}  // namespace

TEST(Cli, UnusableInputIsOneLineExit1AndNoOutput) {
  const fs::path dir = test_dir("unusable");
  const std::string out = (dir / "o.obj").string();
  struct Case {
    const char* name;
    std::string text;
    const char* expected;  // in the message, besides the file name
  };
  const std::vector<Case> cases = {
      {"empty.off", "", "empty"},
      {"unknown.xyz", "0 0 0\n", "unknown mesh format"},
      {"truncated.off", "OFF\n3 5 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "faces"},
      {"text.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "line 4"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", "line 4"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "-1"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "7"},
      {"huge.off", "OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "header claims 1000000000 vertices"},
      {"repeat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", "twice"},
      {"flat.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 3\n3 0 2 1\n",
       "vertex 2 of the repaired mesh has only zero-area faces"},
  };
  for (const Case& c : cases) {
    const std::string in = write_text(dir, c.name, c.text);
    const CliRun r = run("simplify " + in + " -o " + out + " --target 2");
    EXPECT_EQ(r.code, 1) << c.name << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.name), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()),
            static_cast<long>(cases.size()))
      << "no temporary or partial file is left";
}

TEST(Cli, BadParametersAreOneLineExit2AndNoOutput) {
  const fs::path dir = test_dir("params");
  const std::string out = (dir / "o.obj").string();
  const std::string sphere = data("sphere.obj");  // 642 vertices
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--target 0", "--target: expected a positive integer, got 0"},
      {"--target -5", "--target: expected a positive integer, got -5"},
      {"--target 642", "not below the input's 642"},
      {"--target 5000", "not below"},
      {"--ratio 0", "ratio"},
      {"--target 300 --k 300", "3k = 900"},
      {"--target 300 --partitions 1000", "1000 partitions"},
  };
  for (const auto& [args, expected] : cases) {
    const CliRun r = run("simplify " + sphere + " -o " + out + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(Cli, UnwritableOutputFailsBeforeAnyWork) {
  const fs::path dir = test_dir("unwritable");
  for (const std::string& out : {std::string("/nonexistent_specsimp_dir/o.obj"),
                                 (dir / "o.stl").string(), dir.string() + "/"}) {
    const CliRun r = run("simplify " + data("sphere.obj") + " -o " + out + " --target 300");
    // A format that cannot be written or a directory is a usage error; a missing directory
    // is a problem of the file system.
    EXPECT_EQ(r.code, out.find("nonexistent") != std::string::npos ? 1 : 2) << out << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << out << ": " << r.err;
    EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Cli, TriangleSoupIsRepairedWithOneWarning) {
  // sphere.obj as a soup (every face with its own corners), one face twice and an
  // unused vertex: merged back, exactly the requested size.
  const specsimp::Mesh s = specsimp::read_mesh(data("sphere.obj"));
  specsimp::Mesh soup;
  soup.V.resize(3 * s.num_faces() + 1, 3);
  soup.F.resize(s.num_faces() + 1, 3);
  for (specsimp::Index f = 0; f < s.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      soup.V.row(3 * f + c) = s.V.row(s.F(f, c));
      soup.F(f, c) = 3 * f + c;
    }
  soup.V.row(3 * s.num_faces()) << 9, 9, 9;
  soup.F.row(s.num_faces()) = soup.F.row(0);
  const fs::path dir = test_dir("soup");
  const std::string in = write_text(dir, "soup.off", off_text(soup));
  const std::string out = (dir / "o.obj").string();
  const CliRun r = run("simplify " + in + " -o " + out + " --target 300 -q --no-eval --k 10");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  for (const std::string& part :
       {std::string("dropped 1 unreferenced vertex of the file"),
        "merged " + std::to_string(3 * s.num_faces() - s.num_vertices()) + " coincident vertices",
        std::string("removed 1 duplicate face")})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  const specsimp::Mesh m = specsimp::read_mesh(out);
  EXPECT_EQ(m.num_vertices(), 300);
  const specsimp::MeshStats st = specsimp::mesh_stats(m);
  EXPECT_TRUE(st.manifold && st.oriented);
  EXPECT_EQ(st.genus, 0);
}

TEST(Cli, NonManifoldIsRefusedUnlessRepairIsGiven) {
  // sphere.obj with a fin: one more triangle on the edge of face 0.
  specsimp::Mesh m = specsimp::read_mesh(data("sphere.obj"));
  const specsimp::Index n = m.num_vertices(), nf = m.num_faces();
  m.V.conservativeResize(n + 1, 3);
  m.V.row(n) = 3.0 * m.V.row(m.F(0, 0));
  m.F.conservativeResize(nf + 1, 3);
  m.F.row(nf) << m.F(0, 0), m.F(0, 1), n;
  m.V.conservativeResize(n + 2, 3);  // and an unused vertex: a repair, but no warning
  m.V.row(n + 1) << 7, 7, 7;         // on refusal
  const fs::path dir = test_dir("fin");
  const std::string in = write_text(dir, "fin.off", off_text(m));
  const std::string out = (dir / "o.obj").string();
  const CliRun r = run("simplify " + in + " -o " + out + " --target 300 -q");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  const auto a = std::min(m.F(0, 0), m.F(0, 1)), b = std::max(m.F(0, 0), m.F(0, 1));
  EXPECT_NE(r.err.find("edge (" + std::to_string(a) + ", " + std::to_string(b) + ")"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--repair"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << "a refusal is the only line";
  EXPECT_FALSE(fs::exists(out));

  const CliRun r2 = run("simplify " + in + " -o " + out + " --target 300 -q --no-eval --k 10 --repair");
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_NE(r2.err.find("detached 1 face"), std::string::npos) << r2.err;
  const specsimp::Mesh o = specsimp::read_mesh(out);
  EXPECT_EQ(o.num_vertices(), 300);
  EXPECT_TRUE(specsimp::mesh_stats(o).manifold);
  EXPECT_EQ(specsimp::count_components(o), 2);  // the sphere and the detached fin
}

TEST(Cli, NonOrientableIsRefused) {
  // A closed strip of 7 triangles (i, i+1, i+2) is a Moebius strip.
  std::ostringstream s;
  s << "OFF\n7 7 0\n";
  for (int i = 0; i < 7; ++i)
    s << std::cos(2 * M_PI * i / 7) << " " << std::sin(2 * M_PI * i / 7) << " "
      << (i % 2 ? 0.3 : -0.3) << "\n";
  for (int i = 0; i < 7; ++i) s << "3 " << i << " " << (i + 1) % 7 << " " << (i + 2) % 7 << "\n";
  const fs::path dir = test_dir("moebius");
  const std::string in = write_text(dir, "moebius.off", s.str());
  const CliRun r = run("simplify " + in + " -o " + (dir / "o.obj").string() + " --target 5");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("not orientable"), std::string::npos) << r.err;
}

TEST(Cli, TinyComponentsAreKept) {
  // sphere.obj plus a small far tetrahedron (4 vertices, cannot shrink) and polygons.
  std::ostringstream s;
  const specsimp::Mesh m = specsimp::read_mesh(data("sphere.obj"));
  s << off_text(m);
  std::string text = s.str();
  const specsimp::Index n = m.num_vertices();
  const std::string header = "OFF\n" + std::to_string(n) + " " + std::to_string(m.num_faces()) + " 0\n";
  text.replace(0, header.size(),
               "OFF\n" + std::to_string(n + 4) + " " + std::to_string(m.num_faces() + 4) + " 0\n");
  const auto first_face = text.find("\n3 ") + 1;
  text.insert(first_face, "5 5 5\n5.1 5 5\n5 5.1 5\n5 5 5.1\n");
  for (const char* f : {"3 0 2 1\n", "3 0 1 3\n", "3 1 2 3\n", "3 0 3 2\n"}) {
    int a, b, c;
    std::sscanf(f, "3 %d %d %d", &a, &b, &c);
    text += "3 " + std::to_string(n + a) + " " + std::to_string(n + b) + " " + std::to_string(n + c) + "\n";
  }
  const fs::path dir = test_dir("tiny");
  const std::string in = write_text(dir, "two.off", text);
  const std::string out = (dir / "o.obj").string();
  const CliRun r = run("simplify " + in + " -o " + out + " --target 300 -q --no-eval --k 10");
  ASSERT_EQ(r.code, 0) << r.err;
  const specsimp::Mesh o = specsimp::read_mesh(out);
  EXPECT_EQ(o.num_vertices(), 300);
  EXPECT_EQ(specsimp::count_components(o), 2);
}

TEST(Cli, MeshSmallerThanThreeK) {
  const fs::path dir = test_dir("small");
  const std::string in = write_text(
      dir, "tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const std::string out = (dir / "o.obj").string();
  // Default k is lowered to fit; a closed tetrahedron cannot lose a vertex: exit 3.
  const CliRun r = run("simplify " + in + " -o " + out + " --target 3 -q");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("stopped at 4 vertices"), std::string::npos) << r.err;
  EXPECT_EQ(specsimp::read_mesh(out).num_vertices(), 4);
  // An explicit k larger than a third of the mesh is a usage error.
  fs::remove(out);
  const CliRun r2 = run("simplify " + in + " -o " + out + " --target 3 --k 10");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("3k = 30"), std::string::npos) << r2.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, PolygonsAreTriangulatedWithAWarning) {
  const fs::path dir = test_dir("quads");
  // A 3x3 grid of quads.
  std::ostringstream s;
  s << "OFF\n16 9 0\n";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) s << i << " " << j << " 0\n";
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      s << "4 " << 4 * j + i << " " << 4 * j + i + 1 << " " << 4 * j + i + 5 << " " << 4 * j + i + 4 << "\n";
  const std::string in = write_text(dir, "quads.off", s.str());
  const std::string out = (dir / "o.off").string();
  const CliRun r = run("simplify " + in + " -o " + out + " --target 12 -q --no-eval");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("triangulated 9 polygons"), std::string::npos) << r.err;
  const specsimp::Mesh o = specsimp::read_mesh(out);
  EXPECT_EQ(o.num_vertices(), 12);
  EXPECT_EQ(specsimp::count_boundary_loops(o), 1);
}

TEST(Cli, InterruptedRunLeavesNoPartialFile) {
  // Whenever the signal arrives, the output is absent or complete and no temporary
  // file is left (the writes defer termination until the rename).
  const fs::path dir = test_dir("interrupt");
  const std::string out = (dir / "o.obj").string(), p = (dir / "o.mtx").string();
  for (const char* delay : {"0", "0.3", "1", "2", "3"}) {
    fs::remove(out);
    fs::remove(p);
    const std::string cmd = "sh -c '" + std::string(SPECSIMP_CLI) + " simplify " + data("sphere.obj") +
                            " -o " + out + " --P " + p + " --target 300 --k 10 -q --no-eval & pid=$!; sleep " +
                            delay + "; kill -TERM $pid; wait $pid' 2>/dev/null";
    std::system(cmd.c_str());
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name == "o.obj" || name == "o.mtx") << "left behind: " << name;
    }
    if (fs::exists(out)) {
      EXPECT_EQ(specsimp::read_mesh(out).num_vertices(), 300) << delay;
    }
  }
}

TEST(Cli, EvaluationIsTheSameWithTheInputsEigenpairsComputedDuringTheRun) {
  // With a second thread the input's eigenpairs are computed while the simplification
  // runs (apps/early_eigenpairs.h); with --threads 1 after it. Same output mesh (the
  // engine's outputs do not depend on the thread count), so the same evaluation.
  const fs::path dir = specsimp::test::fresh_dir("cli_early_eigs");
  nlohmann::json metrics[2];
  for (int threads : {1, 2}) {
    const std::string rep = (dir / ("r" + std::to_string(threads) + ".json")).string();
    const CliRun r = run("simplify " + data("bunny.off") + " -o " +
                         (dir / ("o" + std::to_string(threads) + ".off")).string() +
                         " --target 500 --eval-k 40 -q --threads " + std::to_string(threads) +
                         " --report " + rep);
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(rep);
    metrics[threads - 1] = nlohmann::json::parse(in).at("metrics");
  }
  for (const char* key : {"CL", "CD", "levd", "eig_rel_err_first", "eig_rel_err_all", "cut_gap"}) {
    ASSERT_TRUE(metrics[0].contains(key)) << key;
    EXPECT_EQ(metrics[0][key].get<double>(), metrics[1][key].get<double>()) << key;
  }
  ASSERT_EQ(metrics[0].at("hks_diag_err").size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const double err = metrics[0]["hks_diag_err"][i].at("err").get<double>();
    EXPECT_GT(err, 0.0);
    EXPECT_LT(err, 1.0);
    EXPECT_EQ(err, metrics[1]["hks_diag_err"][i].at("err").get<double>());
  }
  EXPECT_GT(metrics[0]["CL"].get<double>(), 0.0);
}

TEST(Cli, KeepFileKeepsItsVerticesAndNamesTheirOutputIndices) {
  // A file with comments and blank lines; the mesh has an unreferenced vertex first (the
  // reader drops it), so the file's indices are not the mesh's.
  const fs::path dir = test_dir("keep");
  const specsimp::Mesh sphere = specsimp::read_mesh(data("sphere.obj"));  // 642 vertices
  const std::string in = (dir / "in.obj").string();
  {
    std::ofstream obj(in);
    obj.precision(17);
    obj << "v 9 9 9\n";
    for (Eigen::Index v = 0; v < sphere.V.rows(); ++v)
      obj << "v " << sphere.V(v, 0) << " " << sphere.V(v, 1) << " " << sphere.V(v, 2) << "\n";
    for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
      obj << "f " << sphere.F(f, 0) + 2 << " " << sphere.F(f, 1) + 2 << " " << sphere.F(f, 2) + 2
          << "\n";
  }
  const std::string keep = (dir / "keep.txt").string();
  std::ofstream(keep) << "# landmarks\n1\n\n  300  # the middle\n642\n1\n";
  const std::string out = (dir / "o.off").string(), rep = (dir / "o.json").string(),
                    p = (dir / "o.mtx").string(), kept = (dir / "kept.txt").string();
  const CliRun r = run("simplify " + in + " -o " + out + " --P " + p + " --report " + rep +
                       " --keep " + keep + " --keep-out " + kept + " --target 200 --no-eval -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const specsimp::Mesh m = specsimp::read_mesh(out);
  const Eigen::SparseMatrix<double> P = specsimp::read_matrix_market(p);
  const nlohmann::json report = nlohmann::json::parse(slurp(rep));
  std::vector<int> outputs;
  std::istringstream lines(slurp(kept));
  for (int v; lines >> v;) outputs.push_back(v);
  const std::vector<int> given = {1, 300, 642, 1};
  ASSERT_EQ(outputs.size(), given.size());
  for (size_t i = 0; i < given.size(); ++i) {
    EXPECT_EQ(report.at("kept").at(i), nlohmann::json({given[i], outputs[i]}));
    EXPECT_TRUE(m.V.row(outputs[i]) == sphere.V.row(given[i] - 1)) << given[i];
    EXPECT_EQ(P.coeff(outputs[i], given[i] - 1), 1.0) << given[i];
  }
  EXPECT_EQ(outputs[0], outputs[3]);

  // Bad files: one line, exit 2, no output written.
  const std::string bad = (dir / "bad.txt").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"5\nfive\n", "line 2: 'five' is not a vertex index"},
      {"5 6\n", "line 1: '5 6' is not a vertex index"},
      {"-3\n", "line 1: '-3' is not a vertex index"},
      {"642\n", "keep: vertex 642 is out of range [0, 642)"},
      {"1\n2\n3\n", "keep: 3 vertices to keep, more than the target of 2"},
  };
  fs::remove(out);
  for (const auto& [text, expected] : cases) {
    std::ofstream(bad) << text;
    const CliRun b =
        run("simplify " + data("sphere.obj") + " -o " + out + " --keep " + bad + " --target 2");
    specsimp::test::expect_one_line(b, 2, {expected});
    EXPECT_FALSE(fs::exists(out)) << text;
  }
  std::ofstream(bad) << "0\n";  // the unreferenced vertex: after the reader's warning line
  const CliRun dropped = run("simplify " + in + " -o " + out + " --keep " + bad + " --target 200");
  EXPECT_EQ(dropped.code, 2);
  EXPECT_EQ(count_lines(dropped.err), 2) << dropped.err;
  EXPECT_NE(dropped.err.find("error: keep: vertex 0 is in no face"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  const CliRun missing =
      run("simplify " + in + " -o " + out + " --keep " + bad + ".no --target 200");
  specsimp::test::expect_one_line(missing, 2, {"--keep"});
  // Many inputs: --keep names vertices of one mesh.
  const CliRun many = run("simplify " + in + " " + data("sphere.obj") + " --out " +
                          (dir / "many").string() + " --keep " + keep + " --target 200");
  specsimp::test::expect_one_line(many, 2, {"--keep", "--out"});
  EXPECT_FALSE(fs::exists(dir / "many"));
}
