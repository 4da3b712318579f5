// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The input's unit-area eigenpairs computed on a spare core while the simplification
// runs: for run_simplify_job()'s evaluation and for the spectral polish (polish.h).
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

/// Inputs of up to this many vertices have their eigenpairs computed while the
/// simplification runs; larger ones after it, so that the memory of the two (the
/// Lanczos basis alone is 2 k + 1 vectors of the input's size) does not add up.
constexpr Index kEarlyEigenpairsMaxVertices = 300000;

/// The input's eigenpairs (unit area) depend on the input alone: with a core to spare they
/// are computed on their own thread while the simplification runs, which on a mesh of one
/// partition keeps one core nearly idle. Destroyed before they are taken (the
/// simplification failed), it stops the solve and waits.
class EarlyEigenpairs {
 public:
  /// The solve's thread's niceness (Linux).
  static constexpr int kNice = 10;

  /// Worth starting: a thread to spare (`threads`, 0 for all cores, at least 2; with one
  /// thread asked for, none is added) and an input of at most kEarlyEigenpairsMaxVertices.
  static bool worth(const Mesh& input, int threads) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return (threads > 0 ? threads : cores) >= 2 &&
           input.num_vertices() <= kEarlyEigenpairsMaxVertices;
  }

  /// `count` eigenpairs (all but one when the input has fewer vertices); started now when
  /// `start`, else solve_now() or nothing.
  EarlyEigenpairs(const Mesh& input, int count, bool start) : input_(input), count_(count) {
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

  /// Not started: solves now, on the calling thread (`stop` cancels it).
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

  /// The eigenpairs asked for at construction.
  int count() const { return count_; }
  /// The eigenpairs (waits for them, rethrows the solve's error); null when they were
  /// neither started nor solved.
  const EigenPairs* pairs() {
    if (!pairs_ && future_.valid()) pairs_ = future_.get();
    return pairs_ ? &*pairs_ : nullptr;
  }

  /// Moves the eigenpairs out (waits for them); empty when there are none.
  std::optional<EigenPairs> take() {
    pairs();
    return std::move(pairs_);
  }

 private:
  EigenPairs solve(const std::atomic<bool>* stop) {
    const Mesh f = unit_area_copy(input_);
    EigenSolverOptions o;
    o.stop = stop;
    return generalized_eigs(cotan_laplacian(f), barycentric_mass(f),
                            std::min<Index>(count_, f.num_vertices() - 1), o);
  }

  const Mesh& input_;
  const int count_;
  std::atomic<bool> stop_{false};
  std::future<EigenPairs> future_;
  std::optional<EigenPairs> pairs_;
};

}  // namespace specsimp::detail
