// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/eigen.h>
#include <specsimp/errors.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

namespace specsimp {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// Shift-invert operator of the symmetrised problem A = M^{-1/2} L M^{-1/2}:
/// y = (A - sigma I)^{-1} x = M^{1/2} (L - sigma M)^{-1} M^{1/2} x.
/// The factorization of L - sigma M (symmetric positive definite for sigma < 0) is an
/// Eigen simplicial LDL^T for small blocks and CHOLMOD's supernodal LL^T for big ones.
class ShiftInvertOp {
 public:
  using Scalar = double;

  ShiftInvertOp(const SpMat& L, const Eigen::VectorXd& mass, const std::atomic<bool>* stop)
      : L_(L), mass_(mass), sqrt_mass_(mass.cwiseSqrt()), stop_(stop) {}

  Eigen::Index rows() const { return L_.rows(); }
  Eigen::Index cols() const { return L_.cols(); }

  /// Restricts the operator to the complement of the columns of *Y (orthonormal).
  void set_deflation(const Eigen::MatrixXd* Y) { deflate_ = Y; }

  /// Number of eigenvalues below tau (Sylvester inertia of L - tau M via LDL^T),
  /// or -1 when the factorization fails.
  int count_below(double tau) const {
    check_stop();
    SpMat A = L_;
    for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= tau * mass_[i];
    Eigen::SimplicialLDLT<SpMat> ldlt(A);
    if (ldlt.info() != Eigen::Success) return -1;
    const Eigen::VectorXd d = ldlt.vectorD();
    if (!d.allFinite()) return -1;
    return static_cast<int>((d.array() < 0).count());
  }

  void set_shift(double sigma) {
    if (factored_ && sigma == sigma_) return;
    check_stop();
    sigma_ = sigma;
    factored_ = true;
    SpMat A = L_;
    for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= sigma * mass_[i];
    A.makeCompressed();
    if (A.rows() >= kCholmodMinSize) {
      cholmod_ = std::make_unique<Eigen::CholmodSupernodalLLT<SpMat>>();
      cholmod_->compute(A);
      if (cholmod_->info() != Eigen::Success)
        throw NumericalError("sparse Cholesky factorization of L - sigma M failed");
    } else {
      ldlt_ = std::make_unique<Eigen::SimplicialLDLT<SpMat>>();
      ldlt_->compute(A);
      if (ldlt_->info() != Eigen::Success)
        throw NumericalError("sparse LDL^T factorization of L - sigma M failed");
    }
  }

  void perform_op(const double* x_in, double* y_out) const {
    check_stop();
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    Eigen::VectorXd xin = x;
    if (deflate_) xin -= *deflate_ * (deflate_->transpose() * xin);
    const Eigen::VectorXd b = sqrt_mass_.cwiseProduct(xin);
    if (cholmod_)
      y = sqrt_mass_.cwiseProduct(cholmod_->solve(b));
    else
      y = sqrt_mass_.cwiseProduct(ldlt_->solve(b));
    if (deflate_) y -= *deflate_ * (deflate_->transpose() * y);
  }

 private:
  void check_stop() const {
    if (stop_ && stop_->load(std::memory_order_relaxed)) throw Cancelled("eigensolve cancelled");
  }

