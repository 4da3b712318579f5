// SPDX-License-Identifier: GPL-3.0-or-later
// Per-vertex attributes: read from PLY and OBJ, renumbered with the repairs, carried
// through P with each kind's rule, written back in the same format, and the CLI's
// --attributes.
#include <specsimp/attributes.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>

#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <string>
#include <vector>

#include "cli_run.h"
#include "temp_dir.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

using test::run_cli;

/// The linear field f(x, y, z) = a x + b y + c z + d of the tests.
const Eigen::Vector3d kGradient(0.75, -2.0, 1.5);
constexpr double kOffset = 0.25;

double linear_field(const Eigen::Vector3d& p) { return kGradient.dot(p) + kOffset; }

/// The face records of an ASCII PLY of `mesh`.
std::string ply_faces(const Mesh& mesh) {
  std::string s;
  for (Index f = 0; f < mesh.num_faces(); ++f)
    s += "3 " + std::to_string(mesh.F(f, 0)) + " " + std::to_string(mesh.F(f, 1)) + " " +
         std::to_string(mesh.F(f, 2)) + "\n";
  return s;
}

/// An ASCII PLY of `mesh` with uchar colours, float normals, a float scalar, an int label
/// and the double linear field.
std::string colored_ply(const Mesh& mesh) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(mesh.num_vertices()) +
                  "\nproperty double x\nproperty double y\nproperty double z\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                  "property float nx\nproperty float ny\nproperty float nz\n"
                  "property float quality\nproperty int label\nproperty double f\n"
                  "element face " +
                  std::to_string(mesh.num_faces()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  char line[400];
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    const Eigen::Vector3d n = p.normalized();
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %d %d %d %.9g %.9g %.9g %.9g %d %.17g\n",
                  p.x(), p.y(), p.z(), (v * 37) % 256, 255 - (v * 11) % 256, v % 2 ? 255 : 0, n.x(),
                  n.y(), n.z(), 0.5 + p.z(), v % 5 - 2, linear_field(p));
    s += line;
  }
  return s + ply_faces(mesh);
}

SimplifyJobOptions quick_job(Index target) {
  SimplifyJobOptions job;
  job.simplify.target_vertices = target;
  job.simplify.threads = 1;
  job.evaluate = false;
  return job;
}

class Attributes : public test::TempDirTest {};

TEST_F(Attributes, PlyPropertiesAreGroupedAndTyped) {
  MeshAttributes a;
  const Mesh m = read_mesh_with_attributes(write("c.ply", colored_ply(test::icosphere(1))), &a);
  ASSERT_EQ(a.vertex.size(), 5u);
  EXPECT_TRUE(a.dropped.empty());
  const char* names[] = {"color", "normal", "quality", "label", "f"};
  const AttributeKind kinds[] = {AttributeKind::Color, AttributeKind::Normal, AttributeKind::Scalar,
                                 AttributeKind::Scalar, AttributeKind::Scalar};
  const ScalarType types[] = {ScalarType::UInt8, ScalarType::Float32, ScalarType::Float32,
                              ScalarType::Int32, ScalarType::Float64};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(a.vertex[i].name, names[i]);
    EXPECT_EQ(a.vertex[i].kind, kinds[i]);
    EXPECT_EQ(a.vertex[i].type, types[i]);
    EXPECT_EQ(a.vertex[i].values.rows(), m.num_vertices());
  }
  EXPECT_EQ(a.find("color")->columns, (std::vector<std::string>{"red", "green", "blue"}));
  EXPECT_EQ(a.find("color")->values(1, 0), 37);
}

