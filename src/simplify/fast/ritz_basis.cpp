// The fast engine's tracked eigenbasis (ritz_basis.h).
#include "ritz_basis.h"

#include <specsimp/errors.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace specsimp::detail {

void RitzBasis::clear(Eigen::Index slots) {
  phi_ = RowMatrix::Zero(slots, 0);
  Y_.resize(0, 0);
  basis_changed();
  lambda_.resize(0);
  clusters_.clear();
}

void RitzBasis::reset(const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors,
                      const std::vector<int>& local) {
  const Eigen::Index k = values.size();
  lambda_ = values;
  update_clusters();
  phi_ = RowMatrix::Zero(static_cast<Eigen::Index>(local.size()), k);
  for (size_t i = 0; i < local.size(); ++i)
    if (local[i] >= 0) phi_.row(static_cast<Eigen::Index>(i)) = vectors.row(local[i]);
  Y_ = Eigen::MatrixXd::Identity(k, k);
  since_flush_ = 0;
  basis_changed();
  flush_every_ = std::max<int>(
      kMinFlushInterval, static_cast<int>(local.size()) / std::max<int>(1, static_cast<int>(k)));
}

Eigen::Ref<const Eigen::RowVectorXd> RitzBasis::ritz(int s) const {
  if (cache_stamp_[s] != epoch_) {
    SPECSIMP_ASSERT(!read_only_, "Ritz row not cached before a parallel estimate");
    cache_.row(s).noalias() = phi_.row(s) * Y_;
    cache_stamp_[s] = epoch_;
  }
  return cache_.row(s);
}

void RitzBasis::warm_cache() const {
  for (Eigen::Index i = 0; i < phi_.rows(); ++i) ritz(static_cast<int>(i));
}

void RitzBasis::basis_changed() {
  ++epoch_;
  if (cache_.rows() != phi_.rows() || cache_.cols() != phi_.cols()) {
    cache_.resize(phi_.rows(), phi_.cols());
    cache_stamp_.assign(static_cast<size_t>(phi_.rows()), epoch_ - 1);
  }
}

void RitzBasis::flush() {
  phi_ = (phi_ * Y_).eval();
  Y_ = Eigen::MatrixXd::Identity(Y_.rows(), Y_.cols());
  since_flush_ = 0;
  basis_changed();
}

void RitzBasis::update_clusters() {
  clusters_.clear();
  const Eigen::Index k = lambda_.size();
  for (Eigen::Index i = 0; i < k;) {
    Eigen::Index j = i;
    while (j + 1 < k && std::abs(lambda_[j + 1] - lambda_[j]) <=
                            kClusterGap * std::max(std::abs(lambda_[j + 1]),
                                                   kClusterGapFloor * std::abs(lambda_[k - 1])))
      ++j;
    if (j > i) clusters_.emplace_back(static_cast<int>(i), static_cast<int>(j - i + 1));
    i = j + 1;
  }
}

void RitzBasis::merge_rows(int su, int sv, double alpha) {
  phi_.row(su) = (1.0 - alpha) * phi_.row(su) + alpha * phi_.row(sv);
  phi_.row(sv).setZero();
  basis_changed();
}

