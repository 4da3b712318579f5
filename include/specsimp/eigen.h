// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file eigen.h
/// Generalized symmetric eigenproblem L v = lambda M v for the smallest eigenvalues,
/// with L sparse symmetric positive semi-definite and M diagonal positive.
/// Knows sparse matrices, not meshes.

#include <specsimp/abi.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <atomic>

namespace specsimp {

struct EigenSolverOptions {
  /// Blocks (connected components of L's sparsity graph) up to this size use the
  /// dense solver; larger ones use Spectra's shift-invert Lanczos over a sparse
  /// Cholesky (LDL^T) factorization.
  int dense_max_size = 64;
  double tolerance = 1e-10;   ///< Lanczos relative tolerance on Ritz values
  int max_iterations = 1000;  ///< Lanczos restarts
  int ncv = 0;                ///< Lanczos subspace size; 0 chooses max(2k+1, k+20)
  bool compute_vectors = true;
  /// When set, checked before each factorization and Lanczos step: once it is true the
  /// solve stops and throws Cancelled (a cancelled simplify(), SimplifyOptions::progress).
  const std::atomic<bool>* stop = nullptr;
};

/// The first k eigenpairs.
struct EigenPairs {
  Eigen::VectorXd values;   ///< k eigenvalues, ascending
  Eigen::MatrixXd vectors;  ///< n by k, M-orthonormal (V^T M V = I); empty if not asked
  int sparse_blocks = 0;    ///< blocks solved with Lanczos
  int dense_blocks = 0;     ///< blocks solved densely
};

/// Smallest k eigenpairs of L v = lambda M v.
/// Several connected components are solved block by block and merged, so a repeated
/// zero eigenvalue (one per component) is found exactly. Eigenvector signs are fixed
/// (the largest-magnitude entry is positive) so results are reproducible.
/// @param L     n by n symmetric positive semi-definite (e.g. cotan_laplacian)
/// @param mass  n diagonal entries of M, all > 0
/// @param k     number of eigenpairs, 1 <= k < n
/// @param options  vectors or values only, the solver's tolerances, cancellation
/// Throws ParameterError when k is out of range and NumericalError if the solver fails.
EigenPairs generalized_eigs(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& mass,
                            int k, const EigenSolverOptions& options = {});

/// Dense reference solver for small problems: all n eigenpairs via
/// M^{-1/2} L M^{-1/2}, ascending.
EigenPairs dense_generalized_eigs(const Eigen::MatrixXd& L, const Eigen::VectorXd& mass,
                                  bool compute_vectors = true);

}  // namespace specsimp
