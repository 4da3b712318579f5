// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mesh reading and writing on valid files (include/specsimp/io.h).
#include "cli_run.h"
#include "io_test_support.h"

namespace specsimp {
namespace {

using namespace iotest;

// Reading the data files
// ---------------------------------------------------------------------------------------

struct DataFile {
  const char* name;
  Index vertices;
  Index faces;
};

TEST(IoData, ReadsEveryDataFileWithTheRightCounts) {
  const DataFile files[] = {{"bunny.off", 3485, 6966},
                            {"sphere.obj", 642, 1280},
                            {"tiny_torus.obj", 24, 48},
                            {"multiple_objects.off", 50, 80},
                            {"camelhead.off", 11381, 22704}};
  for (const DataFile& f : files) {
    SCOPED_TRACE(f.name);
    ReadInfo info;
    const Mesh m = read_mesh(data_path(f.name), &info);
    EXPECT_EQ(m.num_vertices(), f.vertices);
    EXPECT_EQ(m.num_faces(), f.faces);
    EXPECT_EQ(info.file_vertices, f.vertices);
    EXPECT_EQ(info.file_faces, f.faces);
    EXPECT_EQ(info.triangulated_polygons, 0);
    EXPECT_EQ(info.dropped_unreferenced, 0);
    ASSERT_EQ(info.file_to_mesh.size(), static_cast<std::size_t>(f.vertices));
    for (Index i = 0; i < f.vertices; ++i) EXPECT_EQ(info.file_to_mesh[i], i);
    EXPECT_TRUE(m.V.allFinite());
    EXPECT_GE(m.F.minCoeff(), 0);
    EXPECT_LT(m.F.maxCoeff(), m.num_vertices());
  }
}

TEST(IoData, KeepsTheDecimalValuesOfTheFile) {
  // bunny.off line 3: "-0.0260146 0.112578 0.0363871" (not their float roundings).
  const Mesh m = read_mesh(data_path("bunny.off"));
  EXPECT_EQ(m.V(0, 0), -0.0260146);
  EXPECT_EQ(m.V(0, 1), 0.112578);
  EXPECT_EQ(m.V(0, 2), 0.0363871);
  // multiple_objects.off has 16-17 digit values.
  const Mesh mo = read_mesh(data_path("multiple_objects.off"));
  EXPECT_EQ(mo.V(0, 0), 0.5773502691896258);
}

TEST(IoData, CrlfCamelheadMatchesItsLfVersion) {
  std::ifstream in(data_path("camelhead.off"), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string crlf = ss.str();
  ASSERT_NE(crlf.find("\r\n"), std::string::npos) << "camelhead.off is expected to be CRLF";
  std::string lf;
  for (char c : crlf)
    if (c != '\r') lf += c;
  const std::string tmp =
      specsimp::test::scratch_path("lf.off").string();
  { std::ofstream(tmp, std::ios::binary) << lf; }
  const Mesh a = read_mesh(data_path("camelhead.off"));
  const Mesh b = read_mesh(tmp);
  fs::remove(tmp);
  EXPECT_EQ(a.num_vertices(), 11381);
  EXPECT_EQ(a.num_faces(), 22704);
  EXPECT_TRUE(bit_identical(a.V, b.V));
  EXPECT_TRUE(same_faces(a.F, b.F));
}

// ---------------------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------------------

TEST_F(IoTest, RoundTripIsExactForEveryWriter) {
  const Mesh m = awkward_mesh();
  for (const char* ext : {".obj", ".off", ".ply", ".OBJ", ".Off", ".PLY"}) {
    SCOPED_TRACE(ext);
    const std::string p = path(std::string("round") + ext);
    write_mesh(p, m);
    ReadInfo info;
    const Mesh r = read_mesh(p, &info);
    EXPECT_TRUE(bit_identical(r.V, m.V));
    EXPECT_TRUE(same_faces(r.F, m.F));
    EXPECT_EQ(info.file_vertices, m.num_vertices());
    EXPECT_EQ(info.file_faces, m.num_faces());
    EXPECT_EQ(info.dropped_unreferenced, 0);
  }
}

TEST_F(IoTest, RoundTripOfTheDataFiles) {
  for (const char* name : {"bunny.off", "tiny_torus.obj", "multiple_objects.off"}) {
    const Mesh m = read_mesh(data_path(name));
    for (const char* ext : {".obj", ".off", ".ply"}) {
      SCOPED_TRACE(std::string(name) + " via " + ext);
      const std::string p = path(std::string("copy") + ext);
      write_mesh(p, m);
      const Mesh r = read_mesh(p);
      EXPECT_TRUE(bit_identical(r.V, m.V));
      EXPECT_TRUE(same_faces(r.F, m.F));
    }
  }
}

TEST_F(IoTest, WritesSeventeenSignificantDigits) {
  Mesh m = test::tetrahedron();
  m.V(0, 0) = 0.1;
  write_mesh(path("t.obj"), m);
  std::ifstream in(path("t.obj"));
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("v 0.10000000000000001 1 1\n"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("f 1 2 3\n"), std::string::npos);
}

TEST_F(IoTest, PlyWithVertexColors) {
  const Mesh m = test::tetrahedron();
  Eigen::MatrixXd colors(4, 3);
  colors << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5, std::nan(""), 2.0;
  write_mesh(path("c.ply"), m, &colors);
  std::ifstream in(path("c.ply"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("property uchar red\nproperty uchar green\nproperty uchar blue\n"),
            std::string::npos);
  EXPECT_NE(text.find(" 255 0 0\n"), std::string::npos);
  EXPECT_NE(text.find(" 128 0 255\n"), std::string::npos);  // 0.5 rounds, NaN->0, clamped
  const Mesh r = read_mesh(path("c.ply"));
  EXPECT_TRUE(bit_identical(r.V, m.V));
  EXPECT_TRUE(same_faces(r.F, m.F));
  // Colours are ignored for other formats, but must have the right size for PLY.
  EXPECT_NO_THROW(write_mesh(path("c.obj"), m, &colors));
  Eigen::MatrixXd wrong(3, 3);
  wrong.setZero();
  EXPECT_THROW(write_mesh(path("w.ply"), m, &wrong), ParameterError);
}

// ---------------------------------------------------------------------------------------
// Binary and STL
// ---------------------------------------------------------------------------------------

TEST_F(IoTest, ReadsBinaryLittleEndianPly) {
  const Mesh m = test::tetrahedron();
  std::string s =
      "ply\nformat binary_little_endian 1.0\ncomment made by hand\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nproperty float nx\n"
      "element face 4\nproperty list uint int vertex_indices\nend_header\n";
  for (Index i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) put_f32(s, static_cast<float>(m.V(i, k) * 0.1));
    put_f32(s, 7.0f);
  }
  for (Index f = 0; f < 4; ++f) {
    put_u32(s, 3);
    for (int k = 0; k < 3; ++k) put_u32(s, static_cast<std::uint32_t>(m.F(f, k)));
  }
  const Mesh r = read_mesh(write("bin.ply", s));
  ASSERT_EQ(r.num_vertices(), 4);
  for (Index i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(r.V(i, k), static_cast<double>(static_cast<float>(m.V(i, k) * 0.1)));
  EXPECT_TRUE(same_faces(r.F, m.F));
}

TEST_F(IoTest, ReadsBinaryBigEndianDoublePlyExactly) {
  const Mesh m = awkward_mesh();
  std::string s =
      "ply\r\nformat binary_big_endian 1.0\r\nelement vertex " + std::to_string(m.num_vertices()) +
      "\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\nelement face " +
      std::to_string(m.num_faces()) + "\r\nproperty list uchar int vertex_indices\r\nend_header\n";
  for (Index i = 0; i < m.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) put_f64_be(s, m.V(i, k));
  for (Index f = 0; f < m.num_faces(); ++f) {
    s += '\3';
    for (int k = 0; k < 3; ++k) put_u32_be(s, static_cast<std::uint32_t>(m.F(f, k)));
  }
  const Mesh r = read_mesh(write("be.ply", s));
  EXPECT_TRUE(bit_identical(r.V, m.V));
  EXPECT_TRUE(same_faces(r.F, m.F));
}

TEST_F(IoTest, ReadsBinaryAndAsciiStl) {
  const Mesh m = test::icosphere(1);
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"b.stl", binary_stl(m)},
                                    {"a.stl", ascii_stl(m)},
                                    {"crlf.STL", to_crlf(ascii_stl(m))}}) {
    SCOPED_TRACE(name);
    ReadInfo info;
    const Mesh r = read_mesh(write(name, bytes), &info);
    expect_same_triangles_as_float(r, m);
    EXPECT_EQ(info.file_faces, m.num_faces());
  }
}

TEST_F(IoTest, StlWithOneFacetIsAccepted) {
  Mesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  const Mesh r = read_mesh(write("one.stl", binary_stl(m)));
  expect_same_triangles_as_float(r, m);
}

TEST_F(IoTest, StlDegenerateFacetsAreDropped) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0;  // vertex 3 repeats vertex 1's position
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 1, 3;
  ReadInfo info;
  const Mesh r = read_mesh(write("deg.stl", binary_stl(m)), &info);
  EXPECT_EQ(info.file_faces, 2);
  EXPECT_EQ(r.num_faces(), 1);
  EXPECT_EQ(r.num_vertices(), 3);
  Mesh all_degenerate = m;
  all_degenerate.F.resize(1, 3);
  all_degenerate.F << 0, 1, 3;
  EXPECT_THROW(read_mesh(write("alldeg.stl", ascii_stl(all_degenerate))), InputError);
}

