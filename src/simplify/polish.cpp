// SPDX-License-Identifier: GPL-3.0-or-later
// The spectral polish (polish.h). The derivatives, per triangle of area A with corners
// x_a, x_b, x_c and e_a = x_c - x_b, e_b = x_a - x_c, e_c = x_b - x_a:
//   u^T L v over the triangle = (g_u . g_v) / 4A,  g_u = sum_corners u_corner e_corner,
//   u^T M v (barycentric)     = (A / 3) sum_corners u_corner v_corner,
//   dA/dx_a = (x_b - x_c) x n / 2 (and cyclically), dg_u/dx_a = (u_b - u_c) I.
// A simple eigenpair (lambda_i, u_i) of L u = lambda M u moves by
//   d lambda_i = u_i^T (dL - lambda_i dM) u_i,
//   d u_i = sum_{j != i} u_j u_j^T (dL - lambda_i dM) u_i / (lambda_i - lambda_j)
//           - (u_i^T dM u_i / 2) u_i.
// ||C_c^T C_c - I|| depends on the first c coarse eigenvectors only through the subspace
// they span and M~, so the pairs inside the first c enter through dM alone; the pairs
// across the cut (j >= c) carry 1 / (lambda_i - lambda_j). A closest point moves on its
// input triangle: the sampled eigenfunctions change by their gradient there.
#include "polish.h"

#include "eigen/early_eigenpairs.h"
#include "move_limits.h"

#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/input_surface.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "progress.h"

namespace specsimp::detail {
namespace polish_terms {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// The first block of eigenvalues the weights treat apart (L_evd's 15, `eval --k-levd`).
constexpr int kHeadEigenvalues = 15;
/// The weight of the eigenvalues past the first 15 (as one block) against the first
/// 15's: with equal weights the functional map's gain is paid for by the higher
/// eigenvalues (bench/results/polish.md, "The tail's weight", measures 1, 3 and 6).
constexpr double kTailWeight = 6.0;

/// One triangle's terms at positions X: its shape (area, normal) and
struct Triangle : FaceShape {
  std::array<Vector3d, 3> edge;    ///< opposite each corner
  std::array<Vector3d, 3> d_area;  ///< dA / d corner
};

Triangle triangle(const MatrixX3d& X, const MatrixX3i& F, Index t) {
  Triangle tr;
  static_cast<FaceShape&>(tr) = face_shape(X, F, t);
  const Vector3d a = X.row(F(t, 0)).transpose(), b = X.row(F(t, 1)).transpose(),
                 c = X.row(F(t, 2)).transpose();
  tr.edge = {c - b, a - c, b - a};
  tr.d_area = {0.5 * (b - c).cross(tr.normal), 0.5 * (c - a).cross(tr.normal),
               0.5 * (a - b).cross(tr.normal)};
  return tr;
}

/// The gradient of every column of `values` (one value per vertex) on face t of a mesh
/// (3 by #columns): sum_corners value (n x e_corner) / 2A.
MatrixXd face_gradient(const Triangle& tr, const MatrixX3i& F, Index t, const MatrixXd& values) {
  MatrixXd g = MatrixXd::Zero(3, values.cols());
  if (!(tr.area > 0)) return g;
  for (int c = 0; c < 3; ++c) {
    const Vector3d across = tr.normal.cross(tr.edge[c]) / (2.0 * tr.area);
    for (int r = 0; r < 3; ++r) g.row(r) += across[r] * values.row(F(t, c));
  }
  return g;
}

}  // namespace polish_terms

using namespace polish_terms;

struct PolishObjective::Impl {
  MatrixX3i faces;          ///< the output's
  const Mesh* input = nullptr;
  InputSurface surface;
  MatrixXd phi;             ///< input eigenvectors, unit area, up to the largest cut
  VectorXd mu;              ///< their eigenvalues
  int k = 0, zeros = 0;
  std::vector<int> cuts;
  VectorXd weight;          ///< of each eigenvalue's squared relative error (k)

