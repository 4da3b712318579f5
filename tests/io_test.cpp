// Tests of mesh and Matrix Market reading/writing (include/specsimp/io.h).
#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

namespace fs = std::filesystem;
using test::data_path;

/// A fresh temporary directory per test, removed afterwards.
class IoTest : public test::TempDirTest {
 protected:
  /// Names of the files in the temporary directory.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }
};

/// True if every coordinate has the same bits (so -0.0 != 0.0 and denormals count).
bool bit_identical(const MatrixX3d& a, const MatrixX3d& b) {
  if (a.rows() != b.rows()) return false;
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_faces(const MatrixX3i& a, const MatrixX3i& b) {
  return a.rows() == b.rows() && (a.rows() == 0 || a == b);
}

/// A mesh whose coordinates need all 17 digits, plus awkward values.
Mesh awkward_mesh() {
  Mesh m = test::icosphere(2, 1.0 / 3.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) = m.V(i, k) * std::exp(jitter(rng)) + jitter(rng) / 7.0;
  m.V.row(0) << -0.0, 5e-324, 1e-310;                 // negative zero and denormals
  m.V.row(1) << 3.0e38, -2.5e-300, 0.1;               // near float max, tiny
  m.V.row(2) << 1.0 / 3.0, -123456789.123456789, 1e-17;
  return m;
}

std::string to_crlf(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_f32(std::string& s, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(s, u);
}
void put_f64_be(std::string& s, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  for (int i = 7; i >= 0; --i) s += static_cast<char>((u >> (8 * i)) & 0xff);
}
void put_u32_be(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

/// Binary STL of the mesh's triangles (positions rounded to float).
std::string binary_stl(const Mesh& m) {
  std::string s(80, ' ');
  s.replace(0, 5, "solid");  // binary files may start with "solid" too
  put_u32(s, static_cast<std::uint32_t>(m.num_faces()));
  for (Index f = 0; f < m.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) put_f32(s, 0.0f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put_f32(s, static_cast<float>(m.V(m.F(f, c), k)));
    s += std::string(2, '\0');
  }
  return s;
}

std::string ascii_stl(const Mesh& m) {
  std::ostringstream os;
  os.precision(9);
  os << "solid test object\n";
  for (Index f = 0; f < m.num_faces(); ++f) {
    os << "  facet normal 0 0 0\n    outer loop\n";
    for (int c = 0; c < 3; ++c)
      os << "      vertex " << static_cast<float>(m.V(m.F(f, c), 0)) << " "
         << static_cast<float>(m.V(m.F(f, c), 1)) << " " << static_cast<float>(m.V(m.F(f, c), 2))
         << "\n";
    os << "    endloop\n  endfacet\n";
  }
  os << "endsolid test object\n";
  return os.str();
}

/// Checks that an STL read of `m` gives the same triangles at float precision (binary
/// STL stores floats; ASCII STL's decimals are read exactly, so they round to the floats).
void expect_same_triangles_as_float(const Mesh& read, const Mesh& m) {
  ASSERT_EQ(read.num_faces(), m.num_faces());
  EXPECT_EQ(read.num_vertices(), m.num_vertices());  // duplicates merged
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(static_cast<float>(read.V(read.F(f, c), k)), static_cast<float>(m.V(m.F(f, c), k)));
}

/// Expects read_mesh to throw InputError whose message contains `needle`.
void expect_read_error(const std::string& p, const std::string& needle) {
  try {
    read_mesh(p);
    ADD_FAILURE() << "no exception for " << p;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << "message: " << what;
    EXPECT_NE(what.find(p), std::string::npos) << "message does not name the file: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << p << ": " << e.what();
  }
}

// ---------------------------------------------------------------------------------------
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
  const std::string tmp = (fs::temp_directory_path() / ("specsimp_lf_" + std::to_string(::getpid()) + ".off")).string();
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
  for (const auto& [name, bytes] :
       {std::pair<std::string, std::string>{"b.stl", binary_stl(m)}, {"a.stl", ascii_stl(m)},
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
  expect_read_error(write("noprops.ply",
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
        {"poly.off", "OFF\n7 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0.5 0\n2 1 0\n"
                     "4 0 1 2 3\n5 1 4 5 6 2\n"},
        {"poly.ply", "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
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
  const std::string obj = "v 0 0 0\nv 9 9 9\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\nv 8 8 8\nv 1 1 0\nf 3 6 4\n";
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

TEST_F(IoTest, OffHeaderVariants) {
  // Comments, counts on the keyword line, blank lines, trailing comments, COFF colours.
  const std::string off =
      "# leading comment\nOFF 4 2 0 # counts here\n\n0 0 0 # a comment\n1 0 0\n# inside\n1 1 0\n0 1 0\n"
      "3 0 1 2\n3 0 2 3 255 0 0\n";
  const Mesh a = read_mesh(write("variants.off", off));
  EXPECT_EQ(a.num_vertices(), 4);
  EXPECT_EQ(a.num_faces(), 2);
  const std::string coff = "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n";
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

// ---------------------------------------------------------------------------------------
// Errors while reading
// ---------------------------------------------------------------------------------------

TEST_F(IoTest, MissingFile) {
  EXPECT_THROW(read_mesh(path("nope.obj")), InputError);
  expect_read_error(path("nope.off"), "No such file");
  fs::create_directory(path("dir.obj"));
  expect_read_error(path("dir.obj"), "directory");
}

TEST_F(IoTest, UnknownExtension) {
  const std::string p = write("mesh.xyz", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  try {
    read_mesh(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              p + ": unknown mesh format '.xyz' (expected .obj, .off, .ply or .stl)");
  }
  expect_read_error(write("noext", "x"), "unknown mesh format ''");
  expect_read_error(write("mesh.off.gz", "x"), "unknown mesh format '.gz'");
}

TEST_F(IoTest, EmptyAndBlankFiles) {
  for (const char* ext : {".obj", ".off", ".ply", ".stl"}) {
    SCOPED_TRACE(ext);
    expect_read_error(write(std::string("empty") + ext, ""), "empty");
    EXPECT_THROW(read_mesh(write(std::string("blank") + ext, " \n\r\n\t\n")), InputError);
  }
}

TEST_F(IoTest, NoFaces) {
  expect_read_error(write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no faces");
  expect_read_error(write("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no faces");
  expect_read_error(write("points.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n0 0 0\n"),
                    "no faces");
  expect_read_error(write("empty.stl", "solid x\nendsolid x\n"), "no faces");
}

TEST_F(IoTest, GarbageText) {
  const std::string garbage = "this is not a mesh\n\x01\x02\x03 at all {}[]\n12 abc\n";
  for (const char* ext : {".obj", ".off", ".ply", ".stl"}) {
    SCOPED_TRACE(ext);
    EXPECT_THROW(read_mesh(write(std::string("garbage") + ext, garbage)), InputError);
  }
  expect_read_error(write("bad.off", "OFF\nthree 1 0\n"), "line 2");
  expect_read_error(write("bad2.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), "line 4");
  expect_read_error(write("bad3.obj", "v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n"), "line 2: vertex 1");
}

TEST_F(IoTest, NonFiniteCoordinates) {
  expect_read_error(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "vertex 1");
  expect_read_error(write("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"), "vertex 2");
  expect_read_error(write("nan.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 NaN\n0 1 0\n3 0 1 2\n"),
                    "vertex 1");
  // Any finite double is a coordinate (the simplifier refuses what it cannot normalise).
  EXPECT_EQ(read_mesh(write("huge.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n")).V(1, 0), 1e300);
  expect_read_error(write("overflow.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n"), "vertex 1");
  // Binary: NaN bit patterns.
  Mesh m = test::tetrahedron();
  m.V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_read_error(write("nan.stl", binary_stl(m)), "non-finite");
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put_f32(s, i == 4 ? std::numeric_limits<float>::infinity() : 0.5f * i);
  s += '\3';
  for (int k = 0; k < 3; ++k) put_u32(s, static_cast<std::uint32_t>(k));
  expect_read_error(write("inf.ply", s), "vertex 1");
}

TEST_F(IoTest, FaceIndicesOutOfRange) {
  expect_read_error(write("oor.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "vertex 3");
  expect_read_error(write("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "vertex -1");
  expect_read_error(write("oor.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "vertex 4");
  expect_read_error(write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "vertex 0");
  expect_read_error(write("rel.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"), "line 3");
  expect_read_error(write("big.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"),
                    "line 4");
  expect_read_error(write("oor.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1000000\n"),
                    "vertex 1000000");
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put_f32(s, 0.5f * i);
  s += '\3';
  put_u32(s, 0);
  put_u32(s, 1);
  put_u32(s, 0xfffffff0u);
  expect_read_error(write("oor_bin.ply", s), "refers to vertex");
}

TEST_F(IoTest, DegenerateFaces) {
  expect_read_error(write("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "at least 3");
  expect_read_error(write("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), "fewer than 3");
  expect_read_error(write("rep.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"), "twice");
  expect_read_error(write("rep.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -2\n"), "twice");
  expect_read_error(write("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"), "fewer than 4");
}

TEST_F(IoTest, HeaderClaimingTooMuch) {
  expect_read_error(write("huge.off", "OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                    "header claims 1000000000 vertices but the file is only");
  expect_read_error(write("hugef.off", "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                    "header claims 1000000000 faces");
  expect_read_error(write("huge.ply",
                          "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                          "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n0000000000000"),
                    "header claims 1000000000 vertices");
  expect_read_error(write("hugeascii.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 4000000000\n"
                          "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"),
                    "header claims 4000000000 faces");
  // A binary face list whose length needs more bytes than the file has.
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put_f32(s, 0.5f * i);
  put_u32(s, 0xffffffffu);
  put_u32(s, 0);
  expect_read_error(write("longlist.ply", s), "file ends");
  // Binary STL whose triangle count does not match the size.
  std::string stl(80, 'x');
  put_u32(stl, 1000000000u);
  stl += std::string(50, '\0');
  expect_read_error(write("huge.stl", stl), "claims 1000000000 triangles");
}

TEST_F(IoTest, TruncatedFiles) {
  expect_read_error(write("trunc.off", "OFF\n3 5 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                    "1 of 5 faces");
  expect_read_error(write("trunc.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                    "file ends");
  expect_read_error(write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"), "end_header");
  expect_read_error(write("binary.off", "OFF BINARY\n\0\0\0\3"), "binary OFF");
}

/// read_mesh on `bytes` either returns a consistent mesh or throws InputError.
void expect_mesh_or_input_error(const std::string& p) {
  try {
    const Mesh m = read_mesh(p);
    EXPECT_GT(m.num_faces(), 0);
    EXPECT_TRUE(m.V.allFinite());
    if (m.num_faces() > 0) {
      EXPECT_GE(m.F.minCoeff(), 0);
      EXPECT_LT(m.F.maxCoeff(), m.num_vertices());
    }
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception: " << e.what();
  }
}

TEST_F(IoTest, EveryPrefixOfAValidFileIsHandled) {
  const Mesh m = test::tetrahedron();
  for (const char* ext : {".obj", ".off", ".ply"}) write_mesh(path(std::string("full") + ext), m);
  std::vector<std::pair<std::string, std::string>> files;
  for (const char* ext : {".obj", ".off", ".ply"}) {
    std::ifstream in(path(std::string("full") + ext), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    files.emplace_back(ext, ss.str());
  }
  files.emplace_back(".stl", binary_stl(m));
  files.emplace_back(".stl", ascii_stl(m));
  for (const auto& [ext, bytes] : files)
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      SCOPED_TRACE(ext + " prefix " + std::to_string(n));
      expect_mesh_or_input_error(write("prefix" + ext, bytes.substr(0, n)));
    }
}

TEST_F(IoTest, RandomCorruptionNeverCrashes) {
  const Mesh m = test::icosphere(1);
  std::vector<std::pair<std::string, std::string>> files;
  for (const char* ext : {".obj", ".off", ".ply"}) {
    write_mesh(path(std::string("full") + ext), m);
    std::ifstream in(path(std::string("full") + ext), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    files.emplace_back(ext, ss.str());
  }
  files.emplace_back(".stl", binary_stl(m));
  files.emplace_back(".stl", ascii_stl(m));
  {  // binary PLY
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(m.num_vertices()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(m.num_faces()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
    for (Index i = 0; i < m.num_vertices(); ++i)
      for (int k = 0; k < 3; ++k) put_f32(s, static_cast<float>(m.V(i, k)));
    for (Index f = 0; f < m.num_faces(); ++f) {
      s += '\3';
      for (int k = 0; k < 3; ++k) put_u32(s, static_cast<std::uint32_t>(m.F(f, k)));
    }
    files.emplace_back(".ply", s);
  }
  std::mt19937 rng(1234);
  const char alphabet[] = "0123456789 -+.eE\n\r#/\x01\xff" "nanif";
  for (const auto& [ext, bytes] : files)
    for (int trial = 0; trial < 150; ++trial) {
      std::string b = bytes;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % b.size();
        switch (rng() % 3) {
          case 0: b[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
          case 1: b.erase(at, 1 + rng() % 8); break;
          default: b.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        }
        if (b.empty()) b = "x";
      }
      SCOPED_TRACE(ext + " trial " + std::to_string(trial));
      expect_mesh_or_input_error(write("fuzz" + ext, b));
    }
}

TEST_F(IoTest, ReadingNeverPrints) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"p1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nmtllib missing.mtl\nusemtl nothing\nf 1 2 3\n"},
      {"p2.ply", "garbage"},
      {"p3.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"p4.stl", "solid\nendsolid\n"},
      // OpenMesh warns about the edge element and the missing material file.
      {"p5.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0 1\n"}};
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  for (const auto& [name, text] : cases) {
    try {
      read_mesh(write(name, text));
    } catch (const InputError&) {
    }
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

// ---------------------------------------------------------------------------------------
// Errors while writing
// ---------------------------------------------------------------------------------------

TEST_F(IoTest, WriteToUnwritablePath) {
  const Mesh m = test::tetrahedron();
  for (const char* p : {"/nonexistent/dir/x.obj", "/nonexistent/dir/x.off", "/nonexistent/dir/x.ply"}) {
    try {
      write_mesh(p, m);
      ADD_FAILURE() << "no exception for " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("cannot write ") + p + ": no such directory");
    }
    EXPECT_FALSE(fs::exists(p));
  }
  EXPECT_FALSE(fs::exists("/nonexistent"));
}

TEST_F(IoTest, WriteOverADirectoryLeavesNoTemporary) {
  fs::create_directory(path("target.obj"));
  EXPECT_THROW(write_mesh(path("target.obj"), test::tetrahedron()), InputError);
  EXPECT_EQ(files(), std::vector<std::string>{"target.obj"});
  EXPECT_TRUE(fs::is_directory(path("target.obj")));
}

TEST_F(IoTest, WriteReplacesAndLeavesNoTemporary) {
  write_file_atomic(path("f.txt"), "old contents");
  write_mesh(path("f.obj"), test::tetrahedron());
  write_mesh(path("f.obj"), test::icosphere(1));
  write_file_atomic(path("f.txt"), "new");
  std::vector<std::string> names = files();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"f.obj", "f.txt"}));
  EXPECT_EQ(read_mesh(path("f.obj")).num_vertices(), 42);
  std::ifstream in(path("f.txt"));
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "new");
}

TEST_F(IoTest, WriteRejectsBadInput) {
  const Mesh m = test::tetrahedron();
  EXPECT_THROW(write_mesh(path("x.stl"), m), InputError);
  EXPECT_THROW(write_mesh(path("x"), m), InputError);
  Mesh bad = m;
  bad.F(1, 2) = 4;
  EXPECT_THROW(write_mesh(path("bad.obj"), bad), InputError);
  Mesh nan = m;
  nan.V(0, 0) = std::nan("");
  EXPECT_THROW(write_mesh(path("nan.off"), nan), InputError);
  EXPECT_TRUE(files().empty());
}

// ---------------------------------------------------------------------------------------
// Matrix Market
// ---------------------------------------------------------------------------------------

Eigen::SparseMatrix<double> random_sparse(int rows, int cols, int entries, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int e = 0; e < entries; ++e)
    t.emplace_back(static_cast<int>(rng() % rows), static_cast<int>(rng() % cols),
                   value(rng) / 3.0 * std::pow(10.0, static_cast<int>(rng() % 40) - 20));
  Eigen::SparseMatrix<double> A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// Exact equality of size, pattern and values.
void expect_same_sparse(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.nonZeros(), b.nonZeros());
  Eigen::SparseMatrix<double> ca = a, cb = b;
  ca.makeCompressed();
  cb.makeCompressed();
  for (Eigen::Index j = 0; j < ca.outerSize(); ++j) {
    Eigen::SparseMatrix<double>::InnerIterator ia(ca, j), ib(cb, j);
    for (; ia && ib; ++ia, ++ib) {
      EXPECT_EQ(ia.row(), ib.row());
      EXPECT_EQ(std::memcmp(&ia.valueRef(), &ib.valueRef(), sizeof(double)), 0)
          << ia.value() << " vs " << ib.value();
    }
    EXPECT_FALSE(ia);
    EXPECT_FALSE(ib);
  }
}

TEST_F(IoTest, MatrixMarketRoundTripIsExact) {
  Eigen::SparseMatrix<double> A = random_sparse(37, 211, 900, 7);
  A.coeffRef(0, 0) = 0.1;
  A.coeffRef(36, 210) = 5e-324;
  A.coeffRef(1, 2) = -0.0;
  A.coeffRef(2, 3) = 0.0;  // an explicit zero stays stored
  write_matrix_market(path("a.mtx"), A);
  expect_same_sparse(read_matrix_market(path("a.mtx")), A);

  std::ifstream in(path("a.mtx"));
  std::string banner;
  std::getline(in, banner);
  EXPECT_EQ(banner, "%%MatrixMarket matrix coordinate real general");

  // Uncompressed input and empty matrices.
  Eigen::SparseMatrix<double> U(5, 3);
  U.insert(4, 2) = 2.5;
  U.insert(0, 0) = 1.0;
  write_matrix_market(path("u.mtx"), U);
  expect_same_sparse(read_matrix_market(path("u.mtx")), U);
  for (auto [r, c] : {std::pair<int, int>{0, 0}, {3, 4}}) {
    Eigen::SparseMatrix<double> E(r, c);
    write_matrix_market(path("e.mtx"), E);
    expect_same_sparse(read_matrix_market(path("e.mtx")), E);
  }
  EXPECT_EQ(files().size(), 3u);
}

TEST_F(IoTest, MatrixMarketSymmetricCommentsCrlfIntegerDuplicates) {
  const std::string sym =
      "%%MatrixMarket matrix coordinate real symmetric\r\n% a comment\r\n%\r\n\r\n3 3 4\r\n"
      "1 1 2.0\r\n2 1 -1\r\n% comment among entries\r\n3 2 +0.5e1\r\n3 3 4\r\n";
  const Eigen::SparseMatrix<double> S = read_matrix_market(write("s.mtx", sym));
  Eigen::MatrixXd expected(3, 3);
  expected << 2, -1, 0, -1, 0, 5, 0, 5, 4;
  EXPECT_EQ(Eigen::MatrixXd(S), expected);

  const std::string integer =
      "%%matrixmarket MATRIX Coordinate integer General\n2 2 3\n1 2 3\n1 2 4\n2 1 -7\n";
  const Eigen::SparseMatrix<double> I = read_matrix_market(write("i.mtx", integer));
  EXPECT_EQ(I.coeff(0, 1), 7.0);  // duplicates are summed
  EXPECT_EQ(I.coeff(1, 0), -7.0);
}

/// Expects read_matrix_market to throw InputError whose message contains `needle`.
void expect_mm_error(const std::string& p, const std::string& needle) {
  try {
    read_matrix_market(p);
    ADD_FAILURE() << "no exception for " << p;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << "message: " << what;
    EXPECT_NE(what.find(p), std::string::npos) << "message does not name the file: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

TEST_F(IoTest, MatrixMarketMalformed) {
  const std::string banner = "%%MatrixMarket matrix coordinate real general\n";
  expect_mm_error(path("missing.mtx"), "No such file");
  expect_mm_error(write("empty.mtx", ""), "empty");
  expect_mm_error(write("nobanner.mtx", "3 3 1\n1 1 1\n"), "line 1");
  expect_mm_error(write("array.mtx", "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n"),
                  "array");
  expect_mm_error(write("complex.mtx", "%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n"),
                  "complex");
  expect_mm_error(write("pattern.mtx", "%%MatrixMarket matrix coordinate pattern general\n1 1 1\n1 1\n"),
                  "pattern");
  expect_mm_error(write("skew.mtx", "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n2 1 1\n"),
                  "skew");
  expect_mm_error(write("nosize.mtx", banner + "% only a comment\n"), "size line");
  expect_mm_error(write("badsize.mtx", banner + "3 3\n"), "line 2");
  expect_mm_error(write("negsize.mtx", banner + "-3 3 0\n"), "line 2");
  expect_mm_error(write("row0.mtx", banner + "3 3 1\n0 1 1.0\n"), "line 3");
  expect_mm_error(write("rowbig.mtx", banner + "3 3 2\n1 1 1\n4 1 1.0\n"), "line 4");
  expect_mm_error(write("colbig.mtx", banner + "3 3 1\n1 9 1.0\n"), "outside");
  expect_mm_error(write("few.mtx", banner + "3 3 3\n1 1 1\n2 2 2\n"), "2 of 3 entries");
  expect_mm_error(write("many.mtx", banner + "3 3 1\n1 1 1\n2 2 2\n"), "line 4");
  expect_mm_error(write("nan.mtx", banner + "3 3 1\n1 1 nan\n"), "line 3");
  expect_mm_error(write("garbage.mtx", banner + "3 3 1\n1 1 x\n"), "line 3");
  expect_mm_error(write("extra.mtx", banner + "3 3 1\n1 1 1 1\n"), "line 3");
  expect_mm_error(write("upper.mtx", "%%MatrixMarket matrix coordinate real symmetric\n3 3 1\n1 2 1\n"),
                  "above the diagonal");
  expect_mm_error(write("nonsquare.mtx", "%%MatrixMarket matrix coordinate real symmetric\n3 2 0\n"),
                  "square");
  expect_mm_error(write("huge.mtx", banner + "10 10 1000000000\n1 1 1\n"), "1000000000");
  expect_mm_error(write("cells.mtx", banner + "2 2 5\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n"), "cells");
}

TEST_F(IoTest, MatrixMarketWriteErrors) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1.0;
  EXPECT_THROW(write_matrix_market("/nonexistent/dir/a.mtx", A), InputError);
  A.coeffRef(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_matrix_market(path("inf.mtx"), A), InputError);
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace specsimp

namespace specsimp {
namespace {

// Fuzz finding (fuzz/corpus/fuzz_read_off/oom-face-colour.off): a face colour that
// overflows an int made OpenMesh's OFF reader allocate without bound. Colours are
// ignored now.
TEST_F(IoTest, OffFaceColourOverflowingAnIntIsIgnored) {
  const Mesh m = read_mesh(write("colour.off",
                                 "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 5555555555555555555555\n"));
  EXPECT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

}  // namespace
}  // namespace specsimp

namespace specsimp {
namespace {

// Fuzz finding (fuzz/corpus/fuzz_read_mtx/oom-columns.mtx): an empty matrix claiming
// 2 x 10^9 columns allocated 8 GB of column indices; rows likewise.
TEST_F(IoTest, MatrixMarketClaimingHugeColumnsIsRefused) {
  EXPECT_THROW(read_matrix_market(write("cols.mtx",
                                        "%%MatrixMarket matrix coordinate real general\n"
                                        "2 2000000000 0\n")),
               InputError);
  // fuzz/corpus/fuzz_read_mtx/slow-rows.mtx: 1.7 x 10^8 rows took seconds to assemble.
  EXPECT_THROW(read_matrix_market(write("rows.mtx",
                                        "%%MatrixMarket matrix coordinate integer general\n"
                                        "166666666 2 0\n")),
               InputError);
  const auto A = read_matrix_market(
      write("ok.mtx", "%%MatrixMarket matrix coordinate real general\n2 1000 0\n"));
  EXPECT_EQ(A.cols(), 1000);
}

}  // namespace
}  // namespace specsimp
