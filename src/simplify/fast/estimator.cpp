// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's estimators (estimator.h).
#include "estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace specsimp::detail {

Index StarEstimator::changed_end(Index u, Index v, double alpha) const {
  if (alpha == 0.0 && high_valence(mesh_, u) && !high_valence(mesh_, v)) return v;
  if (alpha == 1.0 && high_valence(mesh_, v) && !high_valence(mesh_, u)) return u;
  return -1;
}

void StarEstimator::star_faces(Index u, Index v, std::vector<Index>& out, Index only) const {
  out.clear();
  for (Index f : mesh_.star(only >= 0 ? only : u))
    if (mesh_.face_alive(f) && view_.inside_face(f)) out.push_back(f);
  if (only >= 0) return;
  for (Index f : mesh_.star(v)) {
    if (!mesh_.face_alive(f) || !view_.inside_face(f)) continue;
    const auto& t = mesh_.face(f);
    if (t[0] != u && t[1] != u && t[2] != u) out.push_back(f);
  }
}

void StarEstimator::add_terms(const Scratch& sc, Eigen::Index start, Eigen::Index len,
                              Eigen::MatrixXd& A, Eigen::MatrixXd& B, Terms terms) {
  using Segment = Eigen::Map<const Eigen::VectorXd>;
  auto row = [&](const double* r) { return Segment(r + start, len); };
  Eigen::VectorXd d(len);
  auto edge = [&](double w, const double* ra, const double* rb) {
    if (w == 0.0 || terms == Terms::Mass) return;
    d = row(ra) - row(rb);
    A.noalias() += w * d * d.transpose();
  };
  auto vertex = [&](double m, const double* r) {
    if (m == 0.0 || terms == Terms::Stiffness) return;
    B.noalias() += m * row(r) * row(r).transpose();
  };
  const double* ru = sc.rows[0];
  const double* rv = sc.rows[1];
  const double* rm = sc.merged.data();
  const size_t n = sc.verts.size();
  edge(-sc.spoke_u0[1], ru, rv);
  for (size_t c = 2; c < n; ++c) {
    edge(-sc.spoke_u0[c], ru, sc.rows[c]);
    edge(-sc.spoke_v0[c], rv, sc.rows[c]);
    edge(sc.spoke1[c], rm, sc.rows[c]);
    vertex(sc.mass1[c] - sc.mass0[c], sc.rows[c]);
  }
  for (size_t e = 0; e < sc.rim.size(); ++e)
    edge(sc.rim_w1[e] - sc.rim_w0[e], sc.rows[sc.rim[e].first], sc.rows[sc.rim[e].second]);
  vertex(-sc.mass0[0], ru);
  vertex(-sc.mass0[1], rv);
  vertex(sc.mass1[0], rm);
}

