// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file job.h
/// The whole simplify job, as `specsimp simplify` and Python's specsimp.simplify() run
/// it: prepare the input (repairs and refusals), resolve the target, compute the
/// evaluation's eigenpairs of the input on a spare core while the simplification runs,
/// simplify, evaluate, and describe it all in one report.

#include <specsimp/attributes.h>
#include <specsimp/eigen.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/repair.h>
#include <specsimp/simplify.h>

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace specsimp {

/// Eigenvectors an evaluation may ask for (EvaluationOptions::k_eval).
inline constexpr int kMaxEvalK = 2000;

struct SimplifyJobOptions {
  /// The simplification's options. Its `keep` names vertices of the source the user
  /// knows (the file when prepare.source_to_mesh is given, otherwise the mesh given to
  /// run_simplify_job()); the job maps them onto the prepared mesh (ParameterError for an
  /// index out of range or of a vertex the reader or the repairs dropped).
  SimplifyOptions simplify;
  /// prepare_mesh()'s options: the repairs, and how messages name the input.
  PrepareOptions prepare;
  /// A hierarchy instead of one output (simplify_hierarchy()): its levels' vertex
  /// counts, or their fractions of the prepared input's vertices (one of the two; the
  /// simplify options' target and ratio then unset).
  std::vector<Index> level_vertices;
  std::vector<double> level_ratios;
  /// Evaluate the output against the input (evaluate_spectral()).
  bool evaluate = true;
  /// Eigenvectors of the evaluation's functional map, in [1, kMaxEvalK].
  int eval_k = 100;
  /// Compute the input's eigenpairs of the evaluation (eval_k + 1, unit area) on a spare
  /// core while the simplification runs even without an evaluation, for a page that
  /// draws them (SimplifyJobResult::input_eigenpairs).
  bool early_input_eigenpairs = false;
  /// Told prepare_mesh()'s warning line (Preparation::changes: what was repaired) as soon
  /// as the input is prepared, when it changed anything.
  std::function<void(const std::string&)> warn;
  /// Told what the job starts next ("simplifying", "evaluation: eigenpairs of the output
  /// (k 100)"), on the calling thread.
  std::function<void(const std::string&)> phase;
  /// Set to true to stop the evaluation's eigensolves (Cancelled is thrown);
  /// SimplifyOptions::progress cancels the simplification.
  const std::atomic<bool>* stop = nullptr;
};

struct SimplifyJobResult {
  Mesh input;               ///< the input as simplified: after prepare_mesh()
  Preparation preparation;  ///< what prepare_mesh() changed (changes: "" for none)
  SimplifyResult result;    ///< the output mesh, P (#output by #input), the levels, kept
  /// A hierarchy's levels, finest first (the last is `result`'s output); empty for one
  /// output.
  std::vector<HierarchyLevel> levels;
  /// With `evaluate`, each level's evaluation against the input (the last is `evaluation`).
  std::vector<SpectralEvaluation> level_evaluations;
  std::optional<SpectralEvaluation> evaluation;  ///< with `evaluate`
  /// The input's unit-area eigenpairs of the evaluation (eval_k + 1), when they were
  /// computed on a spare core while the simplification ran (a core to spare, an input of
  /// at most 300,000 vertices, a target above eval_k + 1).
  std::optional<EigenPairs> input_eigenpairs;
  /// The output's per-vertex attributes: the input's, renumbered as prepare_mesh()
  /// renumbered the vertices (RepairReport::new_to_old), then carried through P
  /// (transfer_attributes()). Empty when the input has none.
  MeshAttributes attributes;
  /// A hierarchy's: each level's attributes, carried through its P (as `levels`).
  std::vector<MeshAttributes> level_attributes;
  double seconds_prepare = 0;     ///< prepare_mesh()
  double seconds_evaluation = 0;  ///< after the simplification (the early solve: during it)
  double seconds_total = 0;
};

/// Sets what of `prepare` names an input read from the file `path`: its name, the
/// file's 0-based vertex indices and faces (read_info's maps) for the messages, and
/// earlier_changes (the polygons the reader triangulated, the unreferenced vertices it
/// dropped). The repairs and the hints naming a front end's flags are left as they are.
void set_file_source(PrepareOptions& prepare, const std::string& path, const ReadInfo& read_info);

/// Runs the job on `input` (a mesh as read: prepare_mesh() repairs it first; its
/// refusals throw InputError). Throws ParameterError for options out of range, Cancelled
/// when the progress callback or `stop` ends it.
SimplifyJobResult run_simplify_job(Mesh input, const SimplifyJobOptions& options);

/// run_simplify_job() of an input with per-vertex attributes (a row per vertex of
/// `input`, checked by check_attributes(): ParameterError), carried to the output
/// (SimplifyJobResult::attributes).
SimplifyJobResult run_simplify_job(Mesh input, const SimplifyJobOptions& options,
                                   const MeshAttributes& attributes);

/// Names the report gives the job's files, and the front end's own timing.
struct ReportContext {
  std::string input, output;  ///< file names as given ("" in Python: null)
  double wall_seconds = 0;    ///< the front end's wall time (reading and writing included)
  /// A hierarchy's mesh files, finest first (empty: null in the report).
  std::vector<std::string> level_outputs;
};

/// The `simplify --report` JSON document (2-space indent): "parameters" (what ran, the
/// defaults resolved), "options" (every option the method reads, as given: null when
/// automatic), "plan", "kept" (a pair [index as given, output index] per
/// SimplifyOptions::keep entry, in their order), "levels", "seconds", with an evaluation
/// "metrics" (evaluation_json()'s metrics) and, for a hierarchy, "hierarchy": per level
/// its target, vertices, faces, reached_target, kept (the level's vertex of each keep
/// entry), output file and metrics.
std::string simplify_report_json(const SimplifyJobResult& job, const SimplifyJobOptions& options,
                                 const ReportContext& context);

/// The metrics of an evaluation as one JSON object (compact): k_eval, CL, CD, levd,
/// k_levd, compared_eigenvalues, the zero counts, eig_rel_err_first, eig_rel_err_all,
/// cut_gap (null when unknown), hks_diag_err (a list of {"t", "err"}, in the order of
/// EvaluationOptions::hks_times). The "metrics" of the report and of compare.
std::string evaluation_metrics_json(const SpectralEvaluation& e);

/// Eigenvalues with the round-off around each zero eigenvalue (one per component) set to 0.
Eigen::VectorXd zero_round_off(Eigen::VectorXd values);

/// `specsimp eval --json`'s document (compact): the file names or descriptions of the
/// fine mesh, the coarse mesh and P ("given", "closest-point"), both sizes, both spectra
/// with round-off around their zero eigenvalues set to 0, the metrics, and "seconds"
/// unless `seconds` is NaN.
std::string evaluation_json(const SpectralEvaluation& e, const std::string& fine,
                            const std::string& coarse, const std::string& p_source,
                            Index fine_vertices, Index coarse_vertices,
                            double seconds = std::numeric_limits<double>::quiet_NaN());

}  // namespace specsimp
