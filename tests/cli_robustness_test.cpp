// SPDX-License-Identifier: GPL-3.0-or-later
// The command-line tool against the findings of an outside robustness run
// (tests/data/robust/README.md): outputs all or none, checked projections, errors that
// name the file, parameter messages, quiet runs that are quiet.
#include <specsimp/io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/SparseCore>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

namespace fs = std::filesystem;
using test::count_lines;
using test::data_path;
using test::expect_one_line;
using test::run_cli;

TEST(CliRobustness, OutputPathsAreCheckedBeforeAnyWork) {
  const fs::path dir = test::fresh_dir("cli_outputs");
  const std::string mesh = (dir / "o.obj").string();
  // An earlier run's outputs.
  std::ofstream(mesh) << "old mesh\n";
  fs::create_directory(dir / "P.mtx");
  expect_one_line(run_cli("simplify " + data_path("sphere.obj") + " -o " + mesh +
                          " --target 300 --P " + (dir / "P.mtx").string()),
                  2, {"--P", "is a directory"});
  EXPECT_EQ(test::slurp(mesh), "old mesh\n") << "the mesh of the earlier run is untouched";
  // An output that is a device (through a symbolic link) is refused, never replaced.
  fs::create_symlink("/dev/null", dir / "null.json");
  expect_one_line(run_cli("simplify " + data_path("sphere.obj") + " -o " + mesh +
                          " --target 300 --report " + (dir / "null.json").string()),
                  1, {"null.json", "not a regular file"});
  EXPECT_TRUE(fs::is_symlink(dir / "null.json"));
  EXPECT_EQ(test::slurp(mesh), "old mesh\n");
}

TEST(CliRobustness, AllOutputsAreWrittenTogether) {
  const fs::path dir = test::fresh_dir("cli_together");
  const std::string mesh = (dir / "o.obj").string(), p = (dir / "P.mtx").string(),
                    report = (dir / "r.json").string();
  const auto r = run_cli("simplify " + data_path("sphere.obj") + " -o " + mesh +
                         " --target 300 --no-eval -q --P " + p + " --report " + report);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"P.mtx", "o.obj", "r.json"}));
}

TEST(CliRobustness, EvalChecksTheProjection) {
  const fs::path dir = test::fresh_dir("cli_eval_p");
  const std::string mesh = (dir / "o.obj").string(), p = (dir / "P.mtx").string();
  ASSERT_EQ(run_cli("simplify " + data_path("sphere.obj") + " -o " + mesh +
                    " --target 300 --no-eval -q --P " + p)
                .code,
            0);
  Eigen::SparseMatrix<double> P = read_matrix_market(p);
  ASSERT_EQ(run_cli("eval " + data_path("sphere.obj") + " " + mesh + " --P " + p + " --k 20").code,
            0);
  // Rows summing to 2, and an empty row.
  const std::string doubled = (dir / "doubled.mtx").string(), empty = (dir / "empty.mtx").string();
  write_matrix_market(doubled, Eigen::SparseMatrix<double>(2.0 * P));
  Eigen::SparseMatrix<double> E = P;
  E.prune([](Eigen::Index row, Eigen::Index, double) { return row != 7; });
  write_matrix_market(empty, E);
  expect_one_line(run_cli("eval " + data_path("sphere.obj") + " " + mesh + " --P " + doubled), 1,
                  {doubled, "row 0 sums to 2"});
  expect_one_line(run_cli("eval " + data_path("sphere.obj") + " " + mesh + " --P " + empty), 1,
                  {empty, "row 7 sums to 0"});
  Eigen::SparseMatrix<double> N = P;
  N.coeffs()[0] = -0.5;
  const std::string negative = (dir / "negative.mtx").string();
  write_matrix_market(negative, N);
  expect_one_line(run_cli("eval " + data_path("sphere.obj") + " " + mesh + " --P " + negative), 1,
                  {negative, "non-negative"});
}

TEST(CliRobustness, ErrorsNameTheFile) {
  const std::string outlier = data_path("robust/nofilename_outlier_vertex_1e30.obj");
  for (const std::string& cmd :
       {"info " + outlier, "simplify " + outlier + " -o /tmp/x.obj --ratio 0.5"})
    expect_one_line(run_cli(cmd), 1, {outlier, "vertex 0 of the file", "far from the rest"});
  // A collinear strip: no area at all.
  const fs::path dir = test::fresh_dir("cli_collinear");
  const std::string strip = (dir / "strip.obj").string();
  {
    std::ofstream out(strip);
    for (int i = 0; i < 20; ++i) out << "v " << i << " 0 0\n";
    for (int i = 1; i <= 18; ++i) out << "f " << i << " " << i + 1 << " " << i + 2 << "\n";
  }
  expect_one_line(run_cli("info " + strip), 1, {strip});
  expect_one_line(run_cli("simplify " + strip + " -o " + (dir / "o.obj").string() + " --target 10"),
                  1, {strip});
}