TEST_F(Attributes, CarriedThroughPAndWrittenBackWithTheSameProperties) {
  const Mesh sphere = test::icosphere(3);
  const std::string in = write("c.ply", colored_ply(sphere));
  MeshAttributes a;
  Mesh input = read_mesh_with_attributes(in, &a);
  const SimplifyJobResult job = run_simplify_job(input, quick_job(120), a);
  const Mesh& out = job.result.mesh;
  const Eigen::SparseMatrix<double>& P = job.result.P;
  ASSERT_EQ(job.attributes.vertex.size(), 5u);
  for (const VertexAttribute& b : job.attributes.vertex)
    ASSERT_EQ(b.values.rows(), out.num_vertices()) << b.name;

  // The double field is exactly P f, and f at P's combination of the input positions.
  const Eigen::MatrixXd Pf = P * a.find("f")->values;
  EXPECT_EQ(job.attributes.find("f")->values, Pf);
  const Eigen::MatrixXd PV = P * Eigen::MatrixXd(input.V);
  for (Index v = 0; v < out.num_vertices(); ++v)
    EXPECT_NEAR(Pf(v, 0), linear_field(PV.row(v).transpose()), 1e-12);
  // Colours are integers in range, labels integers, normals of unit length, floats floats.
  for (double c : job.attributes.find("color")->values.reshaped()) {
    EXPECT_EQ(c, std::round(c));
    EXPECT_GE(c, 0);
    EXPECT_LE(c, 255);
  }
  for (double l : job.attributes.find("label")->values.reshaped()) {
    EXPECT_EQ(l, std::round(l));
    EXPECT_GE(l, -2);
    EXPECT_LE(l, 2);
  }
  const Eigen::MatrixXd& N = job.attributes.find("normal")->values;
  for (Index v = 0; v < out.num_vertices(); ++v) EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-6);
  for (double q : job.attributes.find("quality")->values.reshaped())
    EXPECT_EQ(q, static_cast<double>(static_cast<float>(q)));

  // Written back: the same property names and types; read again: the same values.
  const std::string written = path("out.ply");
  write_mesh(written, out, job.attributes);
  const std::string text = test::slurp(written);
  for (const char* line :
       {"property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float nx\n"
        "property float ny\nproperty float nz\nproperty float quality\nproperty int label\n"
        "property double f\n"})
    EXPECT_NE(text.find(line), std::string::npos) << text.substr(0, 600);
  MeshAttributes again;
  read_mesh_with_attributes(written, &again);
  ASSERT_EQ(again.vertex.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(again.vertex[i].name, job.attributes.vertex[i].name);
    EXPECT_EQ(again.vertex[i].type, job.attributes.vertex[i].type);
    EXPECT_EQ(again.vertex[i].values, job.attributes.vertex[i].values) << again.vertex[i].name;
  }
}

TEST_F(Attributes, TransferRules) {
  // Two output vertices from three inputs; the second row sums to 1.2 to test the clamps.
  Eigen::SparseMatrix<double> P(2, 3);
  P.insert(0, 0) = 0.7;
  P.insert(0, 1) = 0.3;
  P.insert(1, 1) = 0.6;
  P.insert(1, 2) = 0.6;
  MeshAttributes a;
  auto add = [&](const char* name, AttributeKind kind, ScalarType type, Eigen::MatrixXd values) {
    a.vertex.push_back({name, kind, type, {}, std::move(values)});
  };
  add("color", AttributeKind::Color, ScalarType::UInt8,
      (Eigen::MatrixXd(3, 3) << 255, 0, 10, 0, 255, 10, 0, 255, 10).finished());
  add("rgb", AttributeKind::Color, ScalarType::Float32,
      (Eigen::MatrixXd(3, 3) << 1, 0, 0.5, 0, 1, 0.5, 0, 1, 0.5).finished());
  add("normal", AttributeKind::Normal, ScalarType::Float64,
      (Eigen::MatrixXd(3, 3) << 1, 0, 0, 0, 1, 0, 0, 1, 0).finished());
  add("label", AttributeKind::Scalar, ScalarType::Int8,
      (Eigen::MatrixXd(3, 1) << 10, 110, 120).finished());
  const MeshAttributes b = transfer_attributes(a, P);
  EXPECT_EQ(b.find("color")->values, (Eigen::MatrixXd(2, 3) << std::nearbyint(0.7 * 255),
                                      std::nearbyint(0.3 * 255), 10, 0, 255, 12)
                                         .finished());
  const Eigen::MatrixXd& rgb = b.find("rgb")->values;
  EXPECT_FLOAT_EQ(rgb(0, 0), 0.7f);
  EXPECT_EQ(rgb(1, 1), 1.0);  // 1.2 clamped
  EXPECT_FLOAT_EQ(rgb(1, 2), 0.6f);
  EXPECT_NEAR(b.find("normal")->values.row(0).norm(), 1.0, 1e-15);
  EXPECT_NEAR(b.find("normal")->values(0, 0), 0.7 / std::hypot(0.7, 0.3), 1e-15);
  EXPECT_EQ(b.find("label")->values, (Eigen::MatrixXd(2, 1) << 40, 127).finished());  // 138: 127
  // P of another mesh is refused.
  EXPECT_THROW(transfer_attributes(a, Eigen::SparseMatrix<double>(2, 4)), ParameterError);
}

