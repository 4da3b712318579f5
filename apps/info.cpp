// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp info`: topology, area, first eigenvalues and what simplify would do.
#include "commands.h"
#include "validators.h"

#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

namespace specsimp::cli {
using json = nlohmann::json;

CLI::App* add_info_command(CLI::App& app, InfoArgs& args) {
  CLI::App* info_cmd = app.add_subcommand("info", "Print topology, area and first eigenvalues");
  info_cmd->add_option("input", args.input, "Mesh file (.obj .off .ply .stl)")->required();
  info_cmd->add_option("--k", args.k, "Number of eigenvalues to print")->check(integer_in(1, 1000));
  info_cmd->add_flag("--json", args.json, "Print JSON");
  return info_cmd;
}

int run_info(const InfoArgs& args) {
  ReadInfo read_info;
  const Mesh mesh = read_mesh(args.input, &read_info);
  // What simplify refuses before looking at the mesh's topology, info refuses too.
  naming_file(args.input, [&] { check_far_outlier(mesh, read_info.file_to_mesh); });
  const MeshStats s = naming_file(args.input, [&] { return mesh_stats(mesh); });
  if (!std::isfinite(s.area))
    throw InputError(args.input +
                     ": the surface area overflows (is not a finite number): the coordinates "
                     "are too large to compute with");
  Eigen::VectorXd values;
  std::string eig_note;
  if (s.manifold && mesh.num_vertices() > args.k) {
    values = specsimp::zero_round_off(naming_file(args.input, [&] {
      check_laplacian_defined(mesh);
      const Mesh unit = unit_area_copy(mesh);
      EigenSolverOptions eo;
      eo.compute_vectors = false;
      return generalized_eigs(cotan_laplacian(unit), barycentric_mass(unit), args.k, eo).values;
    }));
  } else {
    eig_note = s.manifold ? "too few vertices" : "not computed (non-manifold)";
  }
  // What simplify does with the file: prepare_mesh() with its default options (the
  // automatic repairs, then the refusals), so that info and simplify agree.
  Mesh repaired = mesh;
  std::string verdict;
  try {
    const Preparation p =
        prepare_mesh(repaired, file_prepare_options("", read_info, repair_options(false, false)));
    verdict = p.changes.empty() ? "accepted as is" : "accepted after repairs: " + p.changes;
  } catch (const InputError& e) {
    verdict = std::string("refused: ") + e.what();
  }
  const MeshStats after = naming_file(args.input, [&] { return mesh_stats(repaired); });
  if (args.json) {
    json j = {{"file", args.input},
              {"simplify",
               {{"verdict", verdict},
                {"manifold_after_repair", after.manifold},
                {"non_manifold_edges_after_repair", after.non_manifold_edges},
                {"non_manifold_vertices_after_repair", after.non_manifold_vertices}}},
              {"vertices", s.vertices},
              {"faces", s.faces},
              {"edges", s.edges},
              {"components", s.components},
              {"boundary_loops", s.boundary_loops},
              {"boundary_edges", s.boundary_edges},
              {"genus", s.genus_defined ? json(s.genus) : json(nullptr)},
              {"orientable", s.orientable},
              {"euler_characteristic", s.euler_characteristic},
              {"manifold", s.manifold},
              {"oriented", s.oriented},
              {"non_manifold_edges", s.non_manifold_edges},
              {"non_manifold_vertices", s.non_manifold_vertices},
              {"area", s.area},
              {"bbox_min", {s.bbox_min.x(), s.bbox_min.y(), s.bbox_min.z()}},
              {"bbox_max", {s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z()}},
              {"file_vertices", read_info.file_vertices},
              {"dropped_unreferenced", read_info.dropped_unreferenced},
              {"triangulated_polygons", read_info.triangulated_polygons},
              {"eigenvalues_unit_area", to_vector(values)}};
    std::cout << json_text(j, 2) << "\n";
    return 0;
  }
  std::printf("file:            %s\n", printable(args.input).c_str());
  std::printf("vertices:        %d\n", s.vertices);
  std::printf("faces:           %d\n", s.faces);
  std::printf("edges:           %d\n", s.edges);
  std::printf("components:      %d\n", s.components);
  std::printf("boundary loops:  %d\n", s.boundary_loops);
  if (s.genus_defined)
    std::printf("genus:           %d\n", s.genus);
  else
    std::printf("genus:           not defined (%s)\n",
                s.manifold ? "not orientable" : "not manifold");
  std::printf("euler char.:     %d\n", s.euler_characteristic);
  std::printf("manifold:        %s", s.manifold ? "yes" : "no");
  if (!s.manifold)
    std::printf(" (%d non-manifold edges, %d non-manifold vertices)", s.non_manifold_edges,
                s.non_manifold_vertices);
  std::printf("\noriented:        %s\n", s.oriented ? "yes" : "no");
  std::printf("simplify:        %s\n", printable(verdict).c_str());
  std::printf("area:            %.10g\n", s.area);
  if (read_info.dropped_unreferenced)
    std::printf("dropped:         %d unreferenced vertices\n", read_info.dropped_unreferenced);
  if (read_info.triangulated_polygons)
    std::printf("triangulated:    %d polygons\n", read_info.triangulated_polygons);
  if (values.size()) {
    std::printf("eigenvalues (unit area, first %d):\n ", static_cast<int>(values.size()));
    for (Eigen::Index i = 0; i < values.size(); ++i) std::printf(" %.6g", values[i]);
    std::printf("\n");
  } else {
    std::printf("eigenvalues:     %s\n", eig_note.c_str());
  }
  return 0;
}

}  // namespace specsimp::cli