void StarEstimator::prepare_star(Index u, Index v, Scratch& sc, bool diagonal, Index only) const {
  const Eigen::Index k = basis_.k();
  star_faces(u, v, sc.faces, only);
  sc.partial = only >= 0;
  sc.star.clear();
  sc.verts.assign({u, v});
  sc.rim.clear();
  sc.rim_next.clear();
  sc.star_id.clear(view_.slots());
  sc.star_id.set(view_.slot(u), 0);
  sc.star_id.set(view_.slot(v), 1);
  auto local = [&](Index w) {
    const int s = view_.slot(w), id = sc.star_id.find(s);
    if (id >= 0) return id;
    sc.star_id.set(s, static_cast<int>(sc.verts.size()));
    sc.verts.push_back(w);
    sc.rim_head.push_back(-1);
    return static_cast<int>(sc.verts.size() - 1);
  };
  sc.rim_head.assign(2, -1);
  // Index of the rim edge (a, b) in sc.rim, appended when new.
  auto rim_edge = [&](int a, int b) {
    const std::pair<int, int> e(std::min(a, b), std::max(a, b));
    for (int r = sc.rim_head[e.first]; r >= 0; r = sc.rim_next[r])
      if (sc.rim[r] == e) return r;
    sc.rim.push_back(e);
    sc.rim_next.push_back(sc.rim_head[e.first]);
    sc.rim_head[e.first] = static_cast<int>(sc.rim.size() - 1);
    return static_cast<int>(sc.rim.size() - 1);
  };
  for (Index f : sc.faces) {
    Scratch::StarFace sf;
    sf.t = mesh_.face(f);
    bool has_u = false, has_v = false;
    sf.merged_corner = 0;
    for (int c = 0; c < 3; ++c) {
      sf.id[c] = local(sf.t[c]);
      if (sf.id[c] < 2) sf.merged_corner = c;
      has_u |= sf.t[c] == u;
      has_v |= sf.t[c] == v;
    }
    sf.removed = has_u && has_v;
    sf.rim = -1;
    if (!sf.removed) {
      sf.rim = rim_edge(sf.id[(sf.merged_corner + 1) % 3], sf.id[(sf.merged_corner + 2) % 3]);
    }
    sc.star.push_back(sf);
  }
  const size_t n = sc.verts.size();
  sc.rows.resize(n);
  for (size_t i = 0; i < n; ++i) sc.rows[i] = basis_.ritz(view_.slot(sc.verts[i])).data();
  sc.spoke_u0.assign(n, 0.0);
  sc.spoke_v0.assign(n, 0.0);
  sc.mass0.assign(n, 0.0);
  sc.rim_w0.assign(sc.rim.size(), 0.0);
  for (const auto& sf : sc.star) {
    Eigen::Vector3d w;
    double third;
    face_terms(mesh_.position(sf.t[0]), mesh_.position(sf.t[1]), mesh_.position(sf.t[2]), w, third);
    for (int c = 0; c < 3; ++c) {
      sc.mass0[sf.id[c]] += third;
      // the edge opposite corner c
      const int a = sf.id[(c + 1) % 3], b = sf.id[(c + 2) % 3];
      const int lo = std::min(a, b), hi = std::max(a, b);
      if (lo == 0)
        sc.spoke_u0[hi] += w[c];
      else if (lo == 1)
        sc.spoke_v0[hi] += w[c];
      else
        sc.rim_w0[sf.rim] += w[c];  // only a kept face has an edge away from u and v
    }
  }
  if (!diagonal) return;
  const ConstRow xu(sc.rows[0], k), xv(sc.rows[1], k);
  sc.dA0 = -sc.spoke_u0[1] * (xu - xv).square();
  sc.dB0 = -sc.mass0[0] * xu.square() - sc.mass0[1] * xv.square();
  if (sc.ring_sq.rows() != k || sc.ring_sq.cols() < static_cast<Eigen::Index>(n))
    sc.ring_sq.resize(
        k, std::max<Eigen::Index>(static_cast<Eigen::Index>(n), kMinScratchColumns));  // grows only
  // One pass over the k entries per ring vertex.
  double* dA0 = sc.dA0.data();
  const double* pu = sc.rows[0];
  const double* pv = sc.rows[1];
  for (size_t c = 2; c < n; ++c) {
    const double* x = sc.rows[c];
    double* x2 = &sc.ring_sq(0, static_cast<Eigen::Index>(c));
    const double wu = sc.spoke_u0[c], wv = sc.spoke_v0[c];
    for (Eigen::Index i = 0; i < k; ++i) {
      if (wu != 0.0) dA0[i] -= wu * ((pu[i] - x[i]) * (pu[i] - x[i]));
      if (wv != 0.0) dA0[i] -= wv * ((pv[i] - x[i]) * (pv[i] - x[i]));
      x2[i] = x[i] * x[i];
    }
  }
  if (sc.rim_sq.rows() != k || sc.rim_sq.cols() < static_cast<Eigen::Index>(sc.rim.size()))
    sc.rim_sq.resize(
        k, std::max<Eigen::Index>(static_cast<Eigen::Index>(sc.rim.size()), kMinScratchColumns));
  for (size_t e = 0; e < sc.rim.size(); ++e)
    sc.rim_sq.col(static_cast<Eigen::Index>(e)) =
        (ConstRow(sc.rows[sc.rim[e].first], k) - ConstRow(sc.rows[sc.rim[e].second], k)).square();
}

void StarEstimator::collapsed_star(Index u, Index v, double alpha, Scratch& sc) const {
  const Eigen::Index k = basis_.k();
  const Eigen::Vector3d p = sc.at ? *sc.at : mesh_.merged_position(u, v, alpha);
  sc.merged = (1.0 - alpha) * ConstRow(sc.rows[0], k) + alpha * ConstRow(sc.rows[1], k);
  const size_t n = sc.verts.size();
  sc.spoke1.assign(n, 0.0);
  sc.mass1.assign(n, 0.0);
  sc.rim_w1.assign(sc.rim.size(), 0.0);
  for (const auto& sf : sc.star) {
    if (sf.removed) continue;
    const int cm = sf.merged_corner, ca = (cm + 1) % 3, cb = (cm + 2) % 3;
    std::array<const Eigen::Vector3d*, 3> x;
    for (int c = 0; c < 3; ++c) x[c] = c == cm ? &p : &mesh_.position(sf.t[c]);
    Eigen::Vector3d w;
    double third;
    face_terms(*x[0], *x[1], *x[2], w, third);
    sc.spoke1[sf.id[ca]] += w[cb];  // edge (merged, a) is opposite corner b
    sc.spoke1[sf.id[cb]] += w[ca];
    sc.rim_w1[sf.rim] += w[cm];
    sc.mass1[0] += third;
    sc.mass1[sf.id[ca]] += third;
    sc.mass1[sf.id[cb]] += third;
  }
}

