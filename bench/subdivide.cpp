// SPDX-License-Identifier: GPL-3.0-or-later
// Loop-subdivides a mesh (OpenMesh's uniform Loop subdivider) to make large inputs for
// the speed benchmark (issue 5: "a 1,000,000-vertex mesh, e.g. the armadillo subdivided
// twice"):
//   subdivide INPUT OUTPUT [ITERATIONS=2]
// Reading and writing go through specsimp's own I/O (the output is written atomically).
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace specsimp;

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: subdivide INPUT OUTPUT [ITERATIONS=2]\n");
    return 2;
  }
  const int iterations = argc == 4 ? std::atoi(argv[3]) : 2;
  if (iterations < 1 || iterations > 5) {
    std::fprintf(stderr, "subdivide: ITERATIONS must be 1..5\n");
    return 2;
  }
  try {
    const Mesh in = read_mesh(argv[1]);
    using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
    TriMesh tm;
    std::vector<TriMesh::VertexHandle> vh;
    vh.reserve(static_cast<size_t>(in.num_vertices()));
    for (Index v = 0; v < in.num_vertices(); ++v)
      vh.push_back(tm.add_vertex(TriMesh::Point(in.V(v, 0), in.V(v, 1), in.V(v, 2))));
    for (Index f = 0; f < in.num_faces(); ++f)
      if (!tm.add_face(vh[in.F(f, 0)], vh[in.F(f, 1)], vh[in.F(f, 2)]).is_valid())
        throw InputError("face " + std::to_string(f) + " is not manifold");
    OpenMesh::Subdivider::Uniform::LoopT<TriMesh> loop;
    loop.attach(tm);
    loop(static_cast<size_t>(iterations));
    loop.detach();
    Mesh out;
    out.V.resize(static_cast<Index>(tm.n_vertices()), 3);
    for (const auto v : tm.vertices()) {
      const auto& p = tm.point(v);
      out.V.row(v.idx()) << p[0], p[1], p[2];
    }
    out.F.resize(static_cast<Index>(tm.n_faces()), 3);
    for (const auto f : tm.faces()) {
      int c = 0;
      for (const auto v : tm.fv_range(f)) out.F(f.idx(), c++) = v.idx();
    }
    write_mesh(argv[2], out);
    std::printf("%s: %d vertices, %d faces\n", argv[2], out.num_vertices(), out.num_faces());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "subdivide: %s\n", e.what());
    return 1;
  }
}
