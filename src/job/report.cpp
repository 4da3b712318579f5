// SPDX-License-Identifier: GPL-3.0-or-later
// The JSON documents of a simplify job and of an evaluation (job.h).
#include <specsimp/job.h>
#include <specsimp/options.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <thread>
#include <vector>

namespace specsimp {
namespace {

using json = nlohmann::json;

std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

/// Text of a document; invalid UTF-8 in strings (a file name is any bytes) replaced by
/// U+FFFD, so that writing a report never fails on a path.
std::string text(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

json option_json(const std::optional<OptionValue>& value) {
  if (!value) return nullptr;
  return std::visit([](const auto& v) { return json(v); }, *value);
}

/// SpectralEvaluation::hks_diag_err: a list, in the order of the times, of {"t": time,
/// "err": relative error (null if not finite)}.
json hks_diag_err_object(const SpectralEvaluation& e) {
  json list = json::array();
  for (const HksDiagonalError& h : e.hks_diag_err)
    list.push_back({{"t", h.t}, {"err", std::isfinite(h.err) ? json(h.err) : json(nullptr)}});
  return list;
}

json metrics_object(const SpectralEvaluation& e) {
  return {{"k_eval", e.k_used},
          {"CL", e.CL},
          {"CD", e.CD},
          {"levd", e.levd},
          {"k_levd", e.k_levd_used},
          {"compared_eigenvalues", e.compared},
          {"fine_zero_eigenvalues", e.fine_zero_eigenvalues},
          {"coarse_zero_eigenvalues", e.coarse_zero_eigenvalues},
          {"eig_rel_err_first", e.eig_rel_err_first},
          {"eig_rel_err_all", e.eig_rel_err_all},
          {"cut_gap", std::isnan(e.cut_gap) ? json(nullptr) : json(e.cut_gap)},
          {"hks_diag_err", hks_diag_err_object(e)}};
}

json plan_object(const SimplifyPlan& plan) {
  json levels = json::array();
  for (const PlannedLevel& l : plan.levels)
    levels.push_back({{"partitions", l.partitions},
                      {"target", l.target},
                      {"k", l.k},
                      {"global", l.global},
                      {"whole", l.whole},
                      {"cost_head", l.cost_head},
                      {"step_weight", l.step_weight},
                      {"geometric_weight", l.geometric_weight}});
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
          {"whole_mesh_from", plan.whole_mesh_from},
          {"step_weight", plan.step_weight},
          {"geometric_weight", plan.geometric_weight},
          {"threads", plan.threads},
          {"polish_steps", plan.polish_steps}};
}

}  // namespace

Eigen::VectorXd zero_round_off(Eigen::VectorXd values) {
  const int zeros = leading_zero_count(values);
  values.head(zeros).setZero();
  return values;
}

std::string evaluation_metrics_json(const SpectralEvaluation& e) {
  return text(metrics_object(e), -1);
}

std::string evaluation_json(const SpectralEvaluation& e, const std::string& fine,
                            const std::string& coarse, const std::string& p_source,
                            Index fine_vertices, Index coarse_vertices, double seconds) {
  json j = {{"fine", fine},
            {"coarse", coarse},
            {"P", p_source},
            {"fine_vertices", fine_vertices},
            {"coarse_vertices", coarse_vertices},
            {"fine_eigenvalues", to_vector(zero_round_off(e.fine_values))},
            {"coarse_eigenvalues", to_vector(zero_round_off(e.coarse_values))}};
  j.update(metrics_object(e));
  if (!std::isnan(seconds)) j["seconds"] = seconds;
  return text(j, -1);
}

std::string simplify_report_json(const SimplifyJobResult& job, const SimplifyJobOptions& options,
                                 const ReportContext& context) {
  const SimplifyResult& r = job.result;
  const SimplifyOptions& o = options.simplify;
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
                      {"global", l.global},
                      {"whole", l.whole}});
  json given = json::object();  // every option the method reads, as given (null: automatic)
  for (const OptionSpec& s : simplify_option_table())
    if (s.used_by(o.method)) given[s.key] = option_json(s.get(o));
  json kept = json::array();  // [index as given, output index] per SimplifyOptions::keep entry
  for (size_t i = 0; i < o.keep.size() && i < r.kept.size(); ++i)
    kept.push_back({o.keep[i], r.kept[i]});
  const RepairOptions& repair = options.prepare.repair;
  auto file = [](const std::string& name) { return name.empty() ? json(nullptr) : json(name); };
  json j = {{"input", file(context.input)},
            {"output", file(context.output)},
            // What ran: defaults resolved (target, k, partitions, threads).
            {"parameters",
             {{"method", method_name(o.method)},
              {"target", r.target_vertices},
              {"k", r.k},
              {"partitions", r.levels.empty() ? 0 : r.levels.front().partitions},
              {"threads",
               o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency())},
              {"repair", repair.split_non_manifold},
              {"nonorientable", non_orientable_name(repair.non_orientable)},
              {"eval_k", options.evaluate ? options.eval_k : 0}}},
            {"options", given},
            {"plan", plan_object(r.plan)},
            {"input_vertices", r.input_vertices},
            {"output_vertices", r.mesh.num_vertices()},
            {"output_faces", r.mesh.num_faces()},
            {"reached_target", r.reached_target},
            {"message", r.message},
            {"kept", kept},
            {"levels", levels},
            {"eigensolves", r.eigensolves},
            {"moved_to_own_part", r.moved_to_own_part},
            {"polish_steps", r.polish_steps},
            {"seconds",
             {{"prepare", job.seconds_prepare},
              {"partition", r.seconds_partition},
              {"simplify", r.seconds_simplify},
              {"polish", r.seconds_polish},
              {"library_total", r.seconds_total},
              {"evaluation", job.seconds_evaluation},
              {"job_total", job.seconds_total},
              {"wall_total", context.wall_seconds}}}};
  if (job.evaluation) j["metrics"] = metrics_object(*job.evaluation);
  if (!job.levels.empty()) {
    json hierarchy = json::array();
    for (size_t i = 0; i < job.levels.size(); ++i) {
      const HierarchyLevel& l = job.levels[i];
      json level = {{"target", l.target},
                    {"vertices", l.mesh.num_vertices()},
                    {"faces", l.mesh.num_faces()},
                    {"reached_target", l.reached_target},
                    {"kept", l.kept},
                    {"output", file(i < context.level_outputs.size() ? context.level_outputs[i]
                                                                     : std::string())}};
      if (i < job.level_evaluations.size()) level["metrics"] = metrics_object(job.level_evaluations[i]);
      hierarchy.push_back(std::move(level));
    }
    j["hierarchy"] = std::move(hierarchy);
  }
  return text(j, 2);
}

}  // namespace specsimp
