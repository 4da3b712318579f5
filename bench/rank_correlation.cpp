// SPDX-License-Identifier: GPL-3.0-or-later
// How well the fast engine's eigenvalue estimates rank trial collapses compared with
// exact eigensolves (issue 5): Spearman correlation of the L_evd costs over every
// legal edge of sampled partitions, for the first-order estimate, for it plus the
// one-vertex Schur step at the merged vertex (the engine's screening estimate) and for
// it plus the Schur step over the merged vertex and its ring (the engine's correction).
//   usage: rank_correlation MESH [partitions] [k] [samples]
#include <specsimp/edit_mesh.h>
#include <specsimp/eigen.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/partition.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>

using namespace specsimp;

namespace {

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<int> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && x[idx[j + 1]] == x[idx[i]]) ++j;
    for (size_t t = i; t <= j; ++t) r[idx[t]] = 0.5 * (i + j);
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n;
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double num = 0, da = 0, db = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    num += (ra[i] - ma) * (rb[i] - mb);
    da += (ra[i] - ma) * (ra[i] - ma);
    db += (rb[i] - mb) * (rb[i] - mb);
  }
  return num / std::sqrt(da * db);
}

struct Sub {
  Mesh mesh;
  std::vector<int> local;  // kernel vertex -> local or -1
};

