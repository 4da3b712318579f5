// SPDX-License-Identifier: GPL-3.0-or-later
// Simplifies a mesh to a vertex count and prints its spectral metrics, as
// `specsimp simplify IN -o OUT --target N --repair` does. This file is the library example
// of docs/library.md; the package test builds it against the installed package and checks
// that docs/library.md shows it unchanged.
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s IN TARGET_VERTICES OUT\n", argv[0]);
    return 2;
  }
  try {
    specsimp::Mesh mesh = specsimp::read_mesh(argv[1]);  // OBJ, OFF, PLY or STL
    // Scans and models are often inconsistently oriented, repeat faces or are
    // non-manifold, which simplify() refuses: repair first (orientation, coincident
    // vertices, duplicate faces; non-manifold edges and vertices are split, Moebius-like
    // components cut open along a seam).
    specsimp::RepairOptions repair;
    repair.split_non_manifold = true;
    repair.non_orientable = specsimp::NonOrientable::Cut;
    specsimp::repair_mesh(mesh, repair);

    specsimp::SimplifyOptions options;
    options.target_vertices = std::atoi(argv[2]);  // or options.ratio = 0.2
    const specsimp::SimplifyResult r = specsimp::simplify(mesh, options);
    if (!r.reached_target) std::fprintf(stderr, "warning: %s\n", r.message.c_str());
    specsimp::write_mesh(argv[3], r.mesh);

    // Spectral metrics of the result against the repaired input, through the
    // projection P that simplify() tracked (k_eval = 100 eigenpairs).
    const specsimp::SpectralEvaluation e = specsimp::evaluate_spectral(mesh, r.mesh, r.P);
    std::printf("%d -> %d vertices\n", mesh.num_vertices(), r.mesh.num_vertices());
    std::printf("||C||_L %.6g  ||C||_D %.6g  (k=%d)  L_evd(1-15) %.6g  "
                "eig. rel. err. 1-15 %.4g  1-%d %.4g\n",
                e.CL, e.CD, e.k_used, e.levd, e.eig_rel_err_first, e.k_used, e.eig_rel_err_all);
  } catch (const specsimp::Error& e) {  // InputError, ParameterError, NumericalError
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