TEST_F(Attributes, FollowTheRepairsRenumbering) {
  // A sphere whose vertex 0 is duplicated (one face uses the copy) and an
  // unreferenced vertex after it: the reader drops the unreferenced one, the repairs merge
  // the copy into vertex 0, whose value it keeps.
  Mesh m = test::icosphere(1);
  const Index n = m.num_vertices();
  Mesh file = m;
  file.V.conservativeResize(n + 2, 3);
  file.V.row(n) = m.V.row(0);
  file.V.row(n + 1) << 5, 5, 5;
  for (Index f = 0, done = 0; f < file.num_faces() && !done; ++f)
    for (int c = 0; c < 3; ++c)
      if (file.F(f, c) == 0) file.F(f, c) = n, done = 1;
  ASSERT_TRUE((file.F.array() == n).any());
  std::string ply = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n + 2) +
                    "\nproperty double x\nproperty double y\nproperty double z\n"
                    "property int id\nelement face " +
                    std::to_string(file.num_faces()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  char line[200];
  for (Index v = 0; v < n + 2; ++v) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %d\n", file.V(v, 0), file.V(v, 1),
                  file.V(v, 2), 1000 + v);
    ply += line;
  }
  ply += ply_faces(file);
  MeshAttributes a;
  ReadInfo info;
  Mesh input = read_mesh_with_attributes(write("dup.ply", ply), &a, &info);
  ASSERT_EQ(input.num_vertices(), n + 1);
  EXPECT_EQ(a.find("id")->values(n, 0), 1000 + n);

  Mesh prepared = input;
  const Preparation p = prepare_mesh(prepared);
  ASSERT_EQ(prepared.num_vertices(), n);
  const MeshAttributes r = renumber_attributes(a, p.repair.new_to_old);
  for (Index v = 0; v < n; ++v) EXPECT_EQ(r.find("id")->values(v, 0), 1000 + v);

  // The job renumbers so too: P's columns are the prepared vertices.
  const SimplifyJobResult job = run_simplify_job(input, quick_job(20), a);
  EXPECT_EQ(job.attributes.find("id")->values.rows(), job.result.mesh.num_vertices());
  EXPECT_EQ(job.attributes.find("id")->values,
            transfer_attributes(r, job.result.P).find("id")->values);
  // A split copy (a bowtie vertex) keeps the values of the vertex it copies.
  Mesh bowtie;
  bowtie.V.resize(5, 3);
  bowtie.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  bowtie.F.resize(2, 3);
  bowtie.F << 0, 1, 2, 0, 3, 4;
  const RepairReport split = repair_mesh(bowtie);
  ASSERT_EQ(bowtie.num_vertices(), 6);
  EXPECT_EQ(split.new_to_old, (std::vector<Index>{0, 1, 2, 3, 4, 0}));
}

