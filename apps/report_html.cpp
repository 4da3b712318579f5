// SPDX-License-Identifier: GPL-3.0-or-later
// The interactive HTML report: the data (meshes, per-vertex fields, spectra, maps, table)
// as JSON inside the prebuilt template of web/build.mjs. See report_html.h.
#include "report_html.h"

#include "commands.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <sys/resource.h>

namespace specsimp::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// Base64 of raw bytes (the report's float32 and uint32 arrays, little-endian).
std::string base64(const void* data, size_t size) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const unsigned v =
        (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0) | (i + 2 < size ? p[i + 2] : 0);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[v & 63] : '=';
  }
  return out;
}

/// A field for display, quantized to 16 bits (half the size of float32, far finer than a
/// colour map): {lo, hi, q} with value = lo + q (hi - lo) / 65534, q = 65535 for a
/// non-finite value (grey in the view); q base64 uint16.
json quantized(const Eigen::VectorXd& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(lo <= hi)) lo = hi = 0;
  const double step = hi > lo ? (hi - lo) / 65534.0 : 1.0;
  std::vector<uint16_t> q(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    q[i] = std::isfinite(v[i]) ? static_cast<uint16_t>(std::lround((v[i] - lo) / step)) : 65535;
  return {{"lo", lo}, {"hi", hi}, {"q", base64(q.data(), q.size() * sizeof(uint16_t))}};
}

/// The heat kernel times offered: half-decade steps around t.
std::vector<double> hks_times(double t) {
  std::vector<double> ts;
  for (int e = -2; e <= 2; ++e) ts.push_back(t * std::pow(10.0, 0.5 * e));
  return ts;
}

/// The per-vertex fields of one mesh, by the menu's keys.
using Fields = std::vector<std::pair<std::string, Eigen::VectorXd>>;

/// One view's JSON: the mesh (simplified for display above kDisplayMaxVertices, the
/// fields carried along by the closest-point projection) and its fields.
json view_json(const std::string& name, const std::string& label, const Mesh& mesh,
               const Fields& fields, std::vector<std::string>& decimated) {
  Mesh shown = mesh;
  Eigen::SparseMatrix<double> to_shown;
  if (mesh.num_vertices() > kDisplayMaxVertices) {
    SimplifyOptions so;
    so.method = SimplifyMethod::Qem;
    so.target_vertices = kDisplayMaxVertices;
    shown = simplify(mesh, so).mesh;
    to_shown = closest_point_projection(mesh, shown.V);
    decimated.push_back(name + " (" + std::to_string(mesh.num_vertices()) + " -> " +
                        std::to_string(shown.num_vertices()) + " vertices)");
  }
  std::vector<float> pos(static_cast<size_t>(shown.V.size()));
  for (Index i = 0; i < shown.num_vertices(); ++i)
    for (int c = 0; c < 3; ++c) pos[3 * i + c] = static_cast<float>(shown.V(i, c));
  // Vertex indices as uint16 when they fit (a display mesh always does), else uint32.
  const bool narrow = shown.num_vertices() <= 65536;
  std::vector<uint16_t> tri16;
  std::vector<uint32_t> tri32;
  for (Index f = 0; f < shown.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      if (narrow)
        tri16.push_back(static_cast<uint16_t>(shown.F(f, c)));
      else
        tri32.push_back(static_cast<uint32_t>(shown.F(f, c)));
    }
  json fj = json::object();
  for (const auto& [key, values] : fields)
    fj[key] = quantized(to_shown.size() ? Eigen::VectorXd(to_shown * values) : values);
  return {{"name", name},
          {"label", label},
          {"ok", true},
          {"vertices", mesh.num_vertices()},
          {"display_vertices", shown.num_vertices()},
          {"positions", base64(pos.data(), pos.size() * sizeof(float))},
          {"faces", narrow ? base64(tri16.data(), tri16.size() * sizeof(uint16_t))
                           : base64(tri32.data(), tri32.size() * sizeof(uint32_t))},
          {"index_bytes", narrow ? 2 : 4},
          {"fields", fj}};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the report template " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// JSON safe inside <script>: every '<' (only in strings) escaped, so no closing tag.
std::string script_safe(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    if (ch == '<')
      out += "\\u003c";
    else
      out += ch;
  }
  return out;
}

}  // namespace

EigenPairs input_eigenpairs(const Mesh& unit, int k, EigenPairs& past_cut,
                            const EigenPairs* known) {
  const int n = std::min(k + 1, unit.num_vertices() - 1);
  if (known && known->values.size() == n)
    past_cut = *known;
  else
    past_cut = generalized_eigs(cotan_laplacian(unit), barycentric_mass(unit), n);
  EigenPairs first = past_cut;
  first.values.conservativeResize(k);
  first.vectors.conservativeResize(Eigen::NoChange, k);
  return first;
}

