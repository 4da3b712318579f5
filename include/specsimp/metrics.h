// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file metrics.h
/// Spectral quality of a coarse mesh against its fine original (thesis §4.1).

#include <specsimp/mesh.h>
#include <specsimp/spectral_distance.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <atomic>
#include <limits>
#include <vector>

namespace specsimp {

/// Eigenvalues within this fraction of the largest magnitude count as zero.
inline constexpr double kZeroEigenvalue = 1e-9;

/// The number of leading (numerically) zero entries of ascending eigenvalues: one per
/// connected component of the mesh.
int leading_zero_count(const Eigen::VectorXd& values);

/// Mean of |b_i - a_i| / |a_i| over i < count where a_i is not (numerically) zero:
/// |a_i| > kZeroEigenvalue * max|a|. Zero eigenvalues (one per component) are skipped.
double mean_relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int count);

/// Eigenvalues of a fine and a coarse mesh compared: all but one of each side's zero
/// eigenvalues (one per component; the coarse mesh may have another count) are left out,
/// and the rest paired in order. For connected meshes: the first eigenvalues of both.
struct SpectrumComparison {
  int fine_zero_eigenvalues = 0;
  int coarse_zero_eigenvalues = 0;
  int compared = 0;           ///< pairs compared
  int k_levd_used = 0;        ///< min(k_levd, compared)
  double levd = 0;            ///< L_evd over the first k_levd_used pairs
  double rel_err_first = 0;   ///< mean relative error over the first k_levd_used pairs
  double rel_err_all = 0;     ///< mean relative error over all pairs
};
SpectrumComparison compare_spectra(const Eigen::VectorXd& fine, const Eigen::VectorXd& coarse,
                                   int k_levd);

/// ||C||_L = sqrt(||C Lambda - Lambda~ C||^2 / ||C||^2) (Eq. 4.6, Frobenius norms).
/// @param C            k by k functional map (rows: coarse basis, columns: fine basis)
/// @param fine_values  k fine eigenvalues (Lambda)
/// @param coarse_values k coarse eigenvalues (Lambda~)
double commutativity_norm(const Eigen::MatrixXd& C, const Eigen::VectorXd& fine_values,
                          const Eigen::VectorXd& coarse_values);

/// ||C||_D = ||C^T C - I|| (Eq. 4.6, Frobenius).
double orthonormality_norm(const Eigen::MatrixXd& C);

/// The fine mesh's eigenvalues k and k + 1 at the functional map's cut (k = k_used) form
/// a near-repeated pair when their relative gap (SpectralEvaluation::cut_gap) is below
/// this fraction of the mean relative spacing there, 1/k by Weyl's law (lambda_k grows
/// like k); with independent-looking spacings about 1 cut in 20. Any coarse mesh mixes
/// such a pair's eigenvectors, and ||C||_D and ||C||_L at k then depend on how much of
/// eigenvector k falls past the cut: its column can hold most of ||C||_D. narrow_cut().
constexpr double kNarrowCutGap = 0.25;

struct EvaluationOptions {
  int k_eval = 100;  ///< eigenvectors in the functional map
  int k_levd = 15;   ///< eigenvalues in L_evd and the first relative error
  /// Times t of the diagonal heat kernel signature errors (SpectralEvaluation::hks_diag_err)
  /// on the unit-area meshes, each finite and >= 0 (ParameterError otherwise); empty: none.
  /// The default: small, middle and large scales (heat spreads about sqrt(t), 3 %, 10 %
  /// and 30 % of a unit-area surface's side).
  std::vector<double> hks_times = {0.001, 0.01, 0.1};
  /// When set, the eigensolves look at it at every Lanczos step and factorization: once
  /// it is true the evaluation stops and throws Cancelled (EigenSolverOptions::stop).
  const std::atomic<bool>* stop = nullptr;
};

/// The error of the diagonal heat kernel signature at one time t: see
/// SpectralEvaluation::hks_diag_err.
struct HksDiagonalError {
  double t = 0;
  double err = 0;
};

/// Everything `specsimp eval` reports.
struct SpectralEvaluation {
  int k_used = 0;            ///< min(k_eval, #coarse - 1, #fine - 1)
  double CL = 0;             ///< ||C||_L over k_used
  double CD = 0;             ///< ||C||_D over k_used
  /// Eigenvalues compared (levd and the errors): the first k_used of each mesh, with
  /// all but one of its zero eigenvalues (one per component) left out, paired in order.
  /// For connected meshes this is simply the first k_used eigenvalues of both.
  int compared = 0;
  int k_levd_used = 0;           ///< min(k_levd, compared)
  int fine_zero_eigenvalues = 0;   ///< zero eigenvalues among the fine ones (components)
  int coarse_zero_eigenvalues = 0; ///< zero eigenvalues among the coarse ones
  double levd = 0;         ///< L_evd over the first k_levd_used compared eigenvalues
  double eig_rel_err_first = 0;   ///< mean relative error over the first k_levd_used
  double eig_rel_err_all = 0;  ///< mean relative error over all compared eigenvalues
  /// (lambda_{k+1} - lambda_k) / lambda_{k+1} of the fine mesh at k = k_used (see
  /// kNarrowCutGap). NaN when eigenvalue k_used + 1 is not known (evaluate_spectral()
  /// with precomputed eigenpairs has it when given a (k_used + 1)-th one).
  double cut_gap = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd fine_values;    ///< k_used eigenvalues of the (unit-area) fine mesh
  Eigen::VectorXd coarse_values;  ///< k_used eigenvalues of the (unit-area) coarse mesh
  Eigen::MatrixXd coarse_vectors; ///< #coarse by k_used, M~-orthonormal (unit area)
  Eigen::MatrixXd C;              ///< k_used by k_used functional map
  /// The diagonal heat kernel signature's error through P, one entry per
  /// EvaluationOptions::hks_times in its order: err = transfer_error(h~, P, h, M~) =
  /// ||h~ - P h||_M~ / ||P h||_M~, h = diagonal_heat_kernel_signature() of the first
  /// k_used fine eigenpairs, h~ that of the first k_used coarse ones (both unit area),
  /// M~ = coarse_mass. 0 when the coarse mesh is the fine one and P = I.
  std::vector<HksDiagonalError> hks_diag_err;
  Eigen::VectorXd coarse_mass;  ///< #coarse barycentric mass of the unit-area coarse mesh
};