TEST_F(Attributes, ObjPerVertexTexcoordsAndNormalsRoundTrip) {
  const Mesh g = test::grid(4, 3);
  std::string obj;
  for (Index v = 0; v < g.num_vertices(); ++v)
    obj += "v " + std::to_string(g.V(v, 0)) + " " + std::to_string(g.V(v, 1)) + " 0\n";
  for (Index v = 0; v < g.num_vertices(); ++v)
    obj += "vt " + std::to_string(g.V(v, 0) / 4) + " " + std::to_string(g.V(v, 1) / 3) + "\n";
  for (Index v = 0; v < g.num_vertices(); ++v) obj += "vn 0 0 2\n";
  for (Index f = 0; f < g.num_faces(); ++f) {
    obj += "f";
    for (int c = 0; c < 3; ++c) {
      const std::string i = std::to_string(g.F(f, c) + 1);
      obj += " " + i + "/" + i + "/" + i;
    }
    obj += "\n";
  }
  MeshAttributes a;
  const Mesh m = read_mesh_with_attributes(write("g.obj", obj), &a);
  ASSERT_EQ(a.vertex.size(), 2u);
  EXPECT_EQ(a.vertex[0].kind, AttributeKind::TexCoord);
  EXPECT_EQ(a.vertex[0].values.cols(), 2);
  EXPECT_EQ(a.vertex[1].kind, AttributeKind::Normal);
  EXPECT_EQ(a.vertex[0].values(5, 0), g.V(5, 0) / 4);
  const std::string out = path("out.obj");
  write_mesh(out, m, a);
  EXPECT_NE(test::slurp(out).find("\nf 1/1/1 "), std::string::npos) << test::slurp(out);
  MeshAttributes again;
  const Mesh back = read_mesh_with_attributes(out, &again);
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.F, m.F);
  ASSERT_EQ(again.vertex.size(), 2u);
  EXPECT_EQ(again.vertex[0].values, a.vertex[0].values);
  EXPECT_EQ(again.vertex[1].values, a.vertex[1].values);
  // Through a simplification: texcoords interpolated, normals of unit length.
  const SimplifyJobResult job = run_simplify_job(m, quick_job(10), a);
  const VertexAttribute* normal = job.attributes.find("normal");
  ASSERT_NE(normal, nullptr);
  for (Index v = 0; v < normal->values.rows(); ++v)
    EXPECT_NEAR(normal->values.row(v).norm(), 1.0, 1e-12);
  EXPECT_EQ(job.attributes.find("texcoord")->values, job.result.P * a.find("texcoord")->values);
}