TEST_F(IoTest, PlyWithExtraPropertiesAndElements) {
  const std::string header_tail =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty double quality\n"
      "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const std::string ascii = "ply\nformat ascii 1.0\n" + header_tail +
                            "0 0 0 255 0 0 0.5\n1 0 0 0 255 0 0.5\n0 1 0.25 0 0 255 0.5\n"
                            "3 0 1 2 7\n0 1\n";
  const Mesh a = read_mesh(write("extra.ply", ascii));
  ASSERT_EQ(a.num_vertices(), 3);
  EXPECT_EQ(a.V(2, 2), 0.25);
  std::string bin = "ply\nformat binary_little_endian 1.0\n" + header_tail;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) put_f32(bin, k == 2 && i == 2 ? 0.25f : (k == i - 1 ? 1.0f : 0.0f));
    bin += "\x01\x02\x03";
    bin += std::string(8, '\0');  // quality
  }
  bin += '\3';
  for (int k = 0; k < 3; ++k) put_u32(bin, static_cast<std::uint32_t>(k));
  bin += '\7';
  put_u32(bin, 0);
  put_u32(bin, 1);
  const Mesh b = read_mesh(write("extra_bin.ply", bin));
  EXPECT_EQ(b.V, a.V);
  EXPECT_EQ(b.F, a.F);
}