HtmlMethodView make_method_view(const std::string& name, const Mesh& input, const EigenPairs& fine,
                                Index hks_reference, Mesh output) {
  HtmlMethodView v;
  v.name = name;
  v.P = closest_point_projection(input, output.V);
  EvaluationOptions eo;
  eo.k_eval = static_cast<int>(fine.values.size());
  v.eval = evaluate_spectral(fine.values, fine.vectors, output, v.P, eo);
  const Eigen::Vector3d p = input.V.row(hks_reference).transpose();
  (output.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&v.hks_reference);
  v.mesh = std::move(output);
  return v;
}

json metrics_table(const json& methods) {
  json columns = json::array();
  auto col = [&](const char* key, const char* label, bool lower, const char* format) {
    columns.push_back(
        {{"key", key}, {"label", label}, {"lower_is_better", lower}, {"format", format}});
  };
  col("method", "method", false, "text");
  col("P", "P", false, "text");
  col("vertices", "vertices", false, "int");
  col("wall_seconds", "wall s", true, "real");
  col("cpu_seconds", "cpu s", true, "real");
  col("peak_mb", "peak MB", true, "real");
  col("CL", "‖C‖_L", true, "real");
  col("CD", "‖C‖_D", true, "real");
  // The eigenvalue columns say which eigenvalues they compare: 1-k_levd and 1-compared
  // of the first evaluated method (every method's evaluation has the same k).
  int k_levd = 15, compared = 100;
  for (const json& m : methods)
    if (m.contains("metrics") && m["metrics"].contains("closest")) {
      k_levd = m["metrics"]["closest"].value("k_levd", k_levd);
      compared = m["metrics"]["closest"].value("compared_eigenvalues", compared);
      break;
    }
  const std::string first = "1-" + std::to_string(k_levd), all = "1-" + std::to_string(compared);
  col("levd", ("L_evd " + first).c_str(), true, "real");
  col("eig_rel_err_first", ("err " + first).c_str(), true, "real");
  col("eig_rel_err_all", ("err " + all).c_str(), true, "real");
  col("hks_rel_err", "HKS err", true, "real");
  // The diagonal HKS errors, one column per time (those of the first evaluated method:
  // all have the same), keyed "hks_diag_err@<t>".
  const auto diag_key = [](const json& h) {
    char key[64];
    std::snprintf(key, sizeof key, "hks_diag_err@%g", h.at("t").get<double>());
    return std::string(key);
  };
  for (const json& m : methods) {
    if (!m.contains("metrics") || !m["metrics"].contains("closest")) continue;
    for (const json& h : m["metrics"]["closest"].value("hks_diag_err", json::array())) {
      const std::string key = diag_key(h), label = "HKS diag t=" + key.substr(key.find('@') + 1);
      col(key.c_str(), label.c_str(), true, "real");
    }
    break;
  }
  json rows = json::array();
  for (const json& m : methods) {
    json base = {{"method", m.at("name")}};
    for (const char* key : {"wall_seconds", "cpu_seconds", "peak_mb"})
      if (m.contains(key)) base[key] = m[key];
    if (!m.contains("metrics")) {
      base["P"] = "failed";
      base["message"] = m.value("message", "");
      rows.push_back(base);
      continue;
    }
    for (const char* kind : {"own", "closest"}) {
      if (!m["metrics"].contains(kind)) continue;
      json r = base;
      r["P"] = kind;
      r["vertices"] = m.at("vertices");
      for (const char* key : {"CL", "CD", "levd", "eig_rel_err_first", "eig_rel_err_all"})
        r[key] = m["metrics"][kind].at(key);
      if (m.contains("hks_rel_err")) r["hks_rel_err"] = m["hks_rel_err"];
      for (const json& h : m["metrics"][kind].value("hks_diag_err", json::array()))
        r[diag_key(h)] = h.at("err");
      rows.push_back(r);
    }
  }
  return {{"columns", columns}, {"rows", rows}};
}

std::string report_template_path() {
  return data_file("SPECSIMP_REPORT_TEMPLATE", SPECSIMP_BUILD_REPORT_TEMPLATE,
                   SPECSIMP_INSTALLED_REPORT_TEMPLATE);
}

