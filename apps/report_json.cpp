// SPDX-License-Identifier: GPL-3.0-or-later
// The JSON documents shared by the CLI and the Python module.
#include "report_json.h"

#include <specsimp/errors.h>

#include <cmath>
#include <cstdio>
#include <thread>

namespace specsimp::cli {

using json = nlohmann::json;

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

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
          {"eig_rel_err_100", e.eig_rel_err_100},
          {"cut_gap", std::isnan(e.cut_gap) ? json(nullptr) : json(e.cut_gap)},
          {"hks_diag_err", hks_diag_err_json(e)}};
}

json hks_diag_err_json(const SpectralEvaluation& e) {
  json list = json::array();
  for (const HksDiagonalError& h : e.hks_diag_err)
    list.push_back({{"t", h.t}, {"err", std::isfinite(h.err) ? json(h.err) : json(nullptr)}});
  return list;
}

std::string hks_diag_text(const SpectralEvaluation& e) {
  std::string text;
  char item[64];
  for (const HksDiagonalError& h : e.hks_diag_err) {
    std::snprintf(item, sizeof item, "%st=%g %.4g", text.empty() ? "" : "  ", h.t, h.err);
    text += item;
  }
  return text;
}

std::string cut_note(const SpectralEvaluation& e) {
  if (!narrow_cut(e)) return "";
  char text[320];
  std::snprintf(text, sizeof text,
                "the input's eigenvalues %d and %d are %.2g %% apart: ||C||_D and ||C||_L at "
                "k=%d depend on how the output splits that pair across the cut (compare --k %d "
                "or %d)",
                e.k_used, e.k_used + 1, 100.0 * e.cut_gap, e.k_used, e.k_used - 1, e.k_used + 5);
  return text;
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

json plan_json(const SimplifyPlan& plan) {
  json levels = json::array();
  for (const PlannedLevel& l : plan.levels)
    levels.push_back({{"partitions", l.partitions},
                      {"target", l.target},
                      {"k", l.k},
                      {"global", l.global},
                      {"cost_head", l.cost_head}});
  return {{"method", method_name(plan.method)},
          {"input_vertices", plan.input_vertices},
          {"target", plan.target},
          {"k", plan.k},
          {"partitions", plan.partitions},
          {"vertices_per_partition", plan.vertices_per_partition},
          {"levels", levels},
          {"global_stage", plan.global_stage},
          {"global_stage_from", plan.global_stage_from},
          {"global_k", plan.global_k},
          {"step_weight", plan.step_weight},
          {"geometric_weight", plan.geometric_weight},
          {"threads", plan.threads}};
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
                      {"partition_k", l.partition_k},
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
              {"nonorientable", in.nonorientable},
              {"eval_k", in.eval_k}}},
            {"engine", o.method == SimplifyMethod::Fast
                           ? json{{"placements", o.fast.placements},
                                  {"refresh_fraction", o.fast.refresh_fraction},
                                  {"placement_margin", o.fast.placement_margin},
                                  {"screening", o.fast.screening},
                                  {"local_correction", o.fast.local_correction},
                                  {"rescore_every", o.fast.rescore_every},
                                  {"geometric_weight", o.fast.geometric_weight},
                                  {"step_weight", o.fast.step_weight},
                                  {"scale_invariant", o.fast.scale_invariant},
                                  {"global_stage", o.fast.global_stage},
                                  {"final_stage", o.fast.final_stage},
                                  {"global_k", r.global_k},
                                  {"cost_head", o.fast.cost_head}}
                       : o.method == SimplifyMethod::Exact
                           ? json{{"similar", o.exact.similar}, {"candidates", o.exact.candidates}}
                           : json::object()},
            {"plan", plan_json(r.plan)},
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

}  // namespace specsimp::cli
