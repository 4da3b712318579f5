// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the CLI and the Python module share: the JSON of `simplify --report` and of
// `eval --json` (the preparation of an input, prepare_mesh(), is the library's).
// Compiled into specsimp_app_support, a static library linked by the CLI and the Python
// module, so both give the same content.
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace specsimp::cli {

inline std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

/// The text of a JSON document (`indent` as nlohmann's dump: -1 compact). Strings that are
/// not valid UTF-8 (a file name is any bytes) have each invalid byte replaced by U+FFFD,
/// so writing a report never fails on a path.
std::string json_text(const nlohmann::json& j, int indent = -1);

/// Eigenvalues with round-off around each zero eigenvalue (one per component) set to 0.
Eigen::VectorXd zero_round_off(Eigen::VectorXd values);

/// The metrics of an evaluation as JSON: k_eval, CL, CD, levd15, eig_rel_err_15,
/// eig_rel_err_100, cut_gap and hks_diag_err (the keys of `eval --json`, the simplify
/// report and compare).
nlohmann::json metrics_json(const SpectralEvaluation& e);

/// SpectralEvaluation::hks_diag_err as JSON, the "hks_diag_err" of metrics_json(): a list,
/// in the order of the times, of {"t": time, "err": relative error (null if not finite)}.
nlohmann::json hks_diag_err_json(const SpectralEvaluation& e);

/// The diagonal HKS errors on one line, "t=0.001 0.0123  t=0.01 0.00456  t=0.1 0.000789"
/// ("" when none were computed).
std::string hks_diag_text(const SpectralEvaluation& e);

/// The sentence `eval`, `simplify` and the HTML report add when the functional map's cut
/// splits a near-repeated pair of the input's eigenvalues (narrow_cut()); "" otherwise.
std::string cut_note(const SpectralEvaluation& e);

/// `eval --json` without its "seconds" key (the caller adds it where it wants it): file
/// names or descriptions of the fine mesh, the coarse mesh and P, both sizes, both
/// spectra with zero round-off removed, and metrics_json().
nlohmann::json eval_json(const std::string& fine, const std::string& coarse,
                         const std::string& p_source, Index fine_vertices, Index coarse_vertices,
                         const SpectralEvaluation& e);

/// What a `simplify --report` describes besides the SimplifyResult.
struct ReportInputs {
  std::string input, output;                 ///< file names as given
  std::string method, cost;                  ///< command-line names ("fast", "levd")
  const SimplifyOptions* options = nullptr;  ///< the options that ran
  bool repair = false;                       ///< non-manifold splitting asked for
  /// What was done with non-orientable components: "refuse", "cut" or "drop".
  std::string nonorientable = "refuse";
  int eval_k = 0;                            ///< 0: no evaluation (then `evaluation` is ignored)
  const SpectralEvaluation* evaluation = nullptr;
  double eval_seconds = 0, wall_seconds = 0;
};

/// A SimplifyPlan as JSON: its fields under their C++ names, the method by its
/// command-line name, the levels as {partitions, target, k, global}.
nlohmann::json plan_json(const SimplifyPlan& plan);

/// The `simplify --report` document (the plan that ran under "plan").
nlohmann::json simplify_report_json(const SimplifyResult& r, const ReportInputs& in);

}  // namespace specsimp::cli