TEST_F(IoTest, UnsupportedVariants) {
  expect_read_error(write("4d.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n"), "4OFF");
  expect_read_error(write("nooff.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "not an OFF file");
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty int x\nproperty int y\n"
      "property int z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put_u32(s, static_cast<std::uint32_t>(i));
  s += '\3';
  for (int k = 0; k < 3; ++k) put_u32(s, static_cast<std::uint32_t>(k));
  // Integer coordinates are valid PLY (tests/ply_layouts_test.cpp reads every type).
  const Mesh ints = read_mesh(write("intcoords.ply", s));
  ASSERT_EQ(ints.num_vertices(), 3);
  EXPECT_EQ(ints.V(2, 2), 8.0);
  expect_read_error(
      write("noprops.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement nothing 1000000000000000000\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
            "3 0 1 2\n"),
      "no properties");
}

// ---------------------------------------------------------------------------------------
// Polygons, unreferenced vertices, CRLF
// ---------------------------------------------------------------------------------------

TEST_F(IoTest, PolygonsAreFanTriangulated) {
  // A quad 1-2-3-4 and a pentagon 2-5-6-7-3 sharing the edge 2-3 (1-based).
  const std::string obj =
      "# quad and pentagon\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0.5 0\nv 2 1 0\n"
      "f 1 2 3 4\nf 2/1 5/1 6/1 7/1 3/1\n";
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"poly.obj", obj},
        {"poly.off",
         "OFF\n7 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0.5 0\n2 1 0\n"
         "4 0 1 2 3\n5 1 4 5 6 2\n"},
        {"poly.ply",
         "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
         "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0.5 0\n2 1 0\n"
         "4 0 1 2 3\n5 1 4 5 6 2\n"}}) {
    SCOPED_TRACE(name);
    ReadInfo info;
    const Mesh m = read_mesh(write(name, text), &info);
    EXPECT_EQ(m.num_vertices(), 7);
    ASSERT_EQ(m.num_faces(), 5);
    EXPECT_EQ(info.file_faces, 2);
    EXPECT_EQ(info.triangulated_polygons, 2);
    MatrixX3i expected(5, 3);
    expected << 0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 6, 1, 6, 2;
    EXPECT_EQ(m.F, expected);
    EXPECT_EQ(m.V(5, 1), 0.5);
  }
}