  Impl(const Mesh& in, int threads)
      : input(&in), surface(in), arena(threads > 0 ? threads : tbb::task_arena::automatic) {}

  /// d/dX of scale x sum_columns a^T L b (stiffness) or a^T M b (mass), added to g.
  void add_bilinear(const std::vector<Triangle>& tris, const MatrixXd& a, const MatrixXd& b,
                    double scale, bool stiffness, MatrixX3d& g) const {
    const Index m = a.cols();
    MatrixXd ga(3, m), gb(3, m);
    for (Index t = 0; t < faces.rows(); ++t) {
      const Triangle& tr = tris[static_cast<size_t>(t)];
      if (!(tr.area > 0)) continue;
      const int i0 = faces(t, 0), i1 = faces(t, 1), i2 = faces(t, 2);
      if (!stiffness) {
        const double q =
            (a.row(i0).dot(b.row(i0)) + a.row(i1).dot(b.row(i1)) + a.row(i2).dot(b.row(i2))) / 3.0;
        for (int c = 0; c < 3; ++c) g.row(faces(t, c)) += scale * q * tr.d_area[c].transpose();
        continue;
      }
      ga.noalias() = tr.edge[0] * a.row(i0) + tr.edge[1] * a.row(i1) + tr.edge[2] * a.row(i2);
      gb.noalias() = tr.edge[0] * b.row(i0) + tr.edge[1] * b.row(i1) + tr.edge[2] * b.row(i2);
      const double dot = (ga.array() * gb.array()).sum();
      const std::array<int, 3> id = {i0, i1, i2};
      for (int c = 0; c < 3; ++c) {
        const int n1 = id[(c + 1) % 3], n2 = id[(c + 2) % 3];
        const Vector3d d = (gb * (a.row(n1) - a.row(n2)).transpose() +
                            ga * (b.row(n1) - b.row(n2)).transpose()) /
                               (4.0 * tr.area) -
                           dot / (4.0 * tr.area * tr.area) * tr.d_area[c];
        g.row(id[c]) += scale * d.transpose();
      }
    }
  }

  /// What value() computes of positions X before the objective: the closest points, the
  /// input eigenvectors sampled there, the output's mass, Laplacian and first `pairs`
  /// eigenpairs. The last one is kept: the polish asks for the gradient where it has just
  /// taken the value.
  struct Solved {
    MatrixX3d X;
    MatrixXd Y;
    std::vector<Index> face_of;
    VectorXd mass;
    Eigen::SparseMatrix<double> L;
    EigenPairs eig;
  };
  mutable Solved last;
  int pairs = 0;  ///< the output's eigenpairs solved: the largest cut and a margin past it
  mutable tbb::task_arena arena;

