// The command-line tool against hostile inputs and names: outputs that are the input,
// compare's directory, escaped messages, JSON outputs of any path, eval with a P of
// other meshes, limits and unusual files (UTF-8 byte order marks, symbolic link loops).
#include <specsimp/io.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/SparseCore>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

namespace fs = std::filesystem;
using test::data_path;
using test::expect_one_line;
using test::run_cli;
using test::slurp;

/// `path` single-quoted for the shell (any byte but a single quote).
std::string quoted(const std::string& path) { return "'" + path + "'"; }

/// True if `text` has a control byte other than the newlines that end its lines.
bool has_control_byte(const std::string& text) {
  for (const char c : text)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\n') || c == 0x7F) return true;
  return false;
}

TEST(CliSafety, AnOutputThatIsTheInputIsRefused) {
  const fs::path dir = test::fresh_dir("cli_safety_same");
  const fs::path in = dir / "in.obj";
  fs::copy_file(data_path("sphere.obj"), in);
  const std::string original = slurp(in);
  fs::create_symlink(in, dir / "link.obj");
  fs::create_hard_link(in, dir / "hard.obj");
  for (const char* output : {"in.obj", "link.obj", "hard.obj", "./in.obj"}) {
    SCOPED_TRACE(output);
    expect_one_line(run_cli("simplify " + in.string() + " -o " + (dir / output).string() +
                            " --ratio 0.5 --no-eval -q"),
                    2, {"is the input file", "--overwrite"});
    EXPECT_EQ(slurp(in), original);
  }
  fs::create_symlink(in, dir / "report.json");
  expect_one_line(run_cli("simplify " + in.string() + " -o " + (dir / "o.obj").string() +
                          " --ratio 0.5 --no-eval -q --report " + (dir / "report.json").string()),
                  2, {"--report", "is the input file"});
  EXPECT_EQ(slurp(in), original);
  EXPECT_FALSE(fs::exists(dir / "o.obj"));
  // Asked for: replaced.
  const auto r = run_cli("simplify " + in.string() + " -o " + in.string() +
                         " --target 300 --no-eval -q --overwrite");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_mesh(in.string()).num_vertices(), 300);
}