TEST(CliRobustness, ParameterMessages) {
  const std::string sphere = data_path("sphere.obj");
  const fs::path dir = test::fresh_dir("cli_param_messages");
  const std::string out = (dir / "o.obj").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--ratio nan", "--ratio: expected a number in (0, 1), got nan"},
      {"--ratio 1.5", "--ratio: expected a number in (0, 1), got 1.5"},
      {"--ratio 0.5x", "--ratio: expected a number in (0, 1), got '0.5x'"},
      {"--ratio 1e-9", "ratio 1e-09 keeps no vertex of the 642 (the smallest ratio for this mesh"},
      {"--target 300 --max-dihedral nan",
       "--max-dihedral: expected a number in [0, 180], got nan"},
      {"--target 300 --partitions -1",
       "--partitions: expected an integer in [1, 1000000], or left automatic, got -1"},
      {"--target 300 --placement-margin inf", "expected a finite number, got inf"},
      {"--target 300 --global-k 0",
       "--global-k: expected an integer in [1, 500], or left automatic, got 0"},
      {"--target 300 --P " + (dir / "P.txt").string(),
       "cannot write '.txt' files; the projection can be written as .mtx"},
  };
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(args);
    const auto r = run_cli("simplify " + sphere + " -o " + out + " " + args);
    expect_one_line(r, 2, {expected});
    EXPECT_LT(r.err.size(), 200u) << "short";
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(CliRobustness, QuietIsQuietWithTooManyThreads) {
  const fs::path dir = test::fresh_dir("cli_threads");
  const std::string out = (dir / "o.obj").string();
  const auto quiet = run_cli("simplify " + data_path("sphere.obj") + " -o " + out +
                             " --target 400 --threads 1000 -q --no-eval");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, "");
  const auto loud = run_cli("simplify " + data_path("sphere.obj") + " -o " + out +
                            " --target 400 --threads 1000 --no-eval");
  EXPECT_EQ(loud.code, 0);
  EXPECT_EQ(count_lines(loud.err), 1) << loud.err;
  EXPECT_NE(loud.err.find("--threads 1000 is more than the"), std::string::npos) << loud.err;
}

TEST(CliRobustness, FindingsSimplify) {
  const fs::path dir = test::fresh_dir("cli_findings");
  for (const char* name :
       {"hang_ply_binary_vertex_list_int_facecount.ply", "oom_ply_binary_double_red_intcount.ply",
        "refused_valid_ply_ascii_texcoord_before_indices.ply"}) {
    SCOPED_TRACE(name);
    const auto r = run_cli("simplify " + data_path(std::string("robust/") + name) + " -o " +
                           (dir / "o.off").string() + " --target 16 --no-eval -q");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(read_mesh((dir / "o.off").string()).num_vertices(), 16);
  }
}

}  // namespace
}  // namespace specsimp