  template <class Body>
  void parallel(Index n, Index grain, const Body& body) const {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<Index>(0, n, std::max<Index>(1, grain)),
                        [&](const tbb::blocked_range<Index>& r) { body(r.begin(), r.end()); },
                        tbb::simple_partitioner());
    });
  }

  const Solved& solve(const MatrixX3d& X) const {
    if (last.X.rows() == X.rows() && last.X == X) return last;
    const Index n = X.rows();
    last.X = X;
    last.Y.resize(n, cuts.back());
    last.face_of.assign(static_cast<size_t>(n), -1);
    parallel(n, 64, [&](Index begin, Index end) {
      for (Index i = begin; i < end; ++i) {
        const SurfacePoint p = surface.closest(X.row(i).transpose());
        last.Y.row(i).setZero();
        for (int c = 0; c < p.count; ++c) last.Y.row(i) += p.weight[c] * phi.row(p.vertex[c]);
        last.face_of[static_cast<size_t>(i)] = p.face;
      }
    });
    Mesh coarse;
    coarse.V = X;
    coarse.F = faces;
    last.mass = barycentric_mass(coarse);
    last.L = cotan_laplacian(coarse);
    last.eig = generalized_eigs(last.L, last.mass, pairs);
    return last;
  }

  /// Z_i += sum_{j >= pairs} u_j u_j^T h_i / (w_i - w_j) for the columns h_i of H (the
  /// eigenvectors past the solved ones): x_i with (L - w_i M) x_i = -(h_i - M U U^T h_i)
  /// and x_i M-orthogonal to U, one sparse factorization per column (LDL^T, which does not
  /// pivot; LU when its residual shows a bad pivot). Columns whose eigenvalue is a zero
  /// one are left: their eigenvector is constant on components, where dL and w_i dM
  /// vanish, so Z_i does not enter the gradient.
  void add_resolvent(const Solved& s, const MatrixXd& H, MatrixXd& Z) const {
    using SpMat = Eigen::SparseMatrix<double>;
    const VectorXd& w = s.eig.values;
    const MatrixXd& U = s.eig.vectors;
    const Index zeros = leading_zero_count(w);  // eval's count (metrics.h)
    const Index columns = H.cols();
    const Index chunks = std::min<Index>(columns, std::max(1, arena.max_concurrency()));
    parallel(chunks, 1, [&](Index chunk_begin, Index chunk_end) {
      for (Index chunk = chunk_begin; chunk < chunk_end; ++chunk) {
        SpMat K = s.L;
        std::vector<double*> diagonal(static_cast<size_t>(K.outerSize()), nullptr);
        for (Index v = 0; v < K.outerSize(); ++v)
          for (SpMat::InnerIterator it(K, v); it; ++it)
            if (it.row() == v) diagonal[static_cast<size_t>(v)] = &it.valueRef();
        const VectorXd L_diagonal = s.L.diagonal();
        Eigen::SimplicialLDLT<SpMat> ldlt;
        ldlt.analyzePattern(K);
        for (Index i = chunk * columns / chunks; i < (chunk + 1) * columns / chunks; ++i) {
          if (i < zeros) continue;
          for (Index v = 0; v < K.outerSize(); ++v)
            if (diagonal[static_cast<size_t>(v)])
              *diagonal[static_cast<size_t>(v)] = L_diagonal[v] - w[i] * s.mass[v];
          const VectorXd h = H.col(i);
          const VectorXd r = h - s.mass.cwiseProduct(U * (U.transpose() * h));
          ldlt.factorize(K);
          VectorXd x;
          if (ldlt.info() == Eigen::Success) x = ldlt.solve(-r);
          if (!(x.size() == r.size() && x.allFinite() &&
                (K * x + r).norm() <= 1e-8 * r.norm())) {
            Eigen::SparseLU<SpMat> lu(K);
            if (lu.info() != Eigen::Success) continue;  // the solved pairs only
            x = lu.solve(-r);
          }
          x -= U * (U.transpose() * s.mass.cwiseProduct(x));
          if (x.allFinite()) Z.col(i) += x;
        }
      }
    });
  }

  double value(const MatrixX3d& X, MatrixX3d* gradient, VectorXd* relative_errors) const {
    const Index n = X.rows();
    const Solved& solved = solve(X);
    const MatrixXd& Y = solved.Y;
    const std::vector<Index>& face_of = solved.face_of;
    const VectorXd& mass = solved.mass;
    const VectorXd& w = solved.eig.values;
    const MatrixXd& U = solved.eig.vectors;
    std::vector<Triangle> tris(static_cast<size_t>(faces.rows()));
    double area = 0.0;
    for (Index t = 0; t < faces.rows(); ++t) {
      tris[static_cast<size_t>(t)] = triangle(X, faces, t);
      area += tris[static_cast<size_t>(t)].area;
    }
    MatrixX3d d_area;
    if (gradient) {
      gradient->setZero(n, 3);
      d_area.setZero(n, 3);
      for (Index t = 0; t < faces.rows(); ++t)
        for (int c = 0; c < 3; ++c)
          d_area.row(faces(t, c)) += tris[static_cast<size_t>(t)].d_area[c].transpose();
    }
    // The closest points' moves: dY_i = (grad Y on its input face) dx_i, the gradients of
    // all the sampled eigenfunctions once (each cut takes its first columns).
    std::vector<MatrixXd> dY;
    if (gradient) {
      dY.resize(static_cast<size_t>(n));
      parallel(n, 256, [&](Index begin, Index end) {
        for (Index i = begin; i < end; ++i) {
          const Index f = face_of[static_cast<size_t>(i)];
          dY[static_cast<size_t>(i)] =
              face_gradient(triangle(input->V, input->F, f), input->F, f, phi);
        }
      });
    }
    double J = 0.0;
    const double root_area = std::sqrt(area);
    // The eigenvectors' terms of every cut, summed per eigenvector (the cuts share their
    // first columns): Z the moves across the cut, `inside` those within it (through dM).
    const int widest = cuts.back();
    const Index m = U.cols();
    MatrixXd Z, inside, H_all;
    if (gradient) {
      Z.setZero(n, widest);
      inside.setZero(n, widest);
      H_all.setZero(n, widest);
    }
    for (const int c : cuts) {
      // C = U_c^T M~ Y_c at unit area: the eigenvectors scale by sqrt(area), M~ by 1/area.
      const auto Uc = U.leftCols(c);
      const MatrixXd MY = mass.asDiagonal() * Y.leftCols(c);
      const MatrixXd C0 = Uc.transpose() * MY;
      const MatrixXd C = C0 / root_area;
      const MatrixXd S = C.transpose() * C - MatrixXd::Identity(c, c);
      J += S.squaredNorm();
      if (!gradient) continue;
      MatrixX3d& g = *gradient;
      const MatrixXd W = 4.0 * C * S / root_area;  // dJ = <W, dC0> - <W, C0> dA / 2A
      g += (-0.5 * (W.array() * C0.array()).sum() / area) * d_area;
      const MatrixXd UW = Uc * W;
      const MatrixXd R = mass.asDiagonal() * UW;  // dJ/dY
      parallel(n, 256, [&](Index begin, Index end) {
        for (Index i = begin; i < end; ++i)
          g.row(i) += (dY[static_cast<size_t>(i)].leftCols(c) * R.row(i).transpose()).transpose();
      });
      // The mass: dm_i weighs (U_c W)_i . Y_i.
      const VectorXd cm = (UW.array() * Y.leftCols(c).array()).rowwise().sum();
      for (Index t = 0; t < faces.rows(); ++t) {
        const double q = (cm[faces(t, 0)] + cm[faces(t, 1)] + cm[faces(t, 2)]) / 3.0;
        for (int k3 = 0; k3 < 3; ++k3)
          g.row(faces(t, k3)) += q * tris[static_cast<size_t>(t)].d_area[k3].transpose();
      }
      // The eigenvectors: the solved ones past the cut explicitly, the rest through the
      // resolvent below (of all cuts at once).
      const MatrixXd H = MY * W.transpose();
      const MatrixXd G = U.transpose() * H;  // row j, column i: u_j^T h_i
      MatrixXd across = G.bottomRows(m - c);
      for (Index j = 0; j < across.rows(); ++j)
        for (Index i = 0; i < c; ++i) {
          const double gap = w[i] - w[c + j];
          across(j, i) = std::abs(gap) > 1e-12 * std::abs(w[c + j]) ? across(j, i) / gap : 0.0;
        }
      Z.leftCols(c) += U.rightCols(m - c) * across;
      inside.leftCols(c) += Uc * G.topRows(c);
      H_all.leftCols(c) += H;
    }
    if (gradient) {
      add_resolvent(solved, H_all, Z);
      const auto Uw = U.leftCols(widest);
      add_bilinear(tris, Z, Uw, 1.0, true, *gradient);
      add_bilinear(tris, Z * w.head(widest).asDiagonal(), Uw, -1.0, false, *gradient);
      add_bilinear(tris, inside, Uw, -0.5, false, *gradient);
    }
    // The eigenvalues at unit area, the input's zero ones left out.
    VectorXd r = VectorXd::Zero(k);
    for (int i = zeros; i < k; ++i) r[i] = (w[i] * area - mu[i]) / mu[i];
    if (relative_errors) *relative_errors = r;
    if (weight.size() == k) {
      J += (weight.array() * r.array().square()).sum();
      if (gradient) {
        // d lambda_i = area d w_i + w_i d area.
        VectorXd coef = VectorXd::Zero(k);
        for (int i = zeros; i < k; ++i) coef[i] = 2.0 * weight[i] * r[i] / mu[i];
        const MatrixXd Uk = U.leftCols(k);
        const MatrixXd a = Uk * coef.asDiagonal();
        add_bilinear(tris, a, Uk, area, true, *gradient);
        add_bilinear(tris, a * w.head(k).asDiagonal(), Uk, -area, false, *gradient);
        *gradient += coef.dot(w.head(k)) * d_area;
      }
    }
    return J;
  }
};

