// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// run_simplify_job()'s evaluation eigenpairs of the input, computed while the
// simplification runs.
#include <specsimp/eigen.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include <algorithm>
#include <atomic>
#include <future>
#include <optional>
#include <thread>

namespace specsimp::detail {

/// Inputs of up to this many vertices have the evaluation's eigenpairs computed while
/// the simplification runs; larger ones after it, so that the memory of the two (the
/// Lanczos basis alone is 2 k_eval + 1 vectors of the input's size) does not add up.
constexpr Index kEarlyEigenpairsMaxVertices = 300000;

/// The evaluation's eigenpairs of the input (unit area, k_eval + 1 of them) depend on the
/// input alone: with a core to spare they are computed on their own thread while the
/// simplification runs, which on a mesh of one partition keeps one core nearly idle.
/// Destroyed before evaluate() (the simplification failed), it stops the solve and waits.
class EarlyEigenpairs {
 public:
  /// The solve's thread's niceness (Linux).
  static constexpr int kNice = 10;

  /// Worth starting: a thread to spare (`threads`, 0 for all cores, at least 2; with one
  /// thread asked for, none is added), an input of at most kEarlyEigenpairsMaxVertices,
  /// and a target above k_eval + 1 (a smaller output is evaluated with fewer eigenpairs).
  static bool worth(const Mesh& input, Index target, int k_eval, int threads) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return (threads > 0 ? threads : cores) >= 2 &&
           input.num_vertices() <= kEarlyEigenpairsMaxVertices && target > k_eval + 1;
  }

  /// Starts when `start`; otherwise evaluate() solves after the run, as before.
  EarlyEigenpairs(const Mesh& input, int k_eval, bool start) : input_(input), k_eval_(k_eval) {
    if (!start) return;
    future_ = std::async(std::launch::async, [this] {
#ifdef __linux__
      // A lower priority (kNice; on Linux per thread): it takes what the engine's
      // threads leave (the ends of passes, a helper's waits), not their cores.
      setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kNice);
#endif
      return solve(&stop_);
    });
  }

  /// Not started: solves now, on the calling thread (`stop` cancels it), so that every
  /// later evaluate() takes these eigenpairs (a hierarchy's levels).
  void solve_now(const std::atomic<bool>* stop) {
    if (!pairs_ && !future_.valid()) pairs_ = solve(stop);
  }
  ~EarlyEigenpairs() {
    if (!future_.valid()) return;
    stop_ = true;
    future_.wait();
  }
  EarlyEigenpairs(const EarlyEigenpairs&) = delete;
  EarlyEigenpairs& operator=(const EarlyEigenpairs&) = delete;

  /// evaluate_spectral() of `coarse` against the input: with the early eigenpairs when
  /// they were started (waits for them; rethrows the solve's error), else from the input.
  SpectralEvaluation evaluate(const Mesh& coarse, const Eigen::SparseMatrix<double>& P,
                              const EvaluationOptions& options) {
    const EigenPairs* input_pairs = pairs();
    if (!input_pairs) return evaluate_spectral(input_, coarse, P, options);
    return evaluate_spectral(input_pairs->values, input_pairs->vectors, coarse, P, options);
  }
  /// The early eigenpairs (waits for them, rethrows the solve's error); null when they
  /// were not started.
  const EigenPairs* pairs() {
    if (!pairs_ && future_.valid()) pairs_ = future_.get();
    return pairs_ ? &*pairs_ : nullptr;
  }

  /// Moves the early eigenpairs out (waits for them); empty when they were not started.
  std::optional<EigenPairs> take() {
    pairs();
    return std::move(pairs_);
  }

 private:
  /// The input's unit-area eigenpairs, k_eval + 1 of them (all but one when it has fewer
  /// vertices).
  EigenPairs solve(const std::atomic<bool>* stop) {
    const Mesh f = unit_area_copy(input_);
    EigenSolverOptions o;
    o.stop = stop;
    return generalized_eigs(cotan_laplacian(f), barycentric_mass(f),
                            std::min<Index>(k_eval_ + 1, f.num_vertices() - 1), o);
  }

  const Mesh& input_;
  const int k_eval_;
  std::atomic<bool> stop_{false};
  std::future<EigenPairs> future_;
  std::optional<EigenPairs> pairs_;
};

}  // namespace specsimp::detail
