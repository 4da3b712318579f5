#pragma once
// The command line's and the Python module's simplify: the evaluation's eigenpairs of
// the input, computed while the simplification runs.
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
#include <thread>

namespace specsimp::cli {

/// Inputs of up to this many vertices have the evaluation's eigenpairs computed while
/// the simplification runs; larger ones after it, so that the memory of the two (the
/// Lanczos basis alone is 2 k_eval + 1 vectors of the input's size) does not add up.
constexpr Index kEarlyEigenpairsMaxVertices = 300000;

/// The evaluation's eigenpairs of the input (unit area, k_eval + 1 of them) depend on the
/// input alone: with a core to spare they are computed on their own thread while the
/// simplification runs, which on a mesh of one partition keeps one core nearly idle.
/// Destroyed before get() (the simplification failed), it stops the solve and waits.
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

  /// Starts when `start`; otherwise get() has nothing (valid() false).
  EarlyEigenpairs(const Mesh& input, int k_eval, bool start) {
    if (!start) return;
    future_ = std::async(std::launch::async, [&input, k_eval, this] {
#ifdef __linux__
      // A lower priority (kNice; on Linux per thread): it takes what the engine's
      // threads leave (the ends of passes, a helper's waits), not their cores
      // (armadillo -> 3000: 14.8-15.2 s at the same priority, 13.5-13.8 s so).
      setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kNice);
#endif
      const Mesh f = unit_area_copy(input);
      EigenSolverOptions o;
      o.stop = &stop_;
      return generalized_eigs(cotan_laplacian(f), barycentric_mass(f), k_eval + 1, o);
    });
  }
  ~EarlyEigenpairs() {
    if (!future_.valid()) return;
    stop_ = true;
    future_.wait();
  }
  EarlyEigenpairs(const EarlyEigenpairs&) = delete;
  EarlyEigenpairs& operator=(const EarlyEigenpairs&) = delete;

  bool valid() const { return future_.valid(); }
  /// Waits for the eigenpairs (rethrows the solve's error).
  EigenPairs get() { return future_.get(); }

 private:
  std::atomic<bool> stop_{false};
  std::future<EigenPairs> future_;
};

}  // namespace specsimp::cli
