// The JSON documents and the input preparation shared by the CLI and the Python module.
#include "report_json.h"

#include <specsimp/errors.h>

#include <thread>

namespace specsimp::cli {

using json = nlohmann::json;

Eigen::VectorXd zero_round_off(Eigen::VectorXd values) {
  const int zeros = leading_zero_count(values);
  values.head(zeros).setZero();
  return values;
}

json metrics_json(const SpectralEvaluation& e) {
  return {{"k_eval", e.k_used},
          {"CL", e.CL},
          {"CD", e.CD},
          {"levd15", e.levd15},
          {"k_levd", e.k_levd_used},
          {"compared_eigenvalues", e.compared},
          {"fine_zero_eigenvalues", e.fine_zero_eigenvalues},
          {"coarse_zero_eigenvalues", e.coarse_zero_eigenvalues},
          {"eig_rel_err_15", e.eig_rel_err_15},
          {"eig_rel_err_100", e.eig_rel_err_100}};
}

json eval_json(const std::string& fine, const std::string& coarse, const std::string& p_source,
               Index fine_vertices, Index coarse_vertices, const SpectralEvaluation& e) {
  json j = {{"fine", fine},
            {"coarse", coarse},
            {"P", p_source},
            {"fine_vertices", fine_vertices},
            {"coarse_vertices", coarse_vertices},
            {"fine_eigenvalues", to_vector(zero_round_off(e.fine_values))},
            {"coarse_eigenvalues", to_vector(zero_round_off(e.coarse_values))}};
  j.update(metrics_json(e));
  return j;
}

json simplify_report_json(const SimplifyResult& r, const ReportInputs& in) {
  json levels = json::array();
  for (const LevelReport& l : r.levels)
    levels.push_back({{"partitions", l.partitions},
                      {"batches", l.batches},
                      {"rounds", l.rounds},
                      {"vertices_before", l.vertices_before},
                      {"target", l.target},
                      {"vertices_after", l.vertices_after},
                      {"collapses", l.vertices_before - l.vertices_after},
                      {"eigensolves", l.eigensolves},
                      {"seconds", l.seconds},
                      {"partition_sizes", l.partition_sizes},
                      {"k", l.k},
                      {"global", l.global}});
  const SimplifyOptions& o = *in.options;
  json j = {{"input", in.input},
            {"output", in.output},
            // What ran: defaults resolved (k, partitions, threads), every engine option.
            {"parameters",
             {{"method", in.method},
              {"target", r.target_vertices},
              {"k", r.k},
              {"partitions", r.levels.empty() ? 0 : r.levels.front().partitions},
              {"threads",
               o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency())},
              {"cost", in.cost},
              {"max_dihedral_degrees", o.legality.max_dihedral_degrees},
              {"surface_check", o.legality.check_input_surface},
              {"repair", in.repair},
              {"eval_k", in.eval_k}}},
            {"engine", o.method == SimplifyMethod::Fast
                           ? json{{"placements", o.placements},
                                  {"refresh_fraction", o.refresh_fraction},
                                  {"placement_margin", o.placement_margin},
                                  {"screening", o.screening},
                                  {"local_correction", o.local_correction},
                                  {"rescore_every", o.rescore_every},
                                  {"geometric_weight", o.geometric_weight},
                                  {"global_stage", r.global_k > 0 ? o.global_stage : 0.0},
                                  {"global_k", r.global_k}}
                       : o.method == SimplifyMethod::Exact
                           ? json{{"similar", o.similar}, {"candidates", o.candidates}}
                           : json::object()},
            {"input_vertices", r.input_vertices},
            {"output_vertices", r.mesh.num_vertices()},
            {"output_faces", r.mesh.num_faces()},
            {"reached_target", r.reached_target},
            {"message", r.message},
            {"levels", levels},
            {"eigensolves", r.eigensolves},
            {"seconds",
             {{"partition", r.seconds_partition},
              {"simplify", r.seconds_simplify},
              {"library_total", r.seconds_total},
              {"evaluation", in.eval_seconds},
              {"wall_total", in.wall_seconds}}}};
  if (in.eval_k > 0 && in.evaluation) j["metrics"] = metrics_json(*in.evaluation);
  return j;
}

Preparation prepare_mesh(Mesh& mesh, bool split_non_manifold, const std::string& name,
                         const std::vector<Index>& to_source, const std::string& index_note,
                         const std::string& split_hint, std::string changes) {
  const Index before = mesh.num_vertices();
  RepairOptions options;
  options.split_non_manifold = split_non_manifold;
  const RepairReport repair = repair_mesh(mesh, options);
  if (repair.changed() || repair.unmerged_coincident > 0)
    changes += (changes.empty() ? "" : ", ") + repair.summary();

  MeshStats stats = mesh_stats(mesh);
  if (!stats.manifold) {
    // Name the elements by the indices the user knows.
    std::vector<Index> to_user(static_cast<size_t>(mesh.num_vertices()), -1);
    const size_t sources = to_source.empty() ? static_cast<size_t>(before) : to_source.size();
    for (size_t i = sources; i-- > 0;) {
      const Index m = to_source.empty() ? static_cast<Index>(i) : to_source[i];
      if (m >= 0 && repair.old_to_new[m] >= 0)
        to_user[repair.old_to_new[m]] = static_cast<Index>(i);
    }
    for (Index* v : {&stats.first_non_manifold_edge[0], &stats.first_non_manifold_edge[1],
                     &stats.first_non_manifold_vertex})
      if (*v >= 0) *v = to_user[*v];
    throw InputError(name + ": " + describe_non_manifold(stats) + " (" + index_note + "; " +
                     split_hint + ")");
  }
  if (!repair.orientable)
    throw InputError(name + ": mesh is not orientable (a component is a Moebius strip or similar)");
  if (repair.zero_area_faces > 0) {
    // A vertex with no area around it has no mass: the eigenproblem would be singular.
    std::vector<double> area(static_cast<size_t>(mesh.num_vertices()), 0.0);
    for (Index f = 0; f < mesh.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) area[mesh.F(f, c)] += face_area(mesh, f);
    for (Index v = 0; v < mesh.num_vertices(); ++v)
      if (area[v] == 0.0)
        throw InputError(name + ": vertex " + std::to_string(v) +
                         " of the repaired mesh has only zero-area faces (" +
                         std::to_string(repair.zero_area_faces) + " zero-area faces in all)");
    changes += (changes.empty() ? "" : "; ") + std::to_string(repair.zero_area_faces) +
               " faces have zero area (first: face " + std::to_string(repair.first_zero_area_face) +
               " of the repaired mesh), kept";
  }
  return {changes, repair.old_to_new};
}

}  // namespace specsimp::cli