/// Whether the functional map's cut splits a near-repeated pair of fine eigenvalues:
/// cut_gap x k_used below kNarrowCutGap (false when cut_gap is unknown).
bool narrow_cut(const SpectralEvaluation& e);

/// Evaluates a coarse mesh against the fine one through the projection P
/// (#coarse by #fine): C = Phi~^T M~ P Phi (Eq. 4.1). Both meshes are first scaled to
/// unit area, so tr(M) = tr(M~) = 1 (§4.2.5). Computes one fine eigenpair more than it
/// uses, for cut_gap. Throws InputError for mismatched sizes.
SpectralEvaluation evaluate_spectral(const Mesh& fine, const Mesh& coarse,
                                     const Eigen::SparseMatrix<double>& P,
                                     const EvaluationOptions& options = {});

/// As above with precomputed unit-area fine eigenpairs (values ascending, vectors
/// M-orthonormal), to evaluate several coarse meshes against one fine mesh.
SpectralEvaluation evaluate_spectral(const Eigen::VectorXd& fine_values,
                                     const Eigen::MatrixXd& fine_vectors, const Mesh& coarse,
                                     const Eigen::SparseMatrix<double>& P,
                                     const EvaluationOptions& options = {});

/// Heat kernel signature from a reference vertex (thesis §4.2.6):
/// h(x) = k_t(reference, x) = sum_i exp(-lambda_i t) phi_i(reference) phi_i(x), over the
/// given eigenpairs (vectors M-orthonormal). With every eigenpair, h is the heat at time
/// t from a unit of heat placed at `reference` (sum_x m_x h(x) = 1 for all t).
/// @param values   k eigenvalues
/// @param vectors  #V by k eigenvectors
/// @param reference  the vertex the heat starts from
/// @param t        the time, >= 0
/// @return #V values; throws ParameterError for a bad reference or t < 0
Eigen::VectorXd heat_kernel_signature(const Eigen::VectorXd& values,
                                      const Eigen::MatrixXd& vectors, Index reference,
                                      double t);

/// The (diagonal) heat kernel signature h(x) = k_t(x, x) = sum_i exp(-lambda_i t) phi_i(x)^2
/// (Sun, Ovsjanikov and Guibas 2009) over the given eigenpairs (vectors M-orthonormal).
/// With every eigenpair, sum_x m_x h(x) = sum_i exp(-lambda_i t) (the heat trace).
/// @param values   k eigenvalues
/// @param vectors  #V by k eigenvectors
/// @param t        the time, >= 0
/// @return #V values; throws ParameterError for mismatched counts or t not finite >= 0
Eigen::VectorXd diagonal_heat_kernel_signature(const Eigen::VectorXd& values,
                                               const Eigen::MatrixXd& vectors, double t);

/// The relative error of a field on the coarse mesh against a fine field carried by P,
/// in the coarse mesh's mass norm: ||g - P f||_M~ / ||P f||_M~, with ||u||_M~^2 =
/// sum_x m~_x u_x^2 (0 / 0 is 0; the denominator is at least 1e-300). `specsimp compare`'s
/// "HKS err" (g, f the heat kernel signatures from a reference vertex and the coarse
/// vertex nearest it) and SpectralEvaluation::hks_diag_err (the diagonal ones).
/// @param coarse_field #coarse values g
/// @param P            #coarse by #fine projection
/// @param fine_field   #fine values f
/// @param coarse_mass  #coarse diagonal of M~ (barycentric_mass(), unit area for the metrics)
/// Throws InputError for mismatched sizes.
double transfer_error(const Eigen::VectorXd& coarse_field, const Eigen::SparseMatrix<double>& P,
                      const Eigen::VectorXd& fine_field, const Eigen::VectorXd& coarse_mass);

/// The per-vertex error of a fine field carried by P: |g - P f| / max |f| at every coarse
/// vertex (transfer_error()'s integrand on the fine field's scale; the HTML report's HKS
/// error fields). Throws InputError for mismatched sizes.
Eigen::VectorXd transfer_error_field(const Eigen::VectorXd& coarse_field,
                                     const Eigen::SparseMatrix<double>& P,
                                     const Eigen::VectorXd& fine_field);

/// The distance of every coarse vertex from the fine point P puts it on:
/// |v~_i - (P V)_i| / sqrt(area of fine), the unit-area fine mesh's scale (0 for P's own
/// vertices, the closest-point P's distances to the surface). Throws InputError for a P
/// of another shape.
Eigen::VectorXd projection_distances(const Mesh& fine, const Mesh& coarse,
                                     const Eigen::SparseMatrix<double>& P);

/// Unit-area copy of a mesh (surface area 1, so tr(M) = 1).
Mesh unit_area_copy(const Mesh& mesh);

}  // namespace specsimp