  static constexpr Eigen::Index kCholmodMinSize = 20000;
  const SpMat& L_;
  const Eigen::VectorXd& mass_;
  Eigen::VectorXd sqrt_mass_;
  const Eigen::MatrixXd* deflate_ = nullptr;
  const std::atomic<bool>* stop_ = nullptr;
  double sigma_ = 0;
  bool factored_ = false;
  std::unique_ptr<Eigen::SimplicialLDLT<SpMat>> ldlt_;
  std::unique_ptr<Eigen::CholmodSupernodalLLT<SpMat>> cholmod_;
};

/// Connected components of the sparsity graph of a symmetric matrix.
std::vector<int> matrix_components(const SpMat& L, int* count) {
  const int n = static_cast<int>(L.rows());
  std::vector<int> label(static_cast<size_t>(n), -1);
  std::vector<int> stack;
  int c = 0;
  for (int s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    label[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (SpMat::InnerIterator it(L, i); it; ++it) {
        const int j = static_cast<int>(it.row());
        if (label[j] < 0 && it.value() != 0.0) {
          label[j] = c;
          stack.push_back(j);
        }
      }
    }
    ++c;
  }
  *count = c;
  return label;
}

void fix_signs(Eigen::MatrixXd& vectors) {
  for (Eigen::Index j = 0; j < vectors.cols(); ++j) {
    Eigen::Index imax = 0;
    vectors.col(j).cwiseAbs().maxCoeff(&imax);
    if (vectors(imax, j) < 0) vectors.col(j) *= -1.0;
  }
}

/// Eigenpairs of one connected block (at most k of them).
EigenPairs solve_block(const SpMat& L, const Eigen::VectorXd& mass, int k,
                       const EigenSolverOptions& options) {
  const int n = static_cast<int>(L.rows());
  if (n <= std::max(options.dense_max_size, k + 2)) {
    EigenPairs all = dense_generalized_eigs(Eigen::MatrixXd(L), mass, options.compute_vectors);
    const int take = std::min(k, n);
    EigenPairs out;
    out.values = all.values.head(take);
    if (options.compute_vectors) out.vectors = all.vectors.leftCols(take);
    out.dense_blocks = 1;
    return out;
  }
  // Shift slightly below zero so L - sigma M is positive definite; scale-free choice.
  double ratio = 0.0;
  for (int i = 0; i < n; ++i) ratio += L.coeff(i, i) / mass[i];
  ratio /= n;
  const double sigma = -1e-6 * std::max(ratio, 1e-300);

  ShiftInvertOp op(L, mass, options.stop);
  int ncv = options.ncv > 0 ? options.ncv : std::max(2 * k + 1, k + 20);
  ncv = std::min(ncv, n);

  // Lanczos finds one vector per eigenspace of an exactly repeated eigenvalue (a
  // symmetric mesh); Sylvester's inertia of L - tau M tells how many eigenvalues lie
  // below tau, and missing ones are found by re-running on the deflated operator.
  std::vector<double> values;
  Eigen::MatrixXd W(n, 0);  // found vectors, orthonormal in the symmetrised space
  for (int round = 0; round < 6; ++round) {
    const int nev = std::min<int>(k, n - static_cast<int>(W.cols()) - 2);
    if (nev < 1) break;
    const int cv = std::min<int>(std::max(ncv, nev + 2), n - static_cast<int>(W.cols()));
    op.set_deflation(W.cols() ? &W : nullptr);
    bool converged = false;
    for (int attempt = 0, m = cv; attempt < 3 && !converged; ++attempt, m = std::min(n, 2 * m)) {
      Spectra::SymEigsShiftSolver<ShiftInvertOp> eigs(op, nev, std::max(m, nev + 1), sigma);
      eigs.init();
      eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                   Spectra::SortRule::SmallestAlge);
      if (eigs.info() != Spectra::CompInfo::Successful) continue;
      converged = true;
      const Eigen::VectorXd v = eigs.eigenvalues();
      const Eigen::MatrixXd E = eigs.eigenvectors();
      const Eigen::Index old = W.cols();
      W.conservativeResize(n, old + v.size());
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        values.push_back(v[i]);
        W.col(old + i) = E.col(i);
      }
    }
    if (!converged)
      throw NumericalError("eigensolver did not converge (n = " + std::to_string(n) +
                           ", k = " + std::to_string(k) + ")");
    if (static_cast<int>(values.size()) < k) continue;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const double lk = sorted[k - 1];
    const double tau = lk + 1e-7 * std::abs(lk) + 1e-12 * std::abs(sorted.back());
    const int below = op.count_below(tau);
    if (below < 0 || below <= k) break;  // all eigenvalues up to lambda_k found
  }
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });
  EigenPairs out;
  const int take = std::min<int>(k, static_cast<int>(values.size()));
  out.values.resize(take);
  for (int i = 0; i < take; ++i) out.values[i] = values[order[i]];
  if (options.compute_vectors) {
    out.vectors.resize(n, take);
    const Eigen::VectorXd inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
    for (int i = 0; i < take; ++i) out.vectors.col(i) = inv_sqrt_mass.cwiseProduct(W.col(order[i]));
  }
  out.sparse_blocks = 1;
  return out;
}

}  // namespace