std::vector<int> polish_cuts(int k, Index output_vertices, Index input_vertices) {
  const int n = static_cast<int>(output_vertices);
  const int kk = std::max(1, std::min(k, n / 2));
  // Cuts around k, 5 % apart (at least one eigenvector).
  const int step = std::max(1, kk / 20);
  std::vector<int> cuts;
  for (int c : {kk - 2 * step, kk - step, kk, kk + step})
    if (c >= 1 && c <= n - 1 && c < input_vertices - 1) cuts.push_back(c);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return cuts;
}

int resolve_polish_steps(const SimplifyOptions& options, Index input_vertices, Index target) {
  if (options.polish.steps) return *options.polish.steps;
  const bool strong = options.method == SimplifyMethod::Fast && target <= kAutoPolishMaxTarget &&
                      static_cast<double>(target) <=
                          kAutoPolishMaxTargetShare * static_cast<double>(input_vertices) &&
                      input_vertices <= kAutoPolishMaxInputVertices;
  return strong ? kAutoPolishSteps : 0;
}

int polish_input_pairs(int k, Index output_vertices, Index input_vertices) {
  const std::vector<int> cuts = polish_cuts(k, output_vertices, input_vertices);
  return cuts.empty() ? 0 : cuts.back();
}

PolishObjective::PolishObjective(const Mesh& input, const Mesh& output, int k, int threads,
                                 const EigenPairs* input_pairs)
    : impl_(std::make_unique<Impl>(input, threads)) {
  Impl& p = *impl_;
  p.faces = output.F;
  const int n = output.num_vertices();
  p.cuts = polish_cuts(k, n, input.num_vertices());
  if (p.cuts.empty()) throw ParameterError("polish: the output is too small to match eigenvectors");
  p.k = std::min(std::max(1, std::min(k, n / 2)), p.cuts.back());
  const int step = std::max(1, p.k / 20);
  p.pairs = std::min(n - 1, p.cuts.back() + step);
  const int count = p.cuts.back();
  EarlyEigenpairs own(input, count, false);  // solved here when not given
  if (!(input_pairs && input_pairs->values.size() >= count &&
        input_pairs->vectors.cols() >= count)) {
    own.solve_now(nullptr);
    input_pairs = own.pairs();
  }
  p.phi = input_pairs->vectors.leftCols(count);
  p.mu = input_pairs->values.head(count);
  p.zeros = std::min(p.k, leading_zero_count(p.mu));  // eval's count (metrics.h)
  // The weights: each block's squared errors relative to its mean at the start.
  VectorXd r0;
  p.value(output.V, nullptr, &r0);
  p.weight = VectorXd::Zero(p.k);
  const int head_end = std::min(p.k, std::max(p.zeros, kHeadEigenvalues));
  for (auto [begin, end] : {std::pair<int, int>{p.zeros, head_end}, {head_end, p.k}}) {
    if (end <= begin) continue;
    const double mean = r0.segment(begin, end - begin).squaredNorm() / (end - begin);
    const double block = begin == p.zeros ? 1.0 : kTailWeight;
    p.weight.segment(begin, end - begin)
        .setConstant(block / (std::max(mean, 1e-24) * (end - begin)));
  }
}