void StarEstimator::first_order(Index u, Index v, double alpha, Scratch& sc,
                                FirstOrder& out) const {
  const Eigen::Index k = basis_.k();
  collapsed_star(u, v, alpha, sc);
  Accumulator& acc = sc.acc;
  acc.dA = sc.dA0;
  acc.dB = sc.dB0 + sc.mass1[0] * sc.merged.square();
  // Row of L' X at the merged vertex, its diagonal entry and mass (vertex correction).
  sc.lx_u.setZero(k);
  double d_u = 0.0;
  const double m_u = sc.mass1[0];
  // One pass over the k entries per ring vertex (the spoke's terms together).
  const double* merged = sc.merged.data();
  double* dA = acc.dA.data();
  double* dB = acc.dB.data();
  double* lx = sc.lx_u.data();
  for (size_t c = 2; c < sc.verts.size(); ++c) {
    const double w = sc.spoke1[c];
    if (w != 0.0) {
      const double* x = sc.rows[c];
      for (Eigen::Index i = 0; i < k; ++i) {
        const double d = merged[i] - x[i];
        dA[i] += w * (d * d);
        lx[i] += w * d;
      }
      d_u += w;
    }
    const double dm = sc.mass1[c] - sc.mass0[c];
    if (dm != 0.0) {
      const double* x2 = &sc.ring_sq(0, static_cast<Eigen::Index>(c));
      for (Eigen::Index i = 0; i < k; ++i) dB[i] += dm * x2[i];
    }
  }
  for (size_t e = 0; e < sc.rim.size(); ++e)
    acc.dA += (sc.rim_w1[e] - sc.rim_w0[e]) * sc.rim_sq.col(static_cast<Eigen::Index>(e));
  acc.bA.resize(basis_.clusters().size());
  acc.bB.resize(basis_.clusters().size());
  for (size_t ci = 0; ci < basis_.clusters().size(); ++ci) {
    acc.bA[ci].setZero(basis_.clusters()[ci].second, basis_.clusters()[ci].second);
    acc.bB[ci].setZero(basis_.clusters()[ci].second, basis_.clusters()[ci].second);
    add_terms(sc, basis_.clusters()[ci].first, basis_.clusters()[ci].second, acc.bA[ci],
              acc.bB[ci]);
  }
  Eigen::ArrayXd& a = out.a;
  Eigen::ArrayXd& b = out.b;
  a = basis_.lambda().array() + acc.dA;
  b = 1.0 + acc.dB;
  out.rotations.resize(basis_.clusters().size());
  for (size_t ci = 0; ci < basis_.clusters().size(); ++ci) {
    // (Nearly) repeated eigenvalues: first-order theory needs the eigenvectors that
    // diagonalise the perturbation inside the cluster.
    const auto [start, len] = basis_.clusters()[ci];
    const double lc = basis_.lambda().segment(start, len).mean();
    const Eigen::MatrixXd Mc = acc.bA[ci] - lc * acc.bB[ci];
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Mc + Mc.transpose()));
    Eigen::MatrixXd& R = out.rotations[ci];
    R = es.info() == Eigen::Success ? es.eigenvectors() : Eigen::MatrixXd::Identity(len, len);
    Eigen::MatrixXd Ac = acc.bA[ci];
    Ac.diagonal() += basis_.lambda().segment(start, len);
    Eigen::MatrixXd Bc = acc.bB[ci];
    Bc.diagonal().array() += 1.0;
    a.segment(start, len) = (R.transpose() * Ac * R).diagonal().array();
    b.segment(start, len) = (R.transpose() * Bc * R).diagonal().array();
  }
  out.est = (a - basis_.lambda().array() * (b - 1.0)).matrix();
  // Screening estimate: first order plus the one-vertex Schur step at the merged
  // vertex, lambda_i <- (a_i - c_i^2 / (d_u - l m_u)) / b_i, c_i = (L' x_i)_u - l m_u x_iu.
  Eigen::ArrayXd& xu = sc.xu;
  xu = sc.merged;
  for (size_t ci = 0; ci < basis_.clusters().size(); ++ci) {
    const auto [start, len] = basis_.clusters()[ci];
    xu.segment(start, len) =
        (out.rotations[ci].transpose() * xu.segment(start, len).matrix()).array();
    sc.lx_u.segment(start, len) =
        (out.rotations[ci].transpose() * sc.lx_u.segment(start, len).matrix()).array();
  }
  out.screen = out.est;
  if (m_u > 0 && !sc.partial) {  // a partial star lacks most of the merged vertex's row
    // Branch-free (the divisions run by 1 where the step does not apply), so that the
    // loop vectorises.
    // (Restricted pointers: the arrays do not overlap, which the compiler cannot see.)
    const double* __restrict est = out.est.data();
    const double* __restrict lxu = sc.lx_u.data();
    const double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict px = xu.data();
    double* __restrict screen = out.screen.data();
    for (Eigen::Index i = 0; i < k; ++i) {
      const double l = est[i], den = d_u - l * m_u;
      const bool step = den > 0 && pb[i] > 0;
      const double c = lxu[i] - l * m_u * px[i];
      const double stepped = (pa[i] - c * c / (step ? den : 1.0)) / (step ? pb[i] : 1.0);
      screen[i] = step ? stepped : l;
    }
  }
}