bool RitzBasis::solve_rayleigh_ritz(const Eigen::MatrixXd& Af, const Eigen::MatrixXd& Bf,
                                    Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const {
  const Eigen::Index k = lambda_.size();
  const Eigen::MatrixXd A = 0.5 * (Af + Af.transpose()), B = 0.5 * (Bf + Bf.transpose());
  if (solve_near_diagonal(A, B, values, vectors)) return true;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(A, B);
  if (rr.info() != Eigen::Success || !rr.eigenvalues().allFinite()) return false;
  values = rr.eigenvalues().head(k);
  vectors = rr.eigenvectors();
  return true;
}

namespace {

/// T (2 x 2) with T^T A2 T = diag(mu0 <= mu1) and T^T B2 T = I for the pencil of rows
/// and columns (p, q): B2 = L L^T, the symmetric C = L^-1 A2 L^-T diagonalised by one
/// Jacobi rotation R, T = L^-T R. False when B2 is not positive definite.
bool pair_transform(double a, double c, double d, double e, double f, double h, Eigen::Matrix2d& T,
                    double& mu0, double& mu1) {
  if (!(e > 0.0)) return false;
  const double l11 = std::sqrt(e), l21 = f / l11, s = h - l21 * l21;
  if (!(s > 0.0)) return false;
  const double l22 = std::sqrt(s);
  Eigen::Matrix2d Linv;
  Linv << 1.0 / l11, 0.0, -l21 / (l11 * l22), 1.0 / l22;
  Eigen::Matrix2d A2;
  A2 << a, c, c, d;
  const Eigen::Matrix2d C = Linv * A2 * Linv.transpose();
  const double theta = 0.5 * std::atan2(2.0 * C(0, 1), C(1, 1) - C(0, 0));
  const double cs = std::cos(theta), sn = std::sin(theta);
  Eigen::Matrix2d R;
  R << cs, sn, -sn, cs;
  double m0 = cs * cs * C(0, 0) - 2.0 * cs * sn * C(0, 1) + sn * sn * C(1, 1);
  double m1 = sn * sn * C(0, 0) + 2.0 * cs * sn * C(0, 1) + cs * cs * C(1, 1);
  if (m0 > m1) {  // the smaller eigenvalue to p
    std::swap(m0, m1);
    R.col(0).swap(R.col(1));
  }
  T = Linv.transpose() * R;
  mu0 = m0;
  mu1 = m1;
  return std::isfinite(mu0) && std::isfinite(mu1) && T.allFinite();
}

/// M <- E^T M E for E the identity with T at rows and columns (p, q).
void transform_pair(Eigen::MatrixXd& M, Eigen::Index p, Eigen::Index q, const Eigen::Matrix2d& T) {
  const double t00 = T(0, 0), t01 = T(0, 1), t10 = T(1, 0), t11 = T(1, 1);
  double* mp = M.col(p).data();
  double* mq = M.col(q).data();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    const double a = mp[i], b = mq[i];
    mp[i] = t00 * a + t10 * b;
    mq[i] = t01 * a + t11 * b;
  }
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    const double a = M(p, j), b = M(q, j);
    M(p, j) = t00 * a + t10 * b;
    M(q, j) = t01 * a + t11 * b;
  }
}

/// The first-order rotation num / den; 0 without a coupling (num 0), also where the two
/// eigenvalues are equal (den 0).
double rotation(double num, double den) { return num == 0.0 ? 0.0 : num / den; }

}  // namespace