PolishObjective::~PolishObjective() = default;

const std::vector<int>& PolishObjective::cuts() const { return impl_->cuts; }

double PolishObjective::value(const MatrixX3d& X, MatrixX3d* gradient) const {
  return impl_->value(X, gradient, nullptr);
}

namespace {

/// Mean length of the edges at each vertex.
VectorXd mean_edge_lengths(const Mesh& mesh) {
  VectorXd total = VectorXd::Zero(mesh.num_vertices()), count = total;
  for (Index t = 0; t < mesh.F.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(t, c), b = mesh.F(t, (c + 1) % 3);
      const double l = (mesh.V.row(a) - mesh.V.row(b)).norm();
      total[a] += l;
      total[b] += l;
      count[a] += 1;
      count[b] += 1;
    }
  return total.cwiseQuotient(count.cwiseMax(1.0));
}

/// Every face of X holds against its start (face_holds).
bool faces_hold(const MatrixX3d& X, const MatrixX3i& F, const std::vector<FaceShape>& start) {
  for (Index t = 0; t < F.rows(); ++t)
    if (!face_holds(start[static_cast<size_t>(t)], face_shape(X, F, t))) return false;
  return true;
}

}  // namespace

int polish(const Mesh& input, Mesh& output, int steps, const PolishOptions& options,
           const std::vector<Index>& fixed, int threads, const EigenPairs* input_pairs,
           ProgressReporter& reporter) {
  if (steps <= 0) return 0;
  const Index n = output.num_vertices();
  const VectorXd mass = barycentric_mass(output);
  if (!(mass.minCoeff() > 0)) return 0;  // a vertex without area: no eigenproblem to move
  const PolishObjective objective(input, output, options.k, threads, input_pairs);
  const MatrixX3d X0 = output.V;
  std::vector<FaceShape> start(static_cast<size_t>(output.F.rows()));
  for (Index t = 0; t < output.F.rows(); ++t)
    start[static_cast<size_t>(t)] = face_shape(X0, output.F, t);
  const VectorXd limit = options.max_move * mean_edge_lengths(output);
  std::vector<bool> is_fixed(static_cast<size_t>(n), false);
  for (Index v : fixed) is_fixed[static_cast<size_t>(v)] = true;
  MatrixX3d X = X0, g;
  double J = objective.value(X, &g);
  double step = -1.0;
  int taken = 0;
  for (int s = 0; s < steps; ++s) {
    for (Index v = 0; v < n; ++v)
      if (is_fixed[static_cast<size_t>(v)]) g.row(v).setZero();
    const double largest = g.cwiseAbs().maxCoeff();
    if (!(largest > 0) || !std::isfinite(largest)) break;
    // The first step moves the steepest vertex by 2 % of the mean edge.
    if (step < 0) step = 0.02 * limit.mean() / std::max(options.max_move, 1e-12) / largest;
    bool accepted = false;
    MatrixX3d trial;
    while (!accepted && step * largest > 1e-9 * limit.mean()) {
      trial = X - step * g;
      for (Index v = 0; v < n; ++v) {  // back into each vertex's ball
        const Eigen::RowVector3d d = trial.row(v) - X0.row(v);
        const double len = d.norm();
        if (len > limit[v]) trial.row(v) = X0.row(v) + d * (limit[v] / len);
      }
      accepted = faces_hold(trial, output.F, start) && objective.value(trial) < J;
      if (!accepted) step *= 0.5;
    }
    if (!accepted) break;
    X = trial;
    J = objective.value(X, &g);
    step *= 1.5;
    ++taken;
    if (!reporter.report_if_due(SimplifyPhase::Finishing, n)) reporter.throw_if_cancelled();
  }
  output.V = X;
  return taken;
}

}  // namespace specsimp::detail