void StarEstimator::add_local_triangle(const LocalTriangle& tri,
                                       const std::array<const Eigen::Vector3d*, 3>& x, Scratch& sc,
                                       LocalSystem& ls) const {
  const auto& t = tri.t;
  const auto& in = tri.in;
  Eigen::Vector3d w;
  double third;
  face_terms(*x[0], *x[1], *x[2], w, third);
  for (int c = 0; c < 3; ++c) {
    if (in[c] >= 0) ls.m[in[c]] += third;
    // edge opposite corner c joins corners a, b
    const int a = (c + 1) % 3, b = (c + 2) % 3;
    if (in[a] < 0 && in[b] < 0) continue;
    if (in[a] >= 0)
      sc.diff = ls.X.row(in[a]);
    else
      sc.diff = basis_.ritz(view_.slot(t[a]));
    if (in[b] >= 0)
      sc.diff -= ls.X.row(in[b]);
    else
      sc.diff -= basis_.ritz(view_.slot(t[b]));
    const Eigen::RowVectorXd& diff = sc.diff;
    if (in[a] >= 0) {
      ls.LX.row(in[a]) += w[c] * diff;
      ls.D(in[a], in[a]) += w[c];
    }
    if (in[b] >= 0) {
      ls.LX.row(in[b]) -= w[c] * diff;
      ls.D(in[b], in[b]) += w[c];
    }
    if (in[a] >= 0 && in[b] >= 0) {
      ls.D(in[a], in[b]) -= w[c];
      ls.D(in[b], in[a]) -= w[c];
    }
  }
}

