// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace specsimp {

double mean_relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int count) {
  const Eigen::Index k = std::min<Eigen::Index>({a.size(), b.size(), count});
  if (k <= 0) return 0.0;
  const double scale = a.head(k).cwiseAbs().maxCoeff();
  double sum = 0.0;
  int used = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    if (std::abs(a[i]) <= kZeroEigenvalue * scale) continue;
    sum += std::abs(b[i] - a[i]) / std::abs(a[i]);
    ++used;
  }
  return used ? sum / used : 0.0;
}

int leading_zero_count(const Eigen::VectorXd& values) {
  if (values.size() == 0) return 0;
  const double scale = values.cwiseAbs().maxCoeff();
  int zeros = 0;
  while (zeros < values.size() && std::abs(values[zeros]) <= kZeroEigenvalue * scale) ++zeros;
  return zeros;
}

SpectrumComparison compare_spectra(const Eigen::VectorXd& fine, const Eigen::VectorXd& coarse,
                                   int k_levd) {
  // One zero eigenvalue per component carries no information: the sequences compared
  // keep one zero and the non-zero eigenvalues, so a mesh of 44 components compares its
  // non-zero eigenvalues, and a connected mesh compares exactly its first ones.
  SpectrumComparison c;
  c.fine_zero_eigenvalues = leading_zero_count(fine);
  c.coarse_zero_eigenvalues = leading_zero_count(coarse);
  const auto drop = [](const Eigen::VectorXd& v, int zeros) -> Eigen::VectorXd {
    const Eigen::Index skip = std::max(zeros - 1, 0);
    return v.tail(v.size() - skip);
  };
  const Eigen::VectorXd f = drop(fine, c.fine_zero_eigenvalues);
  const Eigen::VectorXd g = drop(coarse, c.coarse_zero_eigenvalues);
  c.compared = static_cast<int>(std::min(f.size(), g.size()));
  c.k_levd_used = std::min(k_levd, c.compared);
  c.levd = levd(f.head(c.k_levd_used), g.head(c.k_levd_used));
  c.rel_err_first = mean_relative_error(f, g, c.k_levd_used);
  c.rel_err_all = mean_relative_error(f, g, c.compared);
  return c;
}

double commutativity_norm(const Eigen::MatrixXd& C, const Eigen::VectorXd& fine_values,
                          const Eigen::VectorXd& coarse_values) {
  const double c2 = C.squaredNorm();
  if (!(c2 > 0)) return 0.0;
  const Eigen::MatrixXd D =
      C * fine_values.asDiagonal() - coarse_values.asDiagonal() * C;  // C Lambda - Lambda~ C
  return std::sqrt(D.squaredNorm() / c2);
}

double orthonormality_norm(const Eigen::MatrixXd& C) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(C.cols(), C.cols());
  return (C.transpose() * C - I).norm();
}

Mesh unit_area_copy(const Mesh& mesh) {
  Mesh m = mesh;
  normalize_unit_area(m);
  return m;
}

namespace {

/// Throws ParameterError unless t is a finite time >= 0.
void check_time(double t, const char* what) {
  if (!(t >= 0.0) || !std::isfinite(t))
    throw ParameterError(std::string(what) + ": time must be finite and >= 0, got " +
                         std::to_string(t));
}

}  // namespace

bool narrow_cut(const SpectralEvaluation& e) {
  return e.cut_gap * e.k_used < kNarrowCutGap;  // false for NaN
}

SpectralEvaluation evaluate_spectral(const Eigen::VectorXd& fine_values,
                                     const Eigen::MatrixXd& fine_vectors, const Mesh& coarse,
                                     const Eigen::SparseMatrix<double>& P,
                                     const EvaluationOptions& options) {
  check_projection(P, coarse.num_vertices(), fine_vectors.rows());
  for (double t : options.hks_times) check_time(t, "hks_times");
  check_laplacian_defined(coarse);
  const Mesh c = unit_area_copy(coarse);
  const int k =
      std::min<int>({options.k_eval, c.num_vertices() - 1, static_cast<int>(fine_values.size())});
  if (k < 1) throw InputError("coarse mesh too small to evaluate");
  // One eigenpair more than used, as for the fine mesh (cut_gap): a mesh evaluated
  // against itself then gives the same values on both sides, not two solves' round-off.
  EigenSolverOptions solver;
  solver.stop = options.stop;
  const EigenPairs coarse_eigs = generalized_eigs(cotan_laplacian(c), barycentric_mass(c),
                                                  std::min(k + 1, c.num_vertices() - 1), solver);
  SpectralEvaluation e;
  e.coarse_mass = barycentric_mass(c);
  const Eigen::VectorXd& mass = e.coarse_mass;
  e.k_used = k;
  e.fine_values = fine_values.head(k);
  e.coarse_values = coarse_eigs.values.head(k);
  e.coarse_vectors = coarse_eigs.vectors.leftCols(k);
  // Eq. 4.1: C = Phi~^T M~ P Phi
  const Eigen::MatrixXd PPhi = P * fine_vectors.leftCols(k);
  e.C = e.coarse_vectors.transpose() * mass.asDiagonal() * PPhi;
  e.CL = commutativity_norm(e.C, e.fine_values, e.coarse_values);
  e.CD = orthonormality_norm(e.C);
  const SpectrumComparison cmp = compare_spectra(e.fine_values, e.coarse_values, options.k_levd);
  e.compared = cmp.compared;
  e.k_levd_used = cmp.k_levd_used;
  e.fine_zero_eigenvalues = cmp.fine_zero_eigenvalues;
  e.coarse_zero_eigenvalues = cmp.coarse_zero_eigenvalues;
  e.levd = cmp.levd;
  e.eig_rel_err_first = cmp.rel_err_first;
  e.eig_rel_err_all = cmp.rel_err_all;
  if (fine_values.size() > k && std::abs(fine_values[k]) > 0)
    e.cut_gap = (fine_values[k] - fine_values[k - 1]) / std::abs(fine_values[k]);
  // The diagonal heat kernel signatures over the k pairs used (not the one past the cut).
  for (double t : options.hks_times) {
    const Eigen::VectorXd h_fine =
        diagonal_heat_kernel_signature(e.fine_values, fine_vectors.leftCols(k), t);
    const Eigen::VectorXd h_coarse =
        diagonal_heat_kernel_signature(e.coarse_values, e.coarse_vectors, t);
    e.hks_diag_err.push_back({t, transfer_error(h_coarse, P, h_fine, mass)});
  }
  return e;
}