bool RitzBasis::solve_near_diagonal(const Eigen::MatrixXd& A_in, const Eigen::MatrixXd& B_in,
                                    Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const {
  const Eigen::Index k = lambda_.size();
  // Basis vectors i, j are coupled when the first-order rotation z_ij is large.
  vectors.resize(k, k);
  values.resize(k);
  bool coupled = false;
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) {
      if (i == j) continue;
      const double z = (A_in(i, j) - lambda_[j] * B_in(i, j)) / (lambda_[j] - lambda_[i]);
      vectors(i, j) = z;
      if (!(std::abs(z) <= kFirstOrderRotation)) coupled = true;
    }
  // Coupled pairs: Jacobi sweeps, each coupled pair's 2 x 2 pencil solved exactly and the
  // whole problem transformed by it, until no rotation is above kFirstOrderRotation and
  // none of a pair solved once is above kJacobiRotation (the couplings a transform leaves
  // elsewhere are second order: two or three sweeps); then first-order theory in the
  // transformed problem, vectors = E_1 ... E_m Y'.
  const Eigen::MatrixXd* A = &A_in;
  const Eigen::MatrixXd* B = &B_in;
  ell_ = lambda_;
  pairs_.clear();
  if (coupled) {
    rotated_A_ = A_in;
    rotated_B_ = B_in;
    solved_.assign(static_cast<size_t>(k * k), 0);
    bool rotated = true;
    for (int sweep = 0; rotated; ++sweep) {
      if (sweep == kMaxJacobiSweeps) return false;
      rotated = false;
      for (Eigen::Index p = 0; p < k; ++p)
        for (Eigen::Index q = p + 1; q < k; ++q) {
          const double zq =
              rotation(rotated_A_(p, q) - ell_[q] * rotated_B_(p, q), ell_[q] - ell_[p]);
          const double zp =
              rotation(rotated_A_(q, p) - ell_[p] * rotated_B_(q, p), ell_[p] - ell_[q]);
          char& solved = solved_[static_cast<size_t>(p * k + q)];
          const double bound = solved ? kJacobiRotation : kFirstOrderRotation;
          if (std::abs(zq) <= bound && std::abs(zp) <= bound) continue;
          Eigen::Matrix2d T;
          if (!pair_transform(rotated_A_(p, p), rotated_A_(p, q), rotated_A_(q, q),
                              rotated_B_(p, p), rotated_B_(p, q), rotated_B_(q, q), T, ell_[p],
                              ell_[q]))
            return false;
          transform_pair(rotated_A_, p, q, T);
          transform_pair(rotated_B_, p, q, T);
          pairs_.push_back({p, q, T});
          solved = 1;
          rotated = true;
        }
    }
    A = &rotated_A_;
    B = &rotated_B_;
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    const double lj = ell_[j];
    if (coupled) {  // the rotations again, in the transformed problem
      for (Eigen::Index i = 0; i < k; ++i) {
        if (i == j) continue;
        const double z = rotation((*A)(i, j) - lj * (*B)(i, j), lj - ell_[i]);
        if (!(std::abs(z) <= kFirstOrderRotation)) return false;
        vectors(i, j) = z;
      }
    }
    vectors(j, j) = 1.0 - 0.5 * ((*B)(j, j) - 1.0);
    values[j] = (*A)(j, j) - lj * ((*B)(j, j) - 1.0);
  }
  for (auto it = pairs_.rbegin(); it != pairs_.rend(); ++it) {
    const Eigen::Matrix2d& T = it->T;
    for (Eigen::Index j = 0; j < k; ++j) {
      const double a = vectors(it->p, j), b = vectors(it->q, j);
      vectors(it->p, j) = T(0, 0) * a + T(0, 1) * b;
      vectors(it->q, j) = T(1, 0) * a + T(1, 1) * b;
    }
  }
  return std::is_sorted(values.data(), values.data() + k) && values.allFinite() &&
         vectors.allFinite();
}

void RitzBasis::rotate(const Eigen::VectorXd& values, const Eigen::MatrixXd& Yc,
                       const Eigen::MatrixXd& W, const std::vector<int>& hat_slots) {
  const Eigen::Index k = lambda_.size();
  const Eigen::Index m = W.rows();
  lambda_ = values;
  update_clusters();
  // The true basis is phi_ * Y_: new basis = [phi_ Y_, E] Yrr, Yrr = [Yc; -W Yc].
  Eigen::MatrixXd Yrr(k + m, k);
  Yrr.topRows(k) = Yc;
  if (m > 0) Yrr.bottomRows(m) = -W * Yc;
  Y_ = (Y_ * Yrr.topRows(k)).eval();
  if (m > 0) {
    // Rows X = Yrr_bottom Y^-1, from Y^T X^T = Yrr_bottom^T (m solves, not an inverse).
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Y_.transpose());
    const Eigen::MatrixXd Xt = lu.solve(Yrr.bottomRows(m).transpose());
    for (Eigen::Index i = 0; i < m; ++i) phi_.row(hat_slots[i]) += Xt.col(i).transpose();
  }
  basis_changed();
  if (++since_flush_ >= flush_every_ || !Y_.allFinite()) flush();
}

}  // namespace specsimp::detail