void StarEstimator::assemble_local(Index u, Index v, double alpha, Scratch& sc,
                                   LocalSystem& ls) const {
  const Eigen::Index k = basis_.k();
  if (!(sc.topo_valid && sc.topo_u == u && sc.topo_v == v)) {
    LocalSystem& base = sc.base;
    auto ren = [u, v](Index w) { return w == v ? u : w; };
    base.S.clear();
    base.S.push_back(u);
    sc.in_S.clear(view_.slots());
    sc.in_S.set(view_.slot(u), 0);
    for (Index c : {u, v})
      for (Index f : mesh_.star(c)) {
        if (!mesh_.face_alive(f)) continue;
        for (Index w : mesh_.face(f))
          if (w != u && w != v && view_.inside(w) && sc.in_S.find(view_.slot(w)) < 0 &&
              !high_valence(mesh_, w)) {
            sc.in_S.set(view_.slot(w), static_cast<int>(base.S.size()));
            base.S.push_back(w);
          }
      }
    auto index_in_S = [&](Index w) { return view_.inside(w) ? sc.in_S.find(view_.slot(w)) : -1; };
    // Faces touching S after the collapse (u's star includes v's), in order: each
    // taken once (a star lists each alive face once), from the star of its first vertex
    // in S (v counting as u).
    const auto first_in_S = [&](Index f) {
      int first = static_cast<int>(base.S.size());
      for (Index w : mesh_.face(f)) {
        const int i = w == v ? 0 : index_in_S(w);
        if (i >= 0) first = std::min(first, i);
      }
      return first;
    };
    sc.local_faces.clear();
    for (size_t i = 0; i < base.S.size(); ++i) {
      const Index a = base.S[i];
      for (Index c : {a, a == u ? v : -1}) {
        if (c < 0) continue;
        for (Index f : mesh_.star(c)) {
          if (!mesh_.face_alive(f) || !view_.inside_face(f)) continue;
          const auto& t = mesh_.face(f);
          const bool taken = c == v ? t[0] != u && t[1] != u && t[2] != u  // else in u's star
                                    : first_in_S(f) == static_cast<int>(i);
          if (taken) sc.local_faces.push_back(f);
        }
      }
    }
    std::sort(sc.local_faces.begin(), sc.local_faces.end());
    const Eigen::Index m = static_cast<Eigen::Index>(base.S.size());
    base.X.setZero(m, k);  // row 0 (the merged vertex) is set per placement
    for (Eigen::Index i = 1; i < m; ++i) base.X.row(i) = basis_.ritz(view_.slot(base.S[i]));
    base.LX.setZero(m, k);
    base.D.setZero(m, m);
    base.m.setZero(m);
    sc.tris.clear();
    for (Index f : sc.local_faces) {
      const auto& ft = mesh_.face(f);
      bool has_u = false, has_v = false;
      for (int c = 0; c < 3; ++c) {
        has_u |= ft[c] == u;
        has_v |= ft[c] == v;
      }
      if (has_u && has_v) continue;  // removed by the collapse
      LocalTriangle tri;
      for (int c = 0; c < 3; ++c) {
        tri.t[c] = ren(ft[c]);
        tri.in[c] = index_in_S(tri.t[c]);
      }
      if (has_u || has_v) {
        sc.tris.push_back(tri);  // moves with the merged vertex
      } else {
        const std::array<const Eigen::Vector3d*, 3> x = {
            &mesh_.position(tri.t[0]), &mesh_.position(tri.t[1]), &mesh_.position(tri.t[2])};
        add_local_triangle(tri, x, sc, base);
      }
    }
    sc.topo_u = u;
    sc.topo_v = v;
    sc.topo_valid = true;
  }
  const Eigen::Vector3d p = sc.at ? *sc.at : mesh_.merged_position(u, v, alpha);
  ls.S = sc.base.S;
  ls.X = sc.base.X;
  ls.X.row(0) = (1.0 - alpha) * basis_.ritz(view_.slot(u)) + alpha * basis_.ritz(view_.slot(v));
  ls.LX = sc.base.LX;
  ls.D = sc.base.D;
  ls.m = sc.base.m;
  for (const LocalTriangle& tri : sc.tris) {
    std::array<const Eigen::Vector3d*, 3> x;
    for (int c = 0; c < 3; ++c) x[c] = tri.t[c] == u ? &p : &mesh_.position(tri.t[c]);
    add_local_triangle(tri, x, sc, ls);
  }
}

