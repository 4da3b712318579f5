// SPDX-License-Identifier: GPL-3.0-or-later
// run_simplify_job(): prepare, resolve, early eigenpairs, simplify, carry the attributes,
// evaluate.
#include "eigen/early_eigenpairs.h"
#include "simplify/polish.h"
#include "simplify/simplify_internal.h"

#include <specsimp/errors.h>
#include <specsimp/job.h>
#include <specsimp/operators.h>
#include <specsimp/options.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

namespace specsimp {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A hierarchy's vertex counts: the counts given, or the fractions of `vertices`.
std::vector<Index> level_counts(const SimplifyJobOptions& options, Index vertices) {
  if (!options.level_vertices.empty() && !options.level_ratios.empty())
    throw ParameterError("levels: give vertex counts or fractions, not both");
  std::vector<Index> counts = options.level_vertices;
  for (double r : options.level_ratios) {  // as a ratio is resolved
    SimplifyOptions fraction;
    fraction.ratio = r;
    counts.push_back(resolve_target(vertices, fraction));
  }
  return counts;
}

/// SimplifyOptions::keep as indices of the prepared mesh: each index of the source (the
/// file when prepare.source_to_mesh is given, the mesh as given otherwise) through
/// source_to_mesh and the repairs' old_to_new. ParameterError for an index out of range
/// or of a vertex the reader or the repairs dropped.
std::vector<Index> prepared_keep(const std::vector<Index>& keep, const PrepareOptions& prepare,
                                 const RepairReport& repair) {
  const std::vector<Index>& source = prepare.source_to_mesh;
  const Index n = static_cast<Index>(source.empty() ? repair.old_to_new.size() : source.size());
  std::vector<Index> mapped;
  mapped.reserve(keep.size());
  for (Index v : keep) {
    if (v < 0 || v >= n)
      throw ParameterError("keep: vertex " + std::to_string(v) + " is out of range [0, " +
                           std::to_string(n) + ")");
    const Index m = source.empty() ? v : source[static_cast<size_t>(v)];
    const Index p = m < 0 ? -1 : repair.old_to_new[static_cast<size_t>(m)];
    if (p < 0)
      throw ParameterError("keep: vertex " + std::to_string(v) +
                           " is in no face of the mesh simplified (unreferenced, or removed by "
                           "the repairs)");
    mapped.push_back(p);
  }
  return mapped;
}

}  // namespace