namespace specsimp {
namespace {

// Issue 16: messages that guide (exact texts).
TEST(CliGuidance, CommandsAndOptionsAreNamed) {
  const auto none = run_cli("");
  expect_one_line(none, 2, {"give a command: info, eval, simplify or compare"});
  const auto unknown = run_cli("frobnicate x");
  expect_one_line(unknown, 2,
                  {"unknown command 'frobnicate' (commands: info, eval, simplify or compare)"});
  const auto typo = run_cli("simplify " + data_path("sphere.obj") + " -o /tmp/x.obj --targte 100");
  expect_one_line(typo, 2, {"unknown option --targte (did you mean --target?)"});
  const auto help = run_cli("simplify --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--refresh REAL in [0.001, 1]=0.3"), std::string::npos)
      << "defaults shown";
  EXPECT_EQ(help.out.find("{false}"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("thesis method"), std::string::npos);
}

TEST(CliGuidance, ReportRecordsWhatRan) {
  const fs::path dir = test::fresh_dir("cli_report");
  const std::string report = (dir / "r.json").string();
  const auto r = run_cli("simplify " + data_path("bunny.off") + " -o " + (dir / "o.obj").string() +
                         " --target 600 --partitions 3 --no-eval --report " + report);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = test::slurp(report);
  for (const char* resolved : {"\"partitions\": 3", "\"k\": 30", "\"global_k\": 30",
                               "\"global\": true", "\"refresh_fraction\": 0.3", "\"placements\""})
    EXPECT_NE(j.find(resolved), std::string::npos) << resolved << "\n" << j;
  EXPECT_NE(nlohmann::json::parse(j).at("parameters").at("threads"), 0) << "threads resolved";
  EXPECT_NE(r.out.find("s wall (reading and repair"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace specsimp

namespace specsimp {
namespace {

/// A Klein bottle (8 x 8 grid, one side glued with a flip), immersed in 3D.
std::string write_klein_bottle(const fs::path& dir) {
  constexpr int n = 8;
  const double pi = std::acos(-1.0);
  const std::string path = (dir / "klein.obj").string();
  std::ofstream out(path);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / n;
      const double r = 3 + std::cos(v / 2) * std::sin(u) - std::sin(v / 2) * std::sin(2 * u);
      out << "v " << r * std::cos(v) << " " << r * std::sin(v) << " "
          << std::sin(v / 2) * std::sin(u) + std::cos(v / 2) * std::sin(2 * u) << "\n";
    }
  auto id = [](int i, int j) { return j == n ? ((n - i % n) % n) + 1 : (i % n) + n * j + 1; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      out << "f " << a << " " << b << " " << c << "\nf " << a << " " << c << " " << d << "\n";
    }
  return path;
}

// Issue 16: one counting of topology, shared by info and simplify.
TEST(CliTopology, GenusOnlyWhereDefined) {
  const fs::path dir = test::fresh_dir("cli_klein");
  const auto r = run_cli("info --json " + write_klein_bottle(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"genus\": null"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"orientable\": false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("refused: component 0 (128 faces, face 0 of the file among them) is not "
                       "orientable (a Moebius strip or similar); --repair cuts it open along a "
                       "seam, --drop-nonorientable removes it"),
            std::string::npos)
      << r.out;
  const auto torus = run_cli("info --json " + data_path("tiny_torus.obj"));
  EXPECT_NE(torus.out.find("\"genus\": 1"), std::string::npos) << torus.out;
}

TEST(CliTopology, InfoSaysWhatSimplifyWillDo) {
  // A triangle soup: non-manifold at every vertex as read, manifold once merged.
  const Mesh sphere = read_mesh(data_path("sphere.obj"));
  const fs::path dir = test::fresh_dir("cli_soup_info");
  const std::string soup = (dir / "soup.obj").string();
  {
    std::ofstream out(soup);
    for (Index f = 0; f < sphere.num_faces(); ++f)
      for (int c = 0; c < 3; ++c)
        out << "v " << sphere.V(sphere.F(f, c), 0) << " " << sphere.V(sphere.F(f, c), 1) << " "
            << sphere.V(sphere.F(f, c), 2) << "\n";
    for (Index f = 0; f < sphere.num_faces(); ++f)
      out << "f " << 3 * f + 1 << " " << 3 * f + 2 << " " << 3 * f + 3 << "\n";
  }
  const auto info = run_cli("info " + soup);
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("simplify:        accepted after repairs: merged"), std::string::npos)
      << info.out;
  EXPECT_EQ(
      run_cli("simplify " + soup + " -o " + (dir / "o.obj").string() + " --target 300 -q --no-eval")
          .code,
      0);
}

// Issue 16 item 11: --repair never dead-ends on a mesh it can make manifold.

/// `a` then `b` (b's vertices after a's), as one mesh.
Mesh joined(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.num_faces() + b.num_faces(), 3);
  m.F << a.F, (b.F.array() + a.num_vertices()).matrix();
  return m;
}

TEST(CliRepair, NonOrientableIsNamedAndCutOrDropped) {
  const fs::path dir = test::fresh_dir("cli_nonorientable");
  const Mesh sphere = read_mesh(data_path("sphere.obj"));
  Mesh strip = test::moebius_strip();
  strip.V.array() += 5.0;
  const std::string both = (dir / "both.off").string(), out = (dir / "o.off").string();
  write_mesh(both, joined(sphere, strip));
  const std::string faces = std::to_string(sphere.num_faces());
  const std::string simplify = "simplify " + both + " -o " + out + " --target 300 -q --no-eval ";

  const auto refused = run_cli(simplify);
  EXPECT_EQ(refused.code, 1);
  EXPECT_EQ(refused.err, "specsimp: error: " + both + ": component 1 (7 faces, face " + faces +
                             " of the file among them) is not orientable (a Moebius strip or "
                             "similar); --repair cuts it open along a seam, --drop-nonorientable "
                             "removes it\n");
  EXPECT_FALSE(fs::exists(out));

  const auto dropped = run_cli(simplify + "--drop-nonorientable");
  ASSERT_EQ(dropped.code, 0) << dropped.err;
  EXPECT_EQ(dropped.err, "specsimp: warning: " + both +
                             ": dropped 1 non-orientable component (7 faces), removed 7 "
                             "unreferenced vertices\n");
  Mesh o = read_mesh(out);
  EXPECT_EQ(count_components(o), 1);
  EXPECT_EQ(o.num_vertices(), 300);

  const auto cut = run_cli(simplify + "--repair");
  ASSERT_EQ(cut.code, 0) << cut.err;
  EXPECT_EQ(cut.err.rfind("specsimp: warning: " + both +
                              ": cut 1 non-orientable component open along 1 seam edge, "
                              "flipped ",
                          0),
            0u)
      << cut.err;
  EXPECT_EQ(count_lines(cut.err), 1) << cut.err;
  o = read_mesh(out);
  const MeshStats s = mesh_stats(o);
  EXPECT_TRUE(s.manifold && s.oriented && s.orientable);
  EXPECT_EQ(s.components, 2);
  EXPECT_EQ(s.boundary_loops, 1);  // the strip, cut open into a disk

  const std::string alone = (dir / "strip.off").string();
  write_mesh(alone, strip);
  const auto none =
      run_cli("simplify " + alone + " -o " + out + " --target 5 --drop-nonorientable");
  EXPECT_EQ(none.code, 1);
  EXPECT_EQ(none.err, "specsimp: error: " + alone +
                          ": no component is orientable (1 component, 7 faces, all dropped); "
                          "--repair cuts them open instead\n");
}

TEST(CliRepair, KleinBottleIsCutOpenByRepair) {
  const fs::path dir = test::fresh_dir("cli_klein_cut");
  const std::string in = write_klein_bottle(dir), out = (dir / "o.off").string();
  const auto r = run_cli("simplify " + in + " -o " + out + " --target 40 -q --no-eval --repair");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(": cut 1 non-orientable component open along "), std::string::npos)
      << r.err;
  const MeshStats s = mesh_stats(read_mesh(out));
  EXPECT_TRUE(s.manifold && s.oriented && s.orientable);
  EXPECT_EQ(s.vertices, 40);
}

TEST(CliRepair, NonManifoldVertexIsSplitByDefaultWithOneWarning) {
  // sphere.obj and a tetrahedron sharing the sphere's vertex 0 (its own vertex 0).
  const Mesh sphere = read_mesh(data_path("sphere.obj"));
  const Mesh tet = test::tetrahedron();
  Mesh m = joined(sphere, tet);
  const Index n = sphere.num_vertices();
  // Turned to point outwards from the sphere, small: the two surfaces touch at a point.
  const Eigen::Vector3d p0 = sphere.V.row(0).transpose(), t0 = tet.V.row(0).transpose();
  const Eigen::Vector3d axis = tet.V.colwise().mean().transpose() - t0;
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(axis, p0).toRotationMatrix();
  for (int i = 0; i < 4; ++i)
    m.V.row(n + i) = (p0 + 0.3 * R * (tet.V.row(i).transpose() - t0)).transpose();
  for (Index f = sphere.num_faces(); f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (m.F(f, c) == n) m.F(f, c) = 0;
  m.V.row(n) << 9, 9, 9;  // now unused: dropped by the reader
  const fs::path dir = test::fresh_dir("cli_bowtie");
  const std::string in = (dir / "bowtie.off").string(), out = (dir / "o.off").string();
  write_mesh(in, m);
  const auto info = run_cli("info " + in);
  EXPECT_NE(info.out.find("simplify:        accepted after repairs: dropped 1 unreferenced "
                          "vertex of the file, split 1 non-manifold vertex\n"),
            std::string::npos)
      << info.out;
  const auto r = run_cli("simplify " + in + " -o " + out + " --target 300 -q --no-eval");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "specsimp: warning: " + in +
                       ": dropped 1 unreferenced vertex of the file, split 1 non-manifold "
                       "vertex\n");
  const MeshStats s = mesh_stats(read_mesh(out));
  EXPECT_TRUE(s.manifold && s.oriented);
  EXPECT_EQ(s.components, 2);
}

}  // namespace
}  // namespace specsimp
