// SPDX-License-Identifier: GPL-3.0-or-later
// Checks a simplified mesh against its input (bench/robustness.sh):
//   check_output INPUT OUTPUT [--repair]
// The input is repaired as `specsimp simplify [--repair]` repairs it (repair_mesh). Prints
// one line: validate() result, zero-area faces, faces whose normal opposes the input
// surface's (the area-weighted vertex normals interpolated at the closest input point
// of the face centroid), components and boundary loops of both. Exit 0 when the output
// is valid, has no zero-area or flipped face and keeps both counts; 1 otherwise.
// A flipped face that is an input face left untouched (the same three corners) is
// folded in the input already; their number is printed as `inherited`.
// CHECK_DEBUG=1 lists the flipped faces (cosine, distance to the input, size, place).
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/projection.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

using namespace specsimp;

namespace {

Eigen::Vector3d face_normal(const Mesh& m, Index f) {
  const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return (b - a).cross(c - a);
}

/// The corners of face f, sorted: equal for two faces with the same three positions.
std::array<double, 9> corners_key(const Mesh& m, Index f) {
  std::array<std::array<double, 3>, 3> c;
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d) c[k][d] = m.V(m.F(f, k), d);
  std::sort(c.begin(), c.end());
  std::array<double, 9> key;
  for (int k = 0; k < 9; ++k) key[k] = c[k / 3][k % 3];
  return key;
}

}  // namespace

int main(int argc, char** argv) {
  const bool split = argc == 4 && std::string(argv[3]) == "--repair";
  if (argc != 3 && !split) {
    std::fprintf(stderr, "usage: check_output INPUT OUTPUT [--repair]\n");
    return 2;
  }
  try {
    Mesh input = read_mesh(argv[1]);
    RepairOptions repair;
    repair.split_non_manifold = split;
    repair_mesh(input, repair);
    const Mesh output = read_mesh(argv[2]);

    std::string why = "ok";
    const bool valid = EditMesh(output).validate(&why);
    Index zero_area = 0;
    for (Index f = 0; f < output.num_faces(); ++f) zero_area += face_area(output, f) == 0.0;

    MatrixX3d normals = MatrixX3d::Zero(input.num_vertices(), 3);
    for (Index f = 0; f < input.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) normals.row(input.F(f, c)) += face_normal(input, f).transpose();
    MatrixX3d centroids(output.num_faces(), 3);
    for (Index f = 0; f < output.num_faces(); ++f)
      centroids.row(f) = (output.V.row(output.F(f, 0)) + output.V.row(output.F(f, 1)) +
                          output.V.row(output.F(f, 2))) / 3.0;
    const Eigen::SparseMatrix<double, Eigen::RowMajor> P = closest_point_projection(input, centroids);
    const MatrixX3d surface_normals = P * normals;
    std::set<std::array<double, 9>> input_faces;
    for (Index f = 0; f < input.num_faces(); ++f) input_faces.insert(corners_key(input, f));
    Index flipped = 0, reversed = 0, inherited = 0;
    for (Index f = 0; f < output.num_faces(); ++f) {
      const Eigen::Vector3d n = face_normal(output, f).normalized(),
                            s = surface_normals.row(f).transpose().normalized();
      flipped += n.dot(s) < 0.0;
      reversed += n.dot(s) < -0.5;
      inherited += n.dot(s) < 0.0 && input_faces.count(corners_key(output, f)) > 0;
      if (std::getenv("CHECK_DEBUG") && n.dot(s) < 0.0) {
        const Eigen::Vector3d c = centroids.row(f).transpose();
        const Eigen::Vector3d q = (P.row(f) * input.V).transpose();
        std::fprintf(stderr, "face %d cos %.3f dist %.3g edge %.3g at %.3g %.3g %.3g\n", f, n.dot(s),
                     (c - q).norm(), (output.V.row(output.F(f, 0)) - output.V.row(output.F(f, 1))).norm(),
                     c.x(), c.y(), c.z());
      }
    }

    const MeshStats si = mesh_stats(input), so = mesh_stats(output);
    const bool ok = valid && zero_area == 0 && flipped == 0 && si.components == so.components &&
                    si.boundary_loops == so.boundary_loops;
    std::printf("valid=%s zero_area=%d flipped=%d/%d (over 120 deg: %d, inherited: %d) components=%d/%d loops=%d/%d vertices=%d/%d %s\n",
                valid ? "yes" : "no", zero_area, flipped, output.num_faces(), reversed, inherited, so.components,
                si.components, so.boundary_loops, si.boundary_loops, output.num_vertices(),
                input.num_vertices(), valid ? "" : why.c_str());
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "check_output: %s\n", e.what());
    return 1;
  }
}
