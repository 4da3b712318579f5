// SPDX-License-Identifier: GPL-3.0-or-later
// Eigen objects allocated on one side of the API and freed or resized on the other, in
// both directions (package_test.sh builds this with the package's flags and its own
// -march, under AddressSanitizer): repair_mesh() replaces matrices allocated here, and
// matrices the library returns are resized and freed here.
#include <specsimp/eigen.h>
#include <specsimp/mesh.h>
#include <specsimp/operators.h>

#include <cmath>
#include <cstdio>

int main() {
  // An octahedron with its second face flipped and vertex 0 repeated as vertex 6.
  specsimp::Mesh mesh;
  mesh.V.resize(7, 3);
  mesh.V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 1, 0, 0;
  mesh.F.resize(8, 3);
  mesh.F << 0, 2, 4, 4, 1, 2, 1, 3, 4, 3, 6, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  const specsimp::RepairReport report = specsimp::repair_mesh(mesh);
  if (report.merged_vertices != 1 || report.flipped_faces != 1 || mesh.num_vertices() != 6) {
    std::fprintf(stderr, "abi_probe: repair_mesh: %s\n", report.summary().c_str());
    return 1;
  }
  Eigen::VectorXd mass = specsimp::barycentric_mass(mesh);
  specsimp::EigenPairs pairs = specsimp::generalized_eigs(specsimp::cotan_laplacian(mesh), mass, 4);
  // The octahedron's first nonzero eigenvalue has multiplicity 3.
  const Eigen::VectorXd& values = pairs.values;
  if (values.size() != 4 || std::abs(values[0]) > 1e-9 || values[1] < 1e-6 ||
      std::abs(values[3] - values[1]) > 1e-9 * values[1]) {
    std::fprintf(stderr, "abi_probe: unexpected eigenvalues\n");
    return 1;
  }
  pairs.vectors.conservativeResize(Eigen::NoChange, 2);
  mass.conservativeResize(3);
  mesh.V.conservativeResize(9, 3);
  mesh.F.conservativeResize(2, 3);
  std::printf("abi_probe: lambda_1 = %.6g (x3)\n", values[1]);
  return 0;
}