Sub submesh(const EditMesh& m, const std::vector<int>& labels, int part) {
  Sub s;
  s.local.assign(static_cast<size_t>(m.vertex_capacity()), -1);
  std::vector<Eigen::Vector3i> tris;
  std::vector<Index> verts;
  for (Index f = 0; f < m.face_capacity(); ++f) {
    if (!m.face_alive(f)) continue;
    const auto& t = m.face(f);
    if (labels[t[0]] != part || labels[t[1]] != part || labels[t[2]] != part) continue;
    Eigen::Vector3i lt;
    for (int c = 0; c < 3; ++c) {
      if (s.local[t[c]] < 0) {
        s.local[t[c]] = static_cast<int>(verts.size());
        verts.push_back(t[c]);
      }
      lt[c] = s.local[t[c]];
    }
    tris.push_back(lt);
  }
  s.mesh.V.resize(static_cast<Index>(verts.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i) s.mesh.V.row(static_cast<Index>(i)) = m.position(verts[i]).transpose();
  s.mesh.F.resize(static_cast<Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) s.mesh.F.row(static_cast<Index>(i)) = tris[i];
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: rank_correlation MESH [partitions] [k] [samples]\n");
    return 2;
  }
  const Mesh input = read_mesh(argv[1]);
  const int parts = argc > 2 ? std::atoi(argv[2]) : std::max(1, input.num_vertices() / 200);
  const int k = argc > 3 ? std::atoi(argv[3]) : 15;
  const int samples = argc > 4 ? std::atoi(argv[4]) : 6;
  EditMesh mesh(input);
  Graph g;
  g.xadj.push_back(0);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    auto nb = mesh.neighbors(v);
    std::sort(nb.begin(), nb.end());
    g.adjncy.insert(g.adjncy.end(), nb.begin(), nb.end());
    g.xadj.push_back(static_cast<int>(g.adjncy.size()));
  }
  const std::vector<int> labels = partition_graph(g, parts);
  std::printf("| partition | vertices | legal edges | Spearman first-order | first-order + merged-vertex step (screening) | first-order + ring correction |\n|---|---|---|---|---|---|\n");
  double sum1 = 0, sum2 = 0, sum3 = 0;
  for (int s = 0; s < samples; ++s) {
    const int part = (s * parts) / samples;
    const Sub sub = submesh(mesh, labels, part);
    const int kk = std::min(k, sub.mesh.num_vertices() - 1);
    const EigenPairs ref = generalized_eigs(cotan_laplacian(sub.mesh), barycentric_mass(sub.mesh), kk);
    std::vector<double> exact, first, rr, screen;
    for (Index u = 0; u < mesh.vertex_capacity(); ++u) {
      if (labels[u] != part || sub.local[u] < 0) continue;
      for (Index v : mesh.neighbors(u)) {
        if (v <= u || labels[v] != part || sub.local[v] < 0) continue;
        if (mesh.check_collapse(u, v, 0.5) != CollapseCheck::Legal) continue;
        // Exact: collapse, eigensolve the partition, undo.
        const CollapseRecord rec = mesh.collapse(u, v, 0.5);
        const Sub after = submesh(mesh, labels, part);
        EigenSolverOptions eo;
        eo.compute_vectors = false;
        const Eigen::VectorXd out =
            generalized_eigs(cotan_laplacian(after.mesh), barycentric_mass(after.mesh), kk, eo).values;
        mesh.undo(rec);
        exact.push_back(levd(ref.values, out));
        // Estimates: restricted basis Q Phi on the collapsed partition.
        Eigen::MatrixXd QPhi = Eigen::MatrixXd::Zero(after.mesh.num_vertices(), kk);
        for (Index w = 0; w < mesh.vertex_capacity(); ++w) {
          if (after.local[w] < 0) continue;
          if (w == u)
            QPhi.row(after.local[w]) = 0.5 * (ref.vectors.row(sub.local[u]) + ref.vectors.row(sub.local[v]));
          else
            QPhi.row(after.local[w]) = ref.vectors.row(sub.local[w]);
        }
        const Eigen::MatrixXd A = QPhi.transpose() * cotan_laplacian(after.mesh) * QPhi;
        const Eigen::MatrixXd B = QPhi.transpose() * barycentric_mass(after.mesh).asDiagonal() * QPhi;
        Eigen::VectorXd fo(kk);
        for (int i = 0; i < kk; ++i) fo[i] = A(i, i) - ref.values[i] * (B(i, i) - 1.0);
        first.push_back(levd(ref.values, fo));
        // Local enrichment: hat functions of the merged vertex and its one-ring, folded
        // in per eigenvalue by a Schur complement (one correction step).
        const auto Lc = cotan_laplacian(after.mesh);
        const Eigen::VectorXd Mc = barycentric_mass(after.mesh);
        std::vector<int> loc = {after.local[u]};
        for (Index w : mesh.neighbors(u))
          if (after.local[w] >= 0) loc.push_back(after.local[w]);
        (void)loc;
        Eigen::VectorXd corrected(kk), screened(kk);
        {
          // mesh is back to the uncollapsed state; rebuild the ring on the collapsed one
          const CollapseRecord rec2 = mesh.collapse(u, v, 0.5);
          loc = {after.local[u]};
          for (Index w : mesh.neighbors(u))
            if (after.local[w] >= 0) loc.push_back(after.local[w]);
          mesh.undo(rec2);
          const Eigen::MatrixXd Ld = Eigen::MatrixXd(Lc);
          for (int i = 0; i < kk; ++i)
            for (int m : {1, static_cast<int>(loc.size())}) {
            const double lam = fo[i];
            Eigen::VectorXd c(m);
            Eigen::MatrixXd D(m, m);
            const Eigen::VectorXd x = QPhi.col(i);
            const Eigen::VectorXd r = Lc * x - lam * Mc.cwiseProduct(x);
            for (int a = 0; a < m; ++a) {
              c[a] = r[loc[a]];
              for (int b = 0; b < m; ++b)
                D(a, b) = Ld(loc[a], loc[b]) - (a == b ? lam * Mc[loc[a]] : 0.0);
            }
            const double corr = c.dot(D.ldlt().solve(c));
            (m == 1 ? screened : corrected)[i] = (A(i, i) - corr) / B(i, i);
          }
        }
        rr.push_back(levd(ref.values, corrected));
        screen.push_back(levd(ref.values, screened));
      }
    }
    const double s1 = spearman(exact, first), s2 = spearman(exact, rr), s3 = spearman(exact, screen);
    sum1 += s1;
    sum2 += s2;
    sum3 += s3;
    std::printf("| %d | %d | %zu | %.4f | %.4f | %.4f |\n", part, sub.mesh.num_vertices(), exact.size(), s1, s3, s2);
  }
  std::printf("| mean | | | %.4f | %.4f | %.4f |\n", sum1 / samples, sum3 / samples, sum2 / samples);
  return 0;
}