TEST_F(Attributes, ObjSeamsDropThatAttributeWithANote) {
  // Vertex 1 is paired with vt 1 in one face and vt 4 in the other: a seam.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\n"
      "f 1/1/1 2/1/1 3/3/1\nf 2/4/1 4/4/1 3/3/1\n";
  MeshAttributes a;
  read_mesh_with_attributes(write("seam.obj", obj), &a);
  ASSERT_EQ(a.vertex.size(), 1u);
  EXPECT_EQ(a.vertex[0].name, "normal");
  ASSERT_EQ(a.dropped.size(), 1u);
  EXPECT_NE(a.dropped[0].find("seam"), std::string::npos) << a.dropped[0];
  EXPECT_NE(a.dropped[0].find("v 2"), std::string::npos) << a.dropped[0];
  // Corners without a vt where others have one drop them too.
  read_mesh_with_attributes(write("some.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\n"
                                  "f 1/1 2/1 3/1\nf 2 4 3\n"),
                            &a);
  EXPECT_TRUE(a.vertex.empty());
  ASSERT_EQ(a.dropped.size(), 1u);
  // A malformed vt is an error of read_mesh_with_attributes, ignored by read_mesh.
  const std::string bad = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 zero\nf 1/1 2/1 3/1\n");
  EXPECT_NO_THROW(read_mesh(bad));
  try {
    read_mesh_with_attributes(bad, &a);
    ADD_FAILURE() << "a malformed vt reads";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 4: vt 1 has a malformed value 'zero'"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(Attributes, PlyPropertiesNotCarriedAreNoted) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float q\nproperty list uchar float junk\n"
      "property float w\nproperty float q\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 1 2 5 5 nan 1\n1 0 0 1 0 2 2\n0 1 0 1 1 5 2 3\n3 0 1 2\n";
  MeshAttributes a;
  read_mesh_with_attributes(write("n.ply", ply), &a);
  ASSERT_EQ(a.vertex.size(), 1u);
  EXPECT_EQ(a.vertex[0].name, "q");
  // The list property is not read (no note); the others are named.
  ASSERT_EQ(a.dropped.size(), 2u);
  EXPECT_NE(a.dropped[0].find("'q': a repeated name"), std::string::npos) << a.dropped[0];
  EXPECT_NE(a.dropped[1].find("'w': vertex 0 has a non-finite value"), std::string::npos)
      << a.dropped[1];
}

TEST_F(Attributes, WritingWithoutAttributesIsUnchanged) {
  const Mesh m = test::icosphere(1);
  for (const char* ext : {".obj", ".off", ".ply"})
    EXPECT_EQ(mesh_file_contents(path(std::string("m") + ext), m, MeshAttributes{}),
              mesh_file_contents(path(std::string("m") + ext), m));
  MeshAttributes a;
  a.vertex.push_back({"u", AttributeKind::Scalar, ScalarType::Float64, {}, Eigen::MatrixXd(3, 1)});
  EXPECT_THROW(mesh_file_contents(path("m.ply"), m, a), ParameterError);  // 3 rows
  EXPECT_EQ(attributes_not_written(path("m.off"), a), std::vector<std::string>{"u"});
  EXPECT_TRUE(attributes_not_written(path("m.ply"), a).empty());
}

TEST_F(Attributes, CliCarriesThemUnlessAttributesNone) {
  const std::string in = write("c.ply", colored_ply(test::icosphere(2)));
  const std::string out = path("out.ply"), plain = path("plain.ply"), off = path("out.off");
  auto r = run_cli("simplify " + in + " -o " + out + " --target 60 --no-eval -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(test::slurp(out).find("property uchar red\n"), std::string::npos);
  EXPECT_NE(test::slurp(out).find("property double f\n"), std::string::npos);
  r = run_cli("simplify " + in + " -o " + plain + " --target 60 --no-eval -q --attributes none");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::slurp(plain).find("red"), std::string::npos);
  MeshAttributes a;
  read_mesh_with_attributes(plain, &a);
  EXPECT_TRUE(a.empty());
  // An OFF output holds none (attributes_not_written() names them), without a warning.
  r = run_cli("simplify " + in + " -o " + off + " --target 60 --no-eval -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(read_mesh(off).num_vertices(), 60);
  // Malformed attribute data: one line, exit 1, no output.
  const std::string bad = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 x\nf 1/1 2/1 3/1\n");
  test::expect_one_line(run_cli("simplify " + bad + " -o " + path("bad_out.obj") + " --target 3"),
                        1, {"bad.obj", "vt 1 has a malformed value"});
  EXPECT_FALSE(std::filesystem::exists(path("bad_out.obj")));
  r = run_cli("simplify " + in + " -o " + plain + " --target 60 --attributes some");
  EXPECT_NE(r.code, 0);
}

TEST_F(Attributes, CliManyCarriesWhatTheFormatHolds) {
  const std::string in = write("c.ply", colored_ply(test::icosphere(2)));
  const std::string dir = path("many");
  auto r = run_cli("simplify " + in + " --out " + dir + " --target 60 --no-eval -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(test::slurp(dir + "/c.ply").find("property int label\n"), std::string::npos);
  r = run_cli("simplify " + in + " --out " + dir + "/obj --format obj --target 60 --no-eval -q");
  ASSERT_EQ(r.code, 0) << r.err;
  // OBJ holds the normal (vn) only.
  EXPECT_EQ(r.err, "");
  MeshAttributes a;
  read_mesh_with_attributes(dir + "/obj/c.obj", &a);
  ASSERT_EQ(a.vertex.size(), 1u);
  EXPECT_EQ(a.vertex[0].name, "normal");
}

}  // namespace
}  // namespace specsimp
