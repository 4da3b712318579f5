#pragma once
// What the CLI and the Python module share: the JSON of `simplify --report` and of
// `eval --json`, and the preparation of an input mesh for simplification (the automatic
// repairs and refusals of `simplify`). Compiled into specsimp_app_support, a static
// library linked by the CLI and the Python module, so both give the same content.
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace specsimp::cli {

inline std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

/// Eigenvalues with round-off around each zero eigenvalue (one per component) set to 0.
Eigen::VectorXd zero_round_off(Eigen::VectorXd values);

/// The metrics of an evaluation as JSON: k_eval, CL, CD, levd15, eig_rel_err_15 and
/// eig_rel_err_100 (the keys of `eval --json`, the simplify report and compare).
nlohmann::json metrics_json(const SpectralEvaluation& e);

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
  int eval_k = 0;                            ///< 0: no evaluation (then `evaluation` is ignored)
  const SpectralEvaluation* evaluation = nullptr;
  double eval_seconds = 0, wall_seconds = 0;
};

/// The `simplify --report` document.
nlohmann::json simplify_report_json(const SimplifyResult& r, const ReportInputs& in);

/// The outcome of prepare_mesh: what was changed, for one warning line.
struct Preparation {
  std::string changes;  ///< "" when nothing changed
  /// The repairs' index map: input vertex -> prepared vertex (-1: removed).
  std::vector<Index> old_to_new;
};

/// Makes `mesh` manifold and oriented where that needs no guess (repair_mesh with the
/// default options, plus non-manifold splitting when `split_non_manifold`) and refuses
/// what simplify cannot take: non-manifold (after the repairs), non-orientable, or a
/// vertex with only zero-area faces. `name` starts every message; `to_source` maps the
/// mesh's vertices to the indices the user knows (ReadInfo::file_to_mesh; empty: the
/// mesh's own); `index_note` and `split_hint` complete the non-manifold message.
/// `changes`: what was changed before (the reader's triangulation...), continued.
/// Throws InputError.
Preparation prepare_mesh(Mesh& mesh, bool split_non_manifold, const std::string& name,
                         const std::vector<Index>& to_source, const std::string& index_note,
                         const std::string& split_hint, std::string changes = "");

}  // namespace specsimp::cli
