// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp compare` end to end: every file of the report is written, every PNG decodes,
// the report's numbers agree with the files beside it.
#include <specsimp/io.h>
#include <specsimp/mesh.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <png.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_run.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

int run(const std::string& args) {
  const int status = std::system((std::string(SPECSIMP_CLI) + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Decodes a PNG completely with libpng; returns width * height (0 on failure).
long png_pixels(const fs::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return 0;
  image.format = PNG_FORMAT_RGBA;
  std::vector<png_byte> buffer(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, buffer.data(), 0, nullptr)) return 0;
  return static_cast<long>(image.width) * image.height;
}

}  // namespace

TEST(Compare, BunnyWritesEveryFileAndPicture) {
  // The thesis engine (exact) is left out to keep the suite fast; it runs through
  // the same code path as the others (a child `specsimp simplify --method ...`).
  const fs::path dir = specsimp::test::scratch_path("compare");
  fs::remove_all(dir);
  const std::vector<std::string> methods = {"fast", "qem", "lowpass", "uniform"};
  ASSERT_EQ(run("compare " + specsimp::test::data_path("bunny.off") +
                " --target 1500 --methods fast,qem,lowpass,uniform --k-eval 40 --quiet --out " +
                dir.string()),
            0);
  for (const char* f : {"report.md", "report.json", "compare.json", "input.off", "input_hks.txt",
                        "eigenvalues.png", "eigenvalue_errors.png", "fmap_all.png", "hks_all.png",
                        "hks_input.png", "hks_input.ply"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  json report;
  std::ifstream(dir / "report.json") >> report;
  EXPECT_TRUE(report["pictures"].get<bool>());
  // report.md's table is a Markdown table: every row has the header's number of cells
  // (no unescaped '|' inside a cell, as '||C||_L' was).
  {
    std::ifstream md(dir / "report.md");
    std::string line, text;
    int header_cells = -1, rows = 0;
    while (std::getline(md, line)) {
      text += line + "\n";
      if (line.empty() || line[0] != '|') {
        if (rows > 0) break;  // the metrics table ends here (the typical values follow)
        continue;
      }
      const int cells = static_cast<int>(std::count(line.begin(), line.end(), '|')) - 1;
      if (header_cells < 0) {
        header_cells = cells;
        EXPECT_NE(line.find("‖C‖_L"), std::string::npos) << line;
        for (const char* column : {"HKS err", "HKS diag 0.001", "HKS diag 0.01", "HKS diag 0.1"})
          EXPECT_NE(line.find(column), std::string::npos) << column;
      }
      EXPECT_EQ(cells, header_cells) << line;
      ++rows;
    }
    EXPECT_EQ(rows, 2 + 2 * static_cast<int>(methods.size()));  // header, rule, own + closest
    for (std::string rest; std::getline(md, rest);) text += rest + "\n";
    // How to read it.
    for (const char* phrase : {"## Reading the numbers", "Lower is better in every column",
                               "sign is arbitrary", "What values to expect"})
      EXPECT_NE(text.find(phrase), std::string::npos) << phrase;
  }
  ASSERT_EQ(report["methods"].size(), methods.size());
  for (size_t i = 0; i < methods.size(); ++i) {
    const std::string& m = methods[i];
    SCOPED_TRACE(m);
    const json& r = report["methods"][i];
    EXPECT_EQ(r["name"], m);
    EXPECT_EQ(r["exit_code"], 0);
    EXPECT_EQ(r["vertices"], 1500);
    EXPECT_GT(r["peak_mb"].get<double>(), 1.0);
    for (const char* f : {"mesh.off", "P.mtx", "P_closest.mtx", "C_own.mtx", "C_closest.mtx",
                          "hks.txt", "simplify.json"})
      EXPECT_TRUE(fs::exists(dir / m / f)) << f;
    for (const std::string f : {"fmap_" + m + "_own.png", "fmap_" + m + "_closest.png",
                                "hks_" + m + ".png", "hks_" + m + ".ply"})
      EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_EQ(specsimp::read_mesh((dir / m / "mesh.off").string()).num_vertices(), 1500);
    // The HKS-coloured copy, written by compare itself (plots_test checks its colours).
    EXPECT_EQ(specsimp::read_mesh((dir / ("hks_" + m + ".ply")).string()).num_vertices(), 1500);
    const auto P = specsimp::read_matrix_market((dir / m / "P.mtx").string());
    EXPECT_EQ(P.rows(), 1500);
    EXPECT_EQ(P.cols(), 3485);
    const auto C = specsimp::read_matrix_market((dir / m / "C_closest.mtx").string());
    EXPECT_EQ(C.rows(), 40);
    // A good map is near-diagonal: its first entry (constant functions) is about +-1.
    EXPECT_NEAR(std::abs(C.coeff(0, 0)), 1.0, 0.05);
    for (const char* kind : {"own", "closest"}) {
      const json& e = r["metrics"][kind];
      EXPECT_EQ(e["k_eval"], 40);
      EXPECT_GT(e["CL"].get<double>(), 0.0);
      EXPECT_LT(e["eig_rel_err_first"].get<double>(), 0.2);
      // The diagonal HKS errors at the default times, finite and positive (a coarser mesh).
      ASSERT_EQ(e["hks_diag_err"].size(), 3u) << kind;
      const double times[] = {0.001, 0.01, 0.1};
      for (size_t j = 0; j < 3; ++j) {
        EXPECT_EQ(e["hks_diag_err"][j]["t"].get<double>(), times[j]);
        const double err = e["hks_diag_err"][j]["err"].get<double>();
        EXPECT_GT(err, 0.0);
        EXPECT_LT(err, 1.0);
      }
    }
  }
  int pngs = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".png") {
      ++pngs;
      EXPECT_GT(png_pixels(entry.path()), 10000) << entry.path();
    }
  // eigenvalues, eigenvalue_errors, fmap_all, hks_all, hks_input, and 3 per method
  EXPECT_EQ(pngs, 5 + 3 * static_cast<int>(methods.size()));
  fs::remove_all(dir);
}

// The sphere's eigenvalues come in clusters of 1, 3, 5, 7, 9, ...: k_eval 20 cuts one
// (report.json's cut_note and a note under report.md's table), 16 falls between two.
TEST(Compare, NotesACutThroughRepeatedEigenvalues) {
  const fs::path dir = specsimp::test::scratch_path("compare_cut");
  for (const int k : {20, 16}) {
    fs::remove_all(dir);
    ASSERT_EQ(run("compare " + specsimp::test::data_path("sphere.obj") +
                  " --target 300 --methods qem --no-plots --quiet --k-eval " + std::to_string(k) +
                  " --out " + dir.string()),
              0);
    json report;
    std::ifstream(dir / "report.json") >> report;
    std::stringstream md;
    md << std::ifstream(dir / "report.md").rdbuf();
    if (k == 20) {
      ASSERT_TRUE(report.at("cut_note").is_string());
      EXPECT_NE(report["cut_note"].get<std::string>().find("eigenvalues 20 and 21"),
                std::string::npos);
      EXPECT_NE(md.str().find("Note: the input's eigenvalues 20 and 21"), std::string::npos);
    } else {
      EXPECT_TRUE(report.at("cut_note").is_null());
      EXPECT_EQ(md.str().find("Note:"), std::string::npos);
    }
  }
  fs::remove_all(dir);
}

TEST(Compare, BadInputIsOneLineAndNonzero) {
  const std::string bunny = specsimp::test::data_path("bunny.off");
  const fs::path err = specsimp::test::scratch_path("cmp_err");
  const fs::path out = specsimp::test::scratch_path("cmp_bad");
  const std::pair<std::string, int> cases[] = {
      {bunny + " --target 5000 --out " + out.string(), 2},           // target above input
      {bunny + " --target 100 --methods qslim --out " + out.string(), 2},
      {"/nonexistent.off --target 100 --out " + out.string(), 1},
      {bunny + " --target 100 --out /proc/specsimp", 1},             // cannot create
      {bunny + " --target 100 --hks-vertex 99999 --out " + out.string(), 2}};
  for (const auto& [args, code] : cases) {
    SCOPED_TRACE(args);
    EXPECT_EQ(run("compare " + args + " 2>" + err.string()), code);
    std::ifstream in(err);
    std::string line;
    int lines = 0;
    while (std::getline(in, line)) ++lines;
    EXPECT_EQ(lines, 1);
  }
  fs::remove_all(out);
  fs::remove(err);
}