void set_file_source(PrepareOptions& prepare, const std::string& path, const ReadInfo& read_info) {
  prepare.name = path;
  prepare.source_to_mesh = read_info.file_to_mesh;
  prepare.face_to_source = read_info.face_to_file;
  prepare.index_note = "0-based vertex indices of the file";
  prepare.face_source = "the file";
  auto counted = [](Index n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  prepare.earlier_changes.clear();
  if (read_info.triangulated_polygons > 0)
    prepare.earlier_changes =
        "triangulated " + counted(read_info.triangulated_polygons, "polygon", "polygons");
  if (read_info.dropped_unreferenced > 0)
    prepare.earlier_changes +=
        (prepare.earlier_changes.empty() ? "" : ", ") + std::string("dropped ") +
        counted(read_info.dropped_unreferenced, "unreferenced vertex", "unreferenced vertices") +
        " of the file";
}

SimplifyJobResult run_simplify_job(Mesh input, const SimplifyJobOptions& options) {
  return run_simplify_job(std::move(input), options, MeshAttributes{});
}

SimplifyJobResult run_simplify_job(Mesh input, const SimplifyJobOptions& options,
                                   const MeshAttributes& attributes) {
  const auto t0 = Clock::now();
  check_attributes(attributes, input.num_vertices());
  const int eval_k = options.eval_k;
  if (eval_k < 1 || eval_k > kMaxEvalK)
    throw ParameterError("eval_k: expected an integer in [1, " + std::to_string(kMaxEvalK) +
                         "], got " + std::to_string(eval_k));
  check_simplify_options(options.simplify);
  auto phase = [&](const std::string& text) {
    if (options.phase) options.phase(text);
  };
  SimplifyJobResult job;
  check_far_outlier(input, options.prepare.source_to_mesh);
  job.preparation = prepare_mesh(input, options.prepare);
  job.seconds_prepare = seconds_since(t0);
  if (options.warn && !job.preparation.changes.empty()) options.warn(job.preparation.changes);
  const std::vector<Index> levels = level_counts(options, input.num_vertices());
  const bool hierarchy = !levels.empty();
  SimplifyOptions simplify_options = options.simplify;  // keep: of the prepared mesh
  simplify_options.keep =
      prepared_keep(options.simplify.keep, options.prepare, job.preparation.repair);
  const Index target = hierarchy ? *std::min_element(levels.begin(), levels.end())
                                 : resolve_target(input.num_vertices(), options.simplify);
  // The evaluation (and a page drawing the input's eigenvectors) takes these eigenpairs
  // of the input, and so does the spectral polish (more of them): computed on a spare
  // core while the simplification runs, when worth it. A smaller output than k_eval + 1
  // is evaluated with fewer eigenpairs, so not with these.
  const int eval_pairs = eval_k + 1;
  const bool early_for_eval =
      (options.evaluate || options.early_input_eigenpairs) && target > eval_pairs;
  const int polish_pairs =
      !hierarchy && detail::resolve_polish_steps(options.simplify, input.num_vertices(), target) > 0
                               ? detail::polish_input_pairs(options.simplify.polish.k, target,
                                                            input.num_vertices())
                               : 0;
  detail::EarlyEigenpairs early(
      input,
      early_for_eval || polish_pairs == 0 ? std::max(eval_pairs, polish_pairs) : polish_pairs,
      (early_for_eval || polish_pairs > 0) &&
          detail::EarlyEigenpairs::worth(input, options.simplify.threads));
  phase("simplifying");
  if (hierarchy) {
    HierarchyResult h = simplify_hierarchy(input, levels, simplify_options);
    job.result = std::move(h.run);
    job.levels = std::move(h.levels);
  } else {
    job.result = detail::simplify(input, simplify_options, early);
  }
  if (!attributes.empty() || !attributes.dropped.empty()) {
    const MeshAttributes prepared =
        renumber_attributes(attributes, job.preparation.repair.new_to_old);
    job.attributes = transfer_attributes(prepared, job.result.P);
    for (const HierarchyLevel& l : job.levels)
      job.level_attributes.push_back(transfer_attributes(prepared, l.P));
  }

  const auto te = Clock::now();
  // The early eigenpairs the evaluation takes: its k_eval + 1 (the polish may have asked
  // for more).
  const bool eval_takes_early = early_for_eval || hierarchy;
  auto evaluate = [&](const Mesh& coarse, const Eigen::SparseMatrix<double>& P,
                      const EvaluationOptions& eo) {
    const EigenPairs* p = eval_takes_early ? early.pairs() : nullptr;
    if (!p) return evaluate_spectral(input, coarse, P, eo);
    const Eigen::Index c = std::min<Eigen::Index>(p->values.size(), eval_pairs);
    return evaluate_spectral(p->values.head(c), p->vectors.leftCols(c), coarse, P, eo);
  };
  if (options.evaluate) {
    const std::string k = " (k " + std::to_string(eval_k) + ")";
    phase("evaluation: eigenpairs of the input" + k);
    const bool early_pairs = eval_takes_early && early.pairs() != nullptr;
    phase(early_pairs ? "evaluation: eigenpairs of the output" + k
                      : "evaluation: eigenpairs of the input and the output" + k);
    EvaluationOptions eo;
    eo.k_eval = eval_k;
    eo.stop = options.stop;
    if (hierarchy) {
      // The input's eigenpairs once, for every level.
      if (!early_pairs) early.solve_now(options.stop);
      for (size_t i = 0; i < job.levels.size(); ++i) {
        phase("evaluation: level " + std::to_string(i + 1) + " of " +
              std::to_string(job.levels.size()) + k);
        job.level_evaluations.push_back(evaluate(job.levels[i].mesh, job.levels[i].P, eo));
      }
      job.evaluation = job.level_evaluations.back();
    } else {
      job.evaluation = evaluate(job.result.mesh, job.result.P, eo);
    }
  }
  if (eval_takes_early) {
    job.input_eigenpairs = early.take();
    EigenPairs* p = job.input_eigenpairs ? &*job.input_eigenpairs : nullptr;
    if (p && p->values.size() > eval_pairs) {
      p->values.conservativeResize(eval_pairs);
      p->vectors.conservativeResize(Eigen::NoChange, eval_pairs);
    }
  }
  job.seconds_evaluation = seconds_since(te);
  job.input = std::move(input);
  job.seconds_total = seconds_since(t0);
  return job;
}

}  // namespace specsimp
