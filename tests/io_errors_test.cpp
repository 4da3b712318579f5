// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mesh reading and writing on bad input: missing, malformed, truncated,
// corrupted and lying files, unwritable outputs (include/specsimp/io.h).
#include "io_test_support.h"

#include <cmath>
#include <string>

namespace specsimp {
namespace {

using namespace iotest;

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
  expect_read_error(
      write("points.ply",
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
  expect_read_error(write("bad3.obj", "v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n"),
                    "line 2: vertex 1");
}

TEST(Messages, PrintableEscapesControlBytesAndKeepsUtf8) {
  EXPECT_EQ(printable("plain text: caf\xC3\xA9 \xE2\x82\xAC"),
            "plain text: caf\xC3\xA9 \xE2\x82\xAC");
  EXPECT_EQ(printable("a\nb\tc\x1B[2J\x7F"), "a\\x0Ab\\x09c\\x1B[2J\\x7F");
  // A C1 control (U+009B, CSI), invalid and overlong sequences, a surrogate, a lone byte.
  EXPECT_EQ(printable("\xC2\x9B"
                      "1m"),
            "\\xC2\\x9B"
            "1m");
  EXPECT_EQ(printable("\xC0\xAF|\xED\xA0\x80|\xFF|\xE2\x82"),
            "\\xC0\\xAF|\\xED\\xA0\\x80|\\xFF|\\xE2\\x82");
  EXPECT_EQ(printable(std::string("nul\0x", 5)), "nul\\x00x");
}

TEST_F(IoTest, QuotedTokensAreEscaped) {
  // A token that would retitle and clear the terminal.
  const std::string p =
      write("ansi.obj", "v 0 0 0\nv 1 0 0\nv 0 1 \x1B]0;PWNED\a\x1B[2J\nf 1 2 3\n");
  try {
    read_mesh(p);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'\\x1B]0;PWNED\\x07\\x1B[2J'"), std::string::npos) << what;
    EXPECT_EQ(what.find('\x1B'), std::string::npos) << what;
  }
}

TEST_F(IoTest, NonFiniteCoordinates) {
  expect_read_error(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "vertex 1");
  expect_read_error(write("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"), "vertex 2");
  expect_read_error(
      write("nan.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 NaN\n0 1 0\n3 0 1 2\n"),
      "vertex 1");
  // Any finite double is a coordinate (the simplifier refuses what it cannot normalise).
  EXPECT_EQ(read_mesh(write("huge.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n")).V(1, 0),
            1e300);
  expect_read_error(write("overflow.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n"), "vertex 1");
  // Binary: NaN bit patterns.
  Mesh m = test::tetrahedron();
  m.V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_read_error(write("nan.stl", binary_stl(m)), "non-finite");
  const float inf = std::numeric_limits<float>::infinity();
  const std::string s =
      binary_triangle_ply("int", {0, 0.5f, 1, 1.5f, inf, 2.5f, 3, 3.5f, 4}, {0, 1, 2});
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
  expect_read_error(
      write("oor.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1000000\n"),
      "vertex 1000000");
  const std::string s =
      binary_triangle_ply("uint", {0, 0.5f, 1, 1.5f, 2, 2.5f, 3, 3.5f, 4}, {0, 1, 0xfffffff0u});
  expect_read_error(write("oor_bin.ply", s), "refers to vertex");
}

TEST_F(IoTest, DegenerateFaces) {
  expect_read_error(write("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "at least 3");
  expect_read_error(write("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), "fewer than 3");
  expect_read_error(write("rep.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"), "twice");
  expect_read_error(write("rep.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -2\n"), "twice");
  expect_read_error(write("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"),
                    "fewer than 4");
}

// One polygon of 200,000 corners: read in linear-log time (a pairwise check of distinct
// corners took minutes from 10^5 corners); a repeated corner is named as for a triangle.
TEST_F(IoTest, LongPolygonsAreReadAndTheirRepeatedCornersNamed) {
  const int n = 200000;
  std::string off = "OFF\n" + std::to_string(n) + " 1 0\n";
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    off += std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  std::string face = std::to_string(n);
  for (int i = 0; i < n; ++i) face += " " + std::to_string(i);
  const Mesh m = read_mesh(write("long.off", off + face + "\n"));
  EXPECT_EQ(m.num_faces(), n - 2);
  // Corners 7 and 150000 repeat vertices 5 and 3: the first repeat in the list is named.
  std::string twice = std::to_string(n);
  for (int i = 0; i < n; ++i) twice += " " + std::to_string(i == 7 ? 5 : i == 150000 ? 3 : i);
  expect_read_error(write("long_twice.off", off + twice + "\n"), "uses vertex 5 twice");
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
  expect_read_error(
      write("hugeascii.ply",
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
  expect_read_error(
      write("trunc.ply",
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
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(m.num_vertices()) +
        "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
        std::to_string(m.num_faces()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    for (Index i = 0; i < m.num_vertices(); ++i)
      for (int k = 0; k < 3; ++k) put_f32(s, static_cast<float>(m.V(i, k)));
    for (Index f = 0; f < m.num_faces(); ++f) {
      s += '\3';
      for (int k = 0; k < 3; ++k) put_u32(s, static_cast<std::uint32_t>(m.F(f, k)));
    }
    files.emplace_back(".ply", s);
  }
  std::mt19937 rng(1234);
  const char alphabet[] =
      "0123456789 -+.eE\n\r#/\x01\xff"
      "nanif";
  for (const auto& [ext, bytes] : files)
    for (int trial = 0; trial < 150; ++trial) {
      std::string b = bytes;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % b.size();
        switch (rng() % 3) {
          case 0:
            b[at] = alphabet[rng() % (sizeof alphabet - 1)];
            break;
          case 1:
            b.erase(at, 1 + rng() % 8);
            break;
          default:
            b.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]);
            break;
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
      {"p5.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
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
  for (const char* p :
       {"/nonexistent/dir/x.obj", "/nonexistent/dir/x.off", "/nonexistent/dir/x.ply"}) {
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

// Fuzz finding (fuzz/corpus/fuzz_read_off/oom-face-colour.off): a face colour that
// overflows an int made OpenMesh's OFF reader allocate without bound. Colours are
// ignored now.
TEST_F(IoTest, OffFaceColourOverflowingAnIntIsIgnored) {
  const Mesh m = read_mesh(
      write("colour.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 5555555555555555555555\n"));
  EXPECT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

}  // namespace
}  // namespace specsimp