std::string render_report_html(const HtmlReport& r) {
  const std::string page = read_text(report_template_path());
  const std::vector<double> ts = hks_times(r.hks_t);
  const int m = std::min<int>(kReportEigenfunctions, static_cast<int>(r.fine.values.size()));
  const Mesh unit_in = unit_area_copy(r.input);
  std::vector<Eigen::VectorXd> hks_in, diag_in;
  for (double t : ts) {
    hks_in.push_back(heat_kernel_signature(r.fine.values, r.fine.vectors, r.hks_reference, t));
    diag_in.push_back(diagonal_heat_kernel_signature(r.fine.values, r.fine.vectors, t));
  }

  std::vector<std::string> decimated;
  json views = json::array(), spectra = json::array(), maps = json::array();
  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(r.input.num_vertices());
  {
    Fields f;
    for (int i = 0; i < m; ++i) f.emplace_back("eig" + std::to_string(i), r.fine.vectors.col(i));
    for (size_t j = 0; j < ts.size(); ++j) {
      f.emplace_back("hks" + std::to_string(j), hks_in[j]);
      f.emplace_back("hkserr" + std::to_string(j), zeros);
      f.emplace_back("hksdiag" + std::to_string(j), diag_in[j]);
      f.emplace_back("hksdiagerr" + std::to_string(j), zeros);
    }
    f.emplace_back("curv", mean_curvature(unit_in));
    f.emplace_back("dist", zeros);
    json v = view_json(
        "input",
        "input: " + r.input_name + " (" + std::to_string(r.input.num_vertices()) + " vertices)",
        r.input, f, decimated);
    Eigen::Vector3d lo = r.input.V.colwise().minCoeff(), hi = r.input.V.colwise().maxCoeff();
    v["centre"] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    v["radius"] = std::max(0.5 * (hi - lo).norm(), 1e-300);
    v["extent"] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    views.push_back(v);
    spectra.push_back({{"name", "input"}, {"values", to_vector(zero_round_off(r.fine.values))}});
  }
  for (const HtmlMethodView& mv : r.methods) {
    if (!mv.error.empty()) {
      views.push_back(
          {{"name", mv.name}, {"label", mv.name}, {"ok", false}, {"message", mv.error}});
      continue;
    }
    const SpectralEvaluation& e = mv.eval;
    const int k = e.k_used;
    Fields f;
    for (int i = 0; i < std::min(m, k); ++i) {
      const double sign = e.C(i, i) < 0 ? -1.0 : 1.0;  // align with the input's eigenfunction
      f.emplace_back("eig" + std::to_string(i), sign * e.coarse_vectors.col(i));
    }
    for (size_t j = 0; j < ts.size(); ++j) {
      const Eigen::VectorXd h =
          heat_kernel_signature(e.coarse_values, e.coarse_vectors, mv.hks_reference, ts[j]);
      f.emplace_back("hks" + std::to_string(j), h);
      f.emplace_back("hkserr" + std::to_string(j), transfer_error_field(h, mv.P, hks_in[j]));
      const Eigen::VectorXd d =
          diagonal_heat_kernel_signature(e.coarse_values, e.coarse_vectors, ts[j]);
      f.emplace_back("hksdiag" + std::to_string(j), d);
      f.emplace_back("hksdiagerr" + std::to_string(j), transfer_error_field(d, mv.P, diag_in[j]));
    }
    f.emplace_back("curv", mean_curvature(unit_area_copy(mv.mesh)));
    f.emplace_back("dist", projection_distances(r.input, mv.mesh, mv.P));
    views.push_back(
        view_json(mv.name, mv.name + " (" + std::to_string(mv.mesh.num_vertices()) + " vertices)",
                  mv.mesh, f, decimated));
    spectra.push_back({{"name", mv.name}, {"values", to_vector(zero_round_off(e.coarse_values))}});
    const int ks = std::min(k, kReportMapSize);
    std::vector<float> C(static_cast<size_t>(ks) * ks);
    for (int i = 0; i < ks; ++i)
      for (int j = 0; j < ks; ++j)
        C[static_cast<size_t>(i) * ks + j] = static_cast<float>(e.C(i, j));
    maps.push_back(
        {{"name", mv.name}, {"k", ks}, {"C", base64(C.data(), C.size() * sizeof(float))}});
  }
  std::string note;
  if (!decimated.empty()) {
    note = "Shown simplified for display only (QEM, at most " +
           std::to_string(kDisplayMaxVertices) + " vertices; fields carried by the closest-point " +
           "projection; every number is computed on the full mesh): ";
    for (size_t i = 0; i < decimated.size(); ++i) note += (i ? ", " : "") + decimated[i];
    note += ".";
  }
  json hks = {{"t", ts}, {"default_index", 2}, {"reference_vertex", r.hks_reference}};
  const json data = {{"title", r.title},     {"subtitle", r.subtitle},
                     {"display_note", note}, {"eigenfunctions", m},
                     {"hks", hks},           {"views", views},
                     {"spectra", spectra},   {"maps", maps},
                     {"table", r.table},     {"table_note", r.table_note}};
  const std::string marker = "@SPECSIMP_REPORT_DATA@";
  const size_t at = page.find(marker);
  if (at == std::string::npos) throw Error("the report template has no data marker");
  return page.substr(0, at) + script_safe(json_text(data)) + page.substr(at + marker.size());
}