SpectralEvaluation evaluate_spectral(const Mesh& fine, const Mesh& coarse,
                                     const Eigen::SparseMatrix<double>& P,
                                     const EvaluationOptions& options) {
  check_projection(P, coarse.num_vertices(), fine.num_vertices());
  for (double t : options.hks_times) check_time(t, "hks_times");  // before the solve
  check_laplacian_defined(fine);
  const Mesh f = unit_area_copy(fine);
  const int k = std::min<int>({options.k_eval, coarse.num_vertices() - 1, f.num_vertices() - 1});
  if (k < 1) throw InputError("mesh too small to evaluate");
  // One more than used when the mesh has it: the gap at the cut (cut_gap).
  EigenSolverOptions solver;
  solver.stop = options.stop;
  const EigenPairs fine_eigs = generalized_eigs(cotan_laplacian(f), barycentric_mass(f),
                                                std::min(k + 1, f.num_vertices() - 1), solver);
  return evaluate_spectral(fine_eigs.values, fine_eigs.vectors, coarse, P, options);
}

Eigen::VectorXd heat_kernel_signature(const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors,
                                      Index reference, double t) {
  if (vectors.cols() != values.size())
    throw ParameterError("heat kernel: eigenvalue and eigenvector counts differ");
  if (reference < 0 || reference >= vectors.rows())
    throw ParameterError("heat kernel: reference vertex " + std::to_string(reference) +
                         " is not in 0.." + std::to_string(vectors.rows() - 1));
  if (!(t >= 0.0)) throw ParameterError("heat kernel: time must be >= 0");
  const Eigen::VectorXd weights =
      (-t * values.array()).exp().matrix().cwiseProduct(vectors.row(reference).transpose());
  return vectors * weights;
}

Eigen::VectorXd diagonal_heat_kernel_signature(const Eigen::VectorXd& values,
                                               const Eigen::MatrixXd& vectors, double t) {
  if (vectors.cols() != values.size())
    throw ParameterError("heat kernel signature: eigenvalue and eigenvector counts differ");
  check_time(t, "heat kernel signature");
  const Eigen::VectorXd weights = (-t * values.array()).exp().matrix();
  return vectors.cwiseAbs2() * weights;
}

namespace {

/// Throws InputError unless P (coarse by fine) fits the fields (and the mass).
void check_transfer(const Eigen::SparseMatrix<double>& P, const Eigen::VectorXd& coarse_field,
                    const Eigen::VectorXd& fine_field, Eigen::Index mass_size) {
  if (P.rows() != coarse_field.size() || P.cols() != fine_field.size() ||
      mass_size != coarse_field.size())
    throw InputError(
        "transfer error: P is " + std::to_string(P.rows()) + " x " + std::to_string(P.cols()) +
        ", the fields and the mass have " + std::to_string(coarse_field.size()) + ", " +
        std::to_string(fine_field.size()) + " and " + std::to_string(mass_size) + " values");
}

}  // namespace

Eigen::VectorXd transfer_error_field(const Eigen::VectorXd& coarse_field,
                                     const Eigen::SparseMatrix<double>& P,
                                     const Eigen::VectorXd& fine_field) {
  check_transfer(P, coarse_field, fine_field, coarse_field.size());
  const double scale = fine_field.size() ? fine_field.cwiseAbs().maxCoeff() : 0.0;
  return (coarse_field - P * fine_field).cwiseAbs() / std::max(scale, 1e-300);
}

Eigen::VectorXd projection_distances(const Mesh& fine, const Mesh& coarse,
                                     const Eigen::SparseMatrix<double>& P) {
  check_projection(P, coarse.num_vertices(), fine.num_vertices());
  const Eigen::MatrixXd on_fine = P * Eigen::MatrixXd(fine.V);
  return (Eigen::MatrixXd(coarse.V) - on_fine).rowwise().norm() /
         std::sqrt(std::max(surface_area(fine), 1e-300));
}

double transfer_error(const Eigen::VectorXd& coarse_field, const Eigen::SparseMatrix<double>& P,
                      const Eigen::VectorXd& fine_field, const Eigen::VectorXd& coarse_mass) {
  check_transfer(P, coarse_field, fine_field, coarse_mass.size());
  const Eigen::VectorXd carried = P * fine_field;
  return std::sqrt(coarse_mass.dot((coarse_field - carried).cwiseAbs2()) /
                   std::max(coarse_mass.dot(carried.cwiseAbs2()), 1e-300));
}

}  // namespace specsimp