TEST_F(IoTest, UnreferencedVerticesAreDroppedWithAMap) {
  // Vertices 1 and 4 (0-based) are used by no face.
  const std::string off =
      "OFF\n6 2 0\n0 0 0\n9 9 9\n1 0 0\n0 1 0\n8 8 8\n1 1 0\n3 0 2 3\n3 2 5 3\n";
  ReadInfo info;
  const Mesh m = read_mesh(write("unref.off", off), &info);
  EXPECT_EQ(info.file_vertices, 6);
  EXPECT_EQ(info.dropped_unreferenced, 2);
  EXPECT_EQ(info.file_to_mesh, (std::vector<Index>{0, -1, 1, 2, -1, 3}));
  ASSERT_EQ(m.num_vertices(), 4);
  MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  EXPECT_EQ(m.V, V);
  MatrixX3i F(2, 3);
  F << 0, 1, 2, 1, 3, 2;
  EXPECT_EQ(m.F, F);
  // Same with an OBJ using negative (relative) indices.
  const std::string obj =
      "v 0 0 0\nv 9 9 9\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\nv 8 8 8\nv 1 1 0\nf 3 6 4\n";
  const Mesh o = read_mesh(write("unref.obj", obj), &info);
  EXPECT_EQ(info.file_to_mesh, (std::vector<Index>{0, -1, 1, 2, -1, 3}));
  EXPECT_EQ(o.V, V);
  EXPECT_EQ(o.F, F);
}

TEST_F(IoTest, CrlfWorksForEveryTextFormat) {
  const Mesh m = awkward_mesh();
  for (const char* ext : {".obj", ".off", ".ply"}) {
    SCOPED_TRACE(ext);
    write_mesh(path(std::string("lf") + ext), m);
    std::ifstream in(path(std::string("lf") + ext), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const Mesh r = read_mesh(write(std::string("crlf") + ext, to_crlf(ss.str())));
    EXPECT_TRUE(bit_identical(r.V, m.V));
    EXPECT_TRUE(same_faces(r.F, m.F));
  }
}

TEST_F(IoTest, AUtf8ByteOrderMarkIsSkipped) {
  const Mesh m = awkward_mesh();
  const std::string bom = "\xEF\xBB\xBF";
  for (const char* ext : {".obj", ".off", ".ply"}) {
    SCOPED_TRACE(ext);
    write_mesh(path(std::string("plain") + ext), m);
    const std::string plain = test::slurp(path(std::string("plain") + ext));
    const Mesh r = read_mesh(write(std::string("bom") + ext, bom + plain));
    EXPECT_TRUE(bit_identical(r.V, m.V));
    EXPECT_TRUE(same_faces(r.F, m.F));
  }
  // ASCII STL (not taken for binary), and a Matrix Market file.
  const Mesh s = read_mesh(write("bom.stl", bom + "solid t\nfacet normal 0 0 1\nouter loop\n"
                                                  "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                                  "endloop\nendfacet\nendsolid t\n"));
  EXPECT_EQ(s.num_faces(), 1);
  const auto A = read_matrix_market(
      write("bom.mtx", bom + "%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 2\n"));
  EXPECT_EQ(A.coeff(0, 0), 2.0);
}

TEST_F(IoTest, OffHeaderVariants) {
  // Comments, counts on the keyword line, blank lines, trailing comments, COFF colours.
  const std::string off =
      "# leading comment\nOFF 4 2 0 # counts here\n\n0 0 0 # a comment\n1 0 0\n# inside\n1 1 0\n0 "
      "1 0\n"
      "3 0 1 2\n3 0 2 3 255 0 0\n";
  const Mesh a = read_mesh(write("variants.off", off));
  EXPECT_EQ(a.num_vertices(), 4);
  EXPECT_EQ(a.num_faces(), 2);
  const std::string coff =
      "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n";
  const Mesh c = read_mesh(write("c.off", coff));
  EXPECT_EQ(c.num_vertices(), 3);
  EXPECT_EQ(c.V(1, 0), 1.0);
}

TEST_F(IoTest, NonManifoldFacesAreKept) {
  // Three triangles on one edge: OpenMesh's PolyMesh would drop one; the reader keeps all.
  const std::string off =
      "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  const Mesh m = read_mesh(write("nm.off", off));
  EXPECT_EQ(m.num_faces(), 3);
}

TEST(IoThreads, ConcurrentReadsAgree) {
  const Mesh ref = read_mesh(data_path("bunny.off"));
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      const Mesh m = read_mesh(data_path(t % 2 ? "bunny.off" : "sphere.obj"));
      ok[t] = t % 2 ? bit_identical(m.V, ref.V) && same_faces(m.F, ref.F) : m.num_vertices() == 642;
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok, std::vector<int>(4, 1));
}

}  // namespace
}  // namespace specsimp
