// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <specsimp/input_surface.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace specsimp::test {

std::string data_path(const std::string& name) {
  return std::string(SPECSIMP_TEST_DATA_DIR) + "/" + name;
}

Mesh icosphere(int level, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0},   {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t},   {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1},   {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      int id = static_cast<int>(V.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<Eigen::Vector3i> F2;
    for (const auto& f : F) {
      int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      F2.push_back({f[0], a, c});
      F2.push_back({f[1], b, a});
      F2.push_back({f[2], c, b});
      F2.push_back({a, b, c});
    }
    F.swap(F2);
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = radius * V[i];
  for (size_t i = 0; i < F.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = F[i];
  return m;
}

Mesh tetrahedron() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  return m;
}

Mesh vertex_onering(int valence) {
  Mesh m;
  m.V.resize(valence + 1, 3);
  m.V.row(0) << 0, 0, 0;
  for (int i = 0; i < valence; ++i) {
    double a = 2.0 * M_PI * i / valence;
    m.V.row(i + 1) << std::cos(a), std::sin(a), 0;
  }
  m.F.resize(valence, 3);
  for (int i = 0; i < valence; ++i) m.F.row(i) << 0, i + 1, (i + 1) % valence + 1;
  return m;
}

Mesh grid(int nx, int ny) {
  Mesh m;
  m.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.V.row(j * (nx + 1) + i) << i, j, 0;
  m.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

Mesh side_by_side(const Mesh& a, const Mesh& b, const Eigen::RowVector3d& offset) {
  Mesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.V << a.V, b.V.rowwise() + offset;
  m.F.resize(a.num_faces() + b.num_faces(), 3);
  m.F << a.F, b.F.array() + static_cast<int>(a.num_vertices());
  return m;
}

Mesh moebius_strip() {
  Mesh m;
  const int n = 7;
  m.V.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.V.row(i) << std::cos(a), std::sin(a), (i % 2 ? 0.3 : -0.3);
  }
  m.F.resize(n, 3);
  for (int i = 0; i < n; ++i) m.F.row(i) << i, (i + 1) % n, (i + 2) % n;
  return m;
}

Mesh klein_bottle(int n) {
  Mesh m;
  m.V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / n;
      const double r = 3 + std::cos(v / 2) * std::sin(u) - std::sin(v / 2) * std::sin(2 * u);
      m.V.row(i + n * j) << r * std::cos(v), r * std::sin(v),
          std::sin(v / 2) * std::sin(u) + std::cos(v / 2) * std::sin(2 * u);
    }
  auto id = [n](int i, int j) { return j == n ? (n - i % n) % n : i % n + n * j; };
  m.F.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.F.row(2 * (i + n * j)) << a, b, c;
      m.F.row(2 * (i + n * j) + 1) << a, c, d;
    }
  return m;
}

Index count_folded_faces(const Mesh& input, const Mesh& output) {
  const InputSurface surface(input);
  Index folded = 0;
  for (Index f = 0; f < output.num_faces(); ++f)
    folded += !(surface.facing(output.V.row(output.F(f, 0)), output.V.row(output.F(f, 1)),
                               output.V.row(output.F(f, 2))) > 0.0);
  return folded;
}

SpectralEvaluation self_evaluation(const Mesh& m, int k_eval) {
  Eigen::SparseMatrix<double> I(m.num_vertices(), m.num_vertices());
  I.setIdentity();
  EvaluationOptions eo;
  eo.k_eval = k_eval;
  return evaluate_spectral(m, m, I, eo);
}

}  // namespace specsimp::test
