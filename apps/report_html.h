// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The interactive HTML report of `compare --out DIR` (DIR/report.html) and
// `simplify --report-html FILE`: one self-contained file with a linked 3D view per mesh
// (three.js), a colour field on one shared scale, the spectra (uPlot), the functional
// maps and the metrics table. The JavaScript and CSS come prebuilt as a template
// (web/build.mjs, from the libraries that scripts/install-deps fetches); this file
// fills in the data.
#include <specsimp/eigen.h>
#include <specsimp/metrics.h>

#include <Eigen/Sparse>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace specsimp::cli {

/// Meshes above this many vertices are simplified (QEM) for display only; their fields
/// are carried to the display mesh by the closest-point projection. Keeps a large input
/// quick to open in a browser.
inline constexpr Index kDisplayMaxVertices = 30000;

/// Eigenfunctions offered in the report's colour menu (the first ones).
inline constexpr int kReportEigenfunctions = 10;

/// Functional maps are shown up to this size (the leading block).
inline constexpr int kReportMapSize = 100;

/// A method's output for the report, or its failure.
struct HtmlMethodView {
  std::string name;
  std::string error;              ///< non-empty: the method failed (one line)
  Mesh mesh;                      ///< the output, in the input's coordinates
  SpectralEvaluation eval;        ///< against the input through the closest-point P
  Eigen::SparseMatrix<double> P;  ///< closest-point projection, #output by #input
  Index hks_reference = 0;        ///< output vertex nearest the input's reference vertex
};

/// Everything the report shows.
struct HtmlReport {
  std::string title;
  std::string subtitle;
  std::string input_name;
  Mesh input;
  EigenPairs fine;          ///< first k eigenpairs of the unit-area input
  Index hks_reference = 0;  ///< input vertex of the heat kernel signature
  double hks_t = 0.01;      ///< the middle of the times offered (unit-area meshes)
  std::vector<HtmlMethodView> methods;
  /// The metrics table: {"columns": [{key, label, lower_is_better, format}], "rows":
  /// [{key: value}]}; see metrics_table().
  nlohmann::json table;
  std::string table_note;
};

/// The first k eigenpairs of the unit-area mesh `unit` (what the pages and the heat kernel
/// show); `past_cut` gets the same solve with one more when the mesh has it, for the
/// evaluations' cut_gap. `known`: that solve when it was already made (taken when it has
/// exactly that many eigenpairs), null to make it.
EigenPairs input_eigenpairs(const Mesh& unit, int k, EigenPairs& past_cut,
                            const EigenPairs* known = nullptr);

/// A method view evaluated here: the closest-point P onto the input, the output's
/// eigenpairs and C (k = fine's size), the heat kernel reference nearest the input's.
HtmlMethodView make_method_view(const std::string& name, const Mesh& input, const EigenPairs& fine,
                                Index hks_reference, Mesh output);

/// The metrics table from method entries as compare's report.json holds them (name,
/// vertices, wall_seconds, cpu_seconds, peak_mb, hks_rel_err, metrics.own / .closest;
/// a failed method: name, message): one row per method and P, failed methods with
/// their message.
nlohmann::json metrics_table(const nlohmann::json& methods);

/// The report template (web/build.mjs's output): $SPECSIMP_REPORT_TEMPLATE; for the
/// executable in its build directory, the build's; installed, the one at
/// <bindir>/../share/specsimp/report_template.html.
std::string report_template_path();

/// The complete HTML page. Throws Error when the template cannot be read.
std::string render_report_html(const HtmlReport& report);

/// Writes render_report_html() to `path` atomically. When the template is missing
/// (web/node_modules not installed at build time) prints one warning line naming the
/// fix, prefixed by `command`, and returns false; other failures throw.
bool write_report_html(const std::string& path, const HtmlReport& report, const char* command);

/// One output of a simplify run for its page: a mesh and the method's own P.
struct HtmlOutput {
  std::string name;  ///< the method's name, or a hierarchy level's ("level 2: 5000")
  const Mesh* mesh = nullptr;
  const Eigen::SparseMatrix<double>* P = nullptr;  ///< #output by #input
};

/// `simplify --report-html`: the page for one run (input and its outputs, one for a
/// plain run, one per level for a hierarchy; the metrics with the method's own and the
/// closest-point P, this process's wall time and peak memory), or "" after one warning
/// line when the template is missing. `input_pairs`: the input's unit-area eigenpairs
/// when already computed (the evaluation's, k_eval + 1 of them), null to compute them.
std::string simplify_report_html(const std::string& input_path, const Mesh& input,
                                 const std::string& method,
                                 const std::vector<HtmlOutput>& outputs, int k_eval,
                                 double wall_seconds, const EigenPairs* input_pairs = nullptr);

}  // namespace specsimp::cli
