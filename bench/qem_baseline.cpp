// Reference QEM decimation (Garland-Heckbert plane quadrics, optimal placement) with
// CGAL's Surface_mesh_simplification, for side-by-side comparisons in bench/.
//   usage: qem_baseline IN OUT TARGET_VERTICES   (prints the collapse time in seconds)
#include <specsimp/io.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: qem_baseline IN OUT TARGET_VERTICES\n");
    return 2;
  }
  try {
    const specsimp::Mesh in = specsimp::read_mesh(argv[1]);
    const std::size_t target = static_cast<std::size_t>(std::atol(argv[3]));
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> vs;
    for (specsimp::Index v = 0; v < in.num_vertices(); ++v)
      vs.push_back(sm.add_vertex({in.V(v, 0), in.V(v, 1), in.V(v, 2)}));
    for (specsimp::Index f = 0; f < in.num_faces(); ++f)
      sm.add_face(vs[in.F(f, 0)], vs[in.F(f, 1)], vs[in.F(f, 2)]);
    const auto t0 = std::chrono::steady_clock::now();
    SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel> gh(sm);
    auto stop = [&](const auto&, const auto&, std::size_t, std::size_t) {
      return sm.number_of_vertices() <= target;
    };
    SMS::edge_collapse(sm, stop,
                       CGAL::parameters::get_cost(gh.get_cost()).get_placement(gh.get_placement()));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sm.collect_garbage();
    specsimp::Mesh out;
    out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
    for (auto v : sm.vertices()) {
      const auto& p = sm.point(v);
      out.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
    }
    out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
    Eigen::Index i = 0;
    for (auto f : sm.faces()) {
      int c = 0;
      for (auto v : sm.vertices_around_face(sm.halfedge(f))) out.F(i, c++) = static_cast<int>(v.idx());
      ++i;
    }
    specsimp::write_mesh(argv[2], out);
    std::printf("%.4f\n", seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qem_baseline: %s\n", e.what());
    return 1;
  }
  return 0;
}