bool write_report_html(const std::string& path, const HtmlReport& report, const char* command) {
  const std::string tmpl = report_template_path();
  if (!fs::exists(tmpl)) {
    std::fprintf(stderr,
                 "%s: warning: %s not written: no report template %s (run scripts/install-deps, "
                 "then rebuild; or set SPECSIMP_REPORT_TEMPLATE)\n",
                 command, printable(path).c_str(), printable(tmpl).c_str());
    return false;
  }
  write_file_atomic(path, render_report_html(report));
  return true;
}

std::string simplify_report_html(const std::string& input_path, const Mesh& input,
                                 const std::string& method,
                                 const std::vector<HtmlOutput>& outputs, int k_eval,
                                 double wall_seconds, const EigenPairs* input_pairs) {
  const std::string tmpl = report_template_path();
  if (!fs::exists(tmpl)) {
    std::fprintf(stderr,
                 "specsimp: warning: the HTML report is not written: no report template %s "
                 "(run scripts/install-deps, then rebuild; or set SPECSIMP_REPORT_TEMPLATE)\n",
                 printable(tmpl).c_str());
    return "";
  }
  // CPU time (user and system, all threads) of the run up to its outputs, as
  // wall_seconds; the report's own work below is not counted.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  const double cpu_seconds = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  HtmlReport html;
  html.input_name = fs::path(input_path).filename().string();
  std::string sizes;
  for (const HtmlOutput& o : outputs)
    sizes += (sizes.empty() ? "" : ", ") + std::to_string(o.mesh->num_vertices());
  html.title = "specsimp simplify: " + html.input_name + " -> " + sizes + " vertices (" + method +
               (outputs.size() > 1 ? ", a hierarchy" : "") + ")";
  html.input = input;
  const Mesh unit = unit_area_copy(input);
  const int k = std::min<int>(k_eval, static_cast<int>(input.num_vertices()) - 1);
  EigenPairs fine_cut;
  html.fine = input_eigenpairs(unit, k, fine_cut, input_pairs);
  unit.V.rowwise().squaredNorm().maxCoeff(&html.hks_reference);  // a tip (as compare)
  html.subtitle = "Metrics with k_eval " + std::to_string(k) +
                  " on unit-area meshes (tr M = 1); heat kernel signature from input vertex " +
                  std::to_string(html.hks_reference) + ".";
  json entries = json::array();
  for (const HtmlOutput& o : outputs) {
    HtmlMethodView view = make_method_view(o.name, input, html.fine, html.hks_reference, *o.mesh);
    EvaluationOptions eo;
    eo.k_eval = k;
    const SpectralEvaluation own =
        evaluate_spectral(fine_cut.values, fine_cut.vectors, *o.mesh, *o.P, eo);
    if (const std::string note = cut_note(own); !note.empty() && &o == &outputs.back())
      html.subtitle += " Note: " + note + ".";
    // The relative M~-norm error of the transferred heat kernel signature, as compare's.
    const Eigen::VectorXd h_in =
        heat_kernel_signature(html.fine.values, html.fine.vectors, html.hks_reference, html.hks_t);
    const Eigen::VectorXd h = heat_kernel_signature(
        view.eval.coarse_values, view.eval.coarse_vectors, view.hks_reference, html.hks_t);
    const double hks_err = transfer_error(h, view.P, h_in, view.eval.coarse_mass);
    entries.push_back(
        {{"name", o.name},
         {"vertices", o.mesh->num_vertices()},
         {"wall_seconds", wall_seconds},
         {"cpu_seconds", cpu_seconds},
         {"peak_mb", 0.0},
         {"hks_rel_err", hks_err},
         {"metrics", {{"own", metrics_json(own)}, {"closest", metrics_json(view.eval)}}}});
    html.methods.push_back(std::move(view));
  }
  getrusage(RUSAGE_SELF, &usage);
  for (json& e : entries) e["peak_mb"] = usage.ru_maxrss / 1024.0;
  html.table = metrics_table(entries);
  html.table_note =
      "own: the method's own P; closest: the closest-point P. Wall and CPU time (user and "
      "system, all threads): this simplify run up to its outputs (reading the input "
      "included"+ std::string(outputs.size() > 1 ? "; one run for every level" : "") +
      "); peak memory: this process's.";
  return render_report_html(html);
}

}  // namespace specsimp::cli