EigenPairs dense_generalized_eigs(const Eigen::MatrixXd& L, const Eigen::VectorXd& mass,
                                  bool compute_vectors) {
  const Eigen::VectorXd s = mass.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = s.asDiagonal() * L * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      0.5 * (A + A.transpose()), compute_vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) throw NumericalError("dense eigensolver failed");
  EigenPairs out;
  out.values = solver.eigenvalues();
  if (compute_vectors) out.vectors = s.asDiagonal() * solver.eigenvectors();
  out.dense_blocks = 1;
  return out;
}

EigenPairs generalized_eigs(const SpMat& L, const Eigen::VectorXd& mass, int k,
                            const EigenSolverOptions& options) {
  const int n = static_cast<int>(L.rows());
  if (L.rows() != L.cols() || mass.size() != L.rows())
    throw ParameterError("eigensolver: L must be square and match the mass vector");
  if (k < 1 || k >= n + 1 || n < k + 1)
    throw ParameterError("cannot compute " + std::to_string(k) + " eigenpairs of a " +
                         std::to_string(n) + "-vertex operator (need at least " +
                         std::to_string(k + 1) + " vertices)");
  for (int i = 0; i < n; ++i)
    if (!(mass[i] > 0) || !std::isfinite(mass[i]))
      throw NumericalError("mass matrix entry " + std::to_string(i) +
                           " is not positive (isolated or zero-area vertex)");

  int num_blocks = 0;
  const std::vector<int> label = matrix_components(L, &num_blocks);
  if (num_blocks == 1) {
    EigenPairs out = solve_block(L, mass, k, options);
    if (options.compute_vectors) fix_signs(out.vectors);
    return out;
  }

  // Block by block: extract, solve, merge the k smallest.
  struct Candidate {
    double value;
    int block;
    int index;
  };
  std::vector<Candidate> candidates;
  std::vector<EigenPairs> results(static_cast<size_t>(num_blocks));
  std::vector<std::vector<int>> members(static_cast<size_t>(num_blocks));
  std::vector<int> local(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    local[i] = static_cast<int>(members[label[i]].size());
    members[label[i]].push_back(i);
  }
  EigenPairs out;
  for (int b = 0; b < num_blocks; ++b) {
    const auto& idx = members[b];
    const int nb = static_cast<int>(idx.size());
    std::vector<Eigen::Triplet<double>> t;
    for (int i : idx)
      for (SpMat::InnerIterator it(L, i); it; ++it)
        t.emplace_back(local[it.row()], local[i], it.value());
    SpMat Lb(nb, nb);
    Lb.setFromTriplets(t.begin(), t.end());
    Eigen::VectorXd mb(nb);
    for (int i = 0; i < nb; ++i) mb[i] = mass[idx[i]];
    const int kb = std::min(k, nb);
    if (nb == 1) {
      results[b].values = Eigen::VectorXd::Constant(1, Lb.coeff(0, 0) / mb[0]);
      results[b].vectors = Eigen::MatrixXd::Constant(1, 1, 1.0 / std::sqrt(mb[0]));
      results[b].dense_blocks = 1;
    } else if (kb >= nb - 1) {
      results[b] = dense_generalized_eigs(Eigen::MatrixXd(Lb), mb, options.compute_vectors);
    } else {
      results[b] = solve_block(Lb, mb, kb, options);
    }
    out.sparse_blocks += results[b].sparse_blocks;
    out.dense_blocks += results[b].dense_blocks;
    for (int i = 0; i < std::min<int>(kb, static_cast<int>(results[b].values.size())); ++i)
      candidates.push_back({results[b].values[i], b, i});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.value < b.value; });
  out.values.resize(k);
  if (options.compute_vectors) out.vectors = Eigen::MatrixXd::Zero(n, k);
  for (int j = 0; j < k; ++j) {
    const Candidate& c = candidates[j];
    out.values[j] = c.value;
    if (options.compute_vectors) {
      const auto& idx = members[c.block];
      for (size_t i = 0; i < idx.size(); ++i)
        out.vectors(idx[i], j) = results[c.block].vectors(static_cast<Eigen::Index>(i), c.index);
    }
  }
  if (options.compute_vectors) fix_signs(out.vectors);
  return out;
}

}  // namespace specsimp