TEST(CliSafety, CompareWritesOnlyIntoItsOwnDirectory) {
  const fs::path dir = test::fresh_dir("cli_safety_compare");
  const fs::path user = dir / "input.off";
  write_mesh(user.string(), test::tetrahedron());
  const std::string original = slurp(user);
  // The input in the output directory: compare would replace it with its repaired copy.
  expect_one_line(run_cli("compare " + user.string() + " --target 3 --out " + dir.string() +
                          " --methods qem --no-plots -q"),
                  2, {"is in the output directory", "--overwrite"});
  EXPECT_EQ(slurp(user), original);
  // A directory holding other files: not compare's to replace.
  const fs::path other = test::fresh_dir("cli_safety_compare_other");
  std::ofstream(other / "report.md") << "my notes\n";
  expect_one_line(run_cli("compare " + data_path("sphere.obj") + " --target 100 --out " +
                          other.string() + " --methods qem --k-eval 10 --no-plots -q"),
                  2, {"is not empty", "--overwrite"});
  EXPECT_EQ(slurp(other / "report.md"), "my notes\n");
  // A new directory, then the same one again: compare's own.
  const fs::path out = dir / "out";
  for (int run = 0; run < 2; ++run) {
    const auto r = run_cli("compare " + data_path("sphere.obj") + " --target 100 --out " +
                           out.string() + " --methods qem --k-eval 10 --no-plots -q");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  // Its own input copy given back as the input: refused too.
  expect_one_line(run_cli("compare " + (out / "input.off").string() + " --target 50 --out " +
                          out.string() + " --methods qem --k-eval 10 --no-plots -q"),
                  2, {"is in the output directory"});
}

TEST(CliSafety, ControlBytesNeverReachTheTerminal) {
  const fs::path dir = test::fresh_dir("cli_safety_escape");
  // A token with an OSC title sequence, a screen clear and a colour.
  const std::string ansi = (dir / "ansi.obj").string();
  std::ofstream(ansi) << "v 0 0 0\nv 1 0 0\nv 0 1 \x1b]0;PWNED\a\x1b[2J\x1b[31mFAKE\nf 1 2 3\n";
  auto r = run_cli("info " + ansi);
  expect_one_line(r, 1, {"malformed coordinate", "\\x1B]0;PWNED\\x07"});
  EXPECT_FALSE(has_control_byte(r.err)) << r.err;
  // A file name with a newline cannot forge a second error line.
  const fs::path forged = dir / "a\nspecsimp: error: forged.obj";
  std::ofstream(forged) << "v 0 0 0\n";
  r = run_cli("info " + quoted(forged.string()));
  expect_one_line(r, 1, {"a\\x0Aspecsimp: error: forged.obj"});
  r = run_cli("simplify " + quoted(forged.string()) + " -o " + (dir / "o.obj").string() +
              " --ratio 0.5");
  expect_one_line(r, 1, {"\\x0A"});
  EXPECT_FALSE(has_control_byte(r.err)) << r.err;
}

TEST(CliSafety, JsonOutputsTakeAnyFileName) {
  const fs::path dir = test::fresh_dir("cli_safety_json");
  // Latin-1 bytes: not UTF-8.
  const fs::path in = dir / "caf\xe9 \x1b.obj";
  fs::copy_file(data_path("sphere.obj"), in);
  const fs::path out = dir / "\xff.obj", report = dir / "r\xfe.json";
  auto r = run_cli("simplify " + quoted(in.string()) + " -o " + quoted(out.string()) +
                   " --target 300 --eval-k 10 -q --report " + quoted(report.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(report));
  EXPECT_NE(j["input"].get<std::string>().find("caf\xef\xbf\xbd"), std::string::npos)
      << "the invalid byte replaced by U+FFFD";
  EXPECT_EQ(j["output_vertices"], 300);
  r = run_cli("info --json " + quoted(in.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["vertices"], 642);
  r = run_cli("eval --json --k 10 " + quoted(in.string()) + " " + quoted(out.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("CL"));
  // compare: its reports, the Markdown one with the name escaped.
  const fs::path html_name = dir / "<img src=x onerror=alert(1)>.obj";
  fs::copy_file(data_path("sphere.obj"), html_name);
  const fs::path cmp = dir / "cmp";
  r = run_cli("compare " + quoted(html_name.string()) + " --target 100 --out " + cmp.string() +
              " --methods qem --k-eval 10 --no-plots -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NO_THROW(nlohmann::json::parse(slurp(cmp / "report.json")));
  const std::string md = slurp(cmp / "report.md");
  EXPECT_NE(md.find("&lt;img src=x onerror=alert\\(1\\)&gt;"), std::string::npos) << md;
  EXPECT_EQ(md.find("<img"), std::string::npos);
}

TEST(CliSafety, EvalPreparesTheInputAsSimplifyDoes) {
  const fs::path dir = test::fresh_dir("cli_safety_eval_prepare");
  // The sphere with each vertex of its first 40 faces duplicated: simplify merges the
  // copies, and its P's columns are the merged mesh's vertices.
  const Mesh sphere = read_mesh(data_path("sphere.obj"));
  Mesh split = sphere;
  for (Index f = 0; f < 40; ++f)
    for (int c = 0; c < 3; ++c) {
      const Index n = static_cast<Index>(split.V.rows());
      split.V.conservativeResize(n + 1, 3);
      split.V.row(n) = sphere.V.row(sphere.F(f, c));
      split.F(f, c) = n;
    }
  const std::string in = (dir / "split.off").string(), out = (dir / "o.off").string(),
                    P = (dir / "P.mtx").string(), report = (dir / "r.json").string();
  write_mesh(in, split);
  auto r = run_cli("simplify " + in + " -o " + out + " --target 300 --eval-k 20 -q --P " + P +
                   " --report " + report);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json metrics = nlohmann::json::parse(slurp(report))["metrics"];
  r = run_cli("eval --json --k 20 " + in + " " + out + " --P " + P);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json e = nlohmann::json::parse(r.out);
  EXPECT_NEAR(e["CL"].get<double>(), metrics["CL"].get<double>(),
              1e-6 * metrics["CL"].get<double>());
  EXPECT_NEAR(e["levd"].get<double>(), metrics["levd"].get<double>(),
              1e-6 * metrics["levd"].get<double>() + 1e-12);
}

TEST(CliSafety, EvalRefusesTheProjectionOfAnotherMesh) {
  const fs::path dir = test::fresh_dir("cli_safety_eval_other");
  const std::string sphere = data_path("sphere.obj"), out = (dir / "o.obj").string(),
                    P = (dir / "P.mtx").string();
  ASSERT_EQ(
      run_cli("simplify " + sphere + " -o " + out + " --target 300 --no-eval -q --P " + P).code, 0);
  // The same sphere, its vertices numbered backwards: a mesh of the same size, so the
  // shape of P fits, but P belongs to the other numbering.
  Mesh reversed = read_mesh(sphere);
  const Index n = reversed.num_vertices();
  reversed.V = reversed.V.colwise().reverse().eval();
  for (Index f = 0; f < reversed.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) reversed.F(f, c) = n - 1 - reversed.F(f, c);
  const std::string other = (dir / "reversed.obj").string();
  write_mesh(other, reversed);
  expect_one_line(run_cli("eval --k 10 " + other + " " + out + " --P " + P), 1,
                  {P, "does not belong to these meshes"});
  EXPECT_EQ(run_cli("eval --k 10 " + sphere + " " + out + " --P " + P).code, 0);
  // A P that declares a huge shape is refused at its size line, before any allocation:
  // under a 1 GB address-space limit.
  const std::string huge = (dir / "huge.mtx").string();
  {
    std::ofstream f(huge);
    const long long m = 1LL << 27;
    f << "%%MatrixMarket matrix coordinate real general\n%" << std::string(m / 16 + 100, 'x')
      << "\n"
      << m << " " << m << " 1\n1 1 1\n";
  }
  // Under AddressSanitizer, whose shadow memory needs terabytes of address space, the
  // message is checked without the limit.
#if defined(__SANITIZE_ADDRESS__)
  const std::string address_limit;
#else
  const std::string address_limit = "ulimit -v 1000000";
#endif
  expect_one_line(run_cli("eval --k 10 " + sphere + " " + out + " --P " + huge, address_limit), 1,
                  {huge, "the matrix is 134217728 x 134217728 but 300 x 642 is needed"});
}

TEST(CliSafety, LimitsAndUnusualFilesGetOneLine) {
  const fs::path dir = test::fresh_dir("cli_safety_limits");
  // ulimit -f: a write past the limit fails with a message (not SIGXFSZ).
  const auto r = run_cli("simplify " + data_path("sphere.obj") + " -o " + (dir / "o.obj").string() +
                             " --target 300 --no-eval -q",
                         "ulimit -f 1");
  expect_one_line(r, 1, {"o.obj", "File too large"});
  EXPECT_FALSE(fs::exists(dir / "o.obj"));
  // A symbolic link loop is not called dangling.
  fs::create_symlink(dir / "loop2.obj", dir / "loop1.obj");
  fs::create_symlink(dir / "loop1.obj", dir / "loop2.obj");
  expect_one_line(run_cli("simplify " + data_path("sphere.obj") + " -o " +
                          (dir / "loop1.obj").string() + " --target 300"),
                  1, {"too many levels of symbolic links"});
  // Every vertex at one point: no area, said so.
  const std::string point = (dir / "point.off").string();
  {
    std::ofstream f(point);
    f << "OFF\n4 4 0\n";
    for (int i = 0; i < 4; ++i) f << "1 1 1\n";
    f << "3 0 1 2\n3 0 2 3\n3 0 3 1\n3 1 3 2\n";
  }
  expect_one_line(run_cli("simplify " + point + " -o " + (dir / "o.obj").string() + " --ratio 0.5"),
                  1, {point, "the mesh has no area"});
  // info refuses an area it cannot compute, as simplify does.
  const std::string huge = (dir / "huge.obj").string();
  std::ofstream(huge) << "v 0 0 0\nv 1e200 0 0\nv 0 1e200 0\nv 0 0 1e200\n"
                         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  expect_one_line(run_cli("info " + huge), 1, {huge, "area"});
  // A UTF-8 byte order mark before an OFF or an ASCII STL.
  const std::string off = (dir / "bom.off").string(), stl = (dir / "bom.stl").string();
  std::ofstream(off) << "\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::ofstream(stl) << "\xEF\xBB\xBFsolid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                        "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  for (const std::string& file : {off, stl}) {
    const auto info = run_cli("info " + file);
    EXPECT_EQ(info.code, 0) << info.err;
    EXPECT_NE(info.out.find("vertices:        3"), std::string::npos) << info.out;
  }
}

}  // namespace
}  // namespace specsimp