void StarEstimator::correct(Index u, Index v, double alpha, FirstOrder& fo, Scratch& sc) const {
  const Eigen::ArrayXd& a = fo.a;
  const Eigen::ArrayXd& b = fo.b;
  Eigen::VectorXd& lambda = fo.est;
  assemble_local(u, v, alpha, sc, sc.local);
  LocalSystem& ls = sc.local;
  for (size_t ci = 0; ci < basis_.clusters().size(); ++ci) {
    const auto [start, len] = basis_.clusters()[ci];
    ls.X.middleCols(start, len) = (ls.X.middleCols(start, len) * fo.rotations[ci]).eval();
    ls.LX.middleCols(start, len) = (ls.LX.middleCols(start, len) * fo.rotations[ci]).eval();
  }
  auto positive = [](const Eigen::LDLT<Eigen::MatrixXd>& f) {
    return f.info() == Eigen::Success && (f.vectorD().array() > 0).all();
  };
  sc.ldlt0.compute(ls.D);
  const bool have0 = positive(sc.ldlt0);
  const double stiffness = ls.D.diagonal().minCoeff();
  const double mass = ls.m.maxCoeff();
  const Eigen::Index k = lambda.size();
  // C = (L' - l M') X on S, one column per eigenvalue; W = D^-1 C.
  sc.C = ls.LX - (ls.m.asDiagonal() * ls.X) * lambda.asDiagonal();
  if (have0) sc.W = sc.ldlt0.solve(sc.C);
  // The higher frequencies: the pencil (D, M_SS) in one symmetric eigendecomposition,
  // M^-1/2 D M^-1/2 = Q Theta Q^T, made when the first of them needs it. Then
  // c^T (D - l M)^-1 c = sum_j Y_ji^2 / (theta_j - l) with Y = Q^T M^-1/2 C, and D - l M
  // is positive definite exactly when l < Theta_min.
  int pencil = -1;  // not made yet; then 0 (unusable) or 1
  for (Eigen::Index i = 0; i < k; ++i) {
    const double l = lambda[i];
    if (!(b[i] > 0)) continue;
    double corr = 0.0;
    if (have0 && l * mass <= kLowFrequencyRatio * stiffness) {
      const auto w = sc.W.col(i);
      corr = sc.C.col(i).dot(w) + l * w.dot(ls.m.cwiseProduct(w));
    } else {
      if (pencil < 0) pencil = pencil_of(ls, sc) ? 1 : 0;
      // An unusable pencil may never have been computed: its eigenvalues are read only after.
      if (pencil == 0) continue;  // keep first order
      const Eigen::VectorXd& theta = sc.pencil.eigenvalues();  // ascending
      if (!(l < theta[0])) continue;  // not positive definite: keep first order
      for (Eigen::Index j = 0; j < theta.size(); ++j)
        corr += sc.Y(j, i) * sc.Y(j, i) / (theta[j] - l);
    }
    if (std::isfinite(corr)) lambda[i] = (a[i] - corr) / b[i];
  }
}

bool StarEstimator::pencil_of(const LocalSystem& ls, Scratch& sc) {
  if (!(ls.m.array() > 0).all()) return false;  // a vertex of S without area
  sc.root_inv = ls.m.cwiseSqrt().cwiseInverse();
  sc.pencil.compute(sc.root_inv.asDiagonal() * ls.D * sc.root_inv.asDiagonal());
  if (sc.pencil.info() != Eigen::Success) return false;
  sc.Y.noalias() = sc.pencil.eigenvectors().transpose() * (sc.root_inv.asDiagonal() * sc.C);
  return true;
}

void StarEstimator::commit_system(Index u, Index v, double alpha, bool local_correction,
                                  Scratch& sc, Eigen::MatrixXd& Af, Eigen::MatrixXd& Bf,
                                  Eigen::MatrixXd& W) const {
  const Eigen::Index k = basis_.k();
  prepare_star(u, v, sc, false, changed_end(u, v, alpha));
  collapsed_star(u, v, alpha, sc);
  sc.topo_valid = false;
  W.resize(0, 0);
  const bool local = local_correction && !high_valence_edge(mesh_, u, v);
  // Three independent parts: the stiffness terms, the mass terms, the local system and
  // its correction W; then the correction's terms of Af beside those of Bf. Each part's
  // sums are those of one thread.
  bool have_w = false;
  Eigen::MatrixXd LX, MX;
  const ParallelFor& run = basis_.parallel();
  run(local ? 3 : 2, [&](size_t part) {
    if (part == 0) {
      Af = basis_.lambda().asDiagonal();
      add_terms(sc, 0, k, Af, Bf, Terms::Stiffness);
    } else if (part == 1) {
      Bf = Eigen::MatrixXd::Identity(k, k);
      add_terms(sc, 0, k, Af, Bf, Terms::Mass);
    } else {
      assemble_local(u, v, alpha, sc, sc.local);
      const LocalSystem& ls = sc.local;
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(ls.D);
      if (!(ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all())) return;
      LX = ls.LX;
      MX = ls.m.asDiagonal() * ls.X;
      const Eigen::MatrixXd W0 = ldlt.solve(LX - MX * basis_.lambda().asDiagonal());
      const Eigen::MatrixXd W1 = ldlt.solve(ls.m.asDiagonal() * W0);
      W = W0 + W1 * basis_.lambda().asDiagonal();
      have_w = true;
    }
  });
  if (!have_w) return;
  const LocalSystem& ls = sc.local;
  run(2, [&](size_t part) {
    if (part == 0) {
      const Eigen::MatrixXd LW = LX.transpose() * W;
      Af += W.transpose() * ls.D * W - LW - LW.transpose();
    } else {
      const Eigen::MatrixXd MW = MX.transpose() * W;
      Bf += W.transpose() * ls.m.asDiagonal() * W - MW - MW.transpose();
    }
  });
}

}  // namespace specsimp::detail
