// SPDX-License-Identifier: GPL-3.0-or-later
// The command line's JSON helpers around the library's documents (job.h).
#include "report_json.h"

#include <specsimp/errors.h>
#include <specsimp/job.h>

#include <cmath>
#include <cstdio>
#include <thread>

namespace specsimp::cli {

using json = nlohmann::json;

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

json metrics_json(const SpectralEvaluation& e) { return json::parse(evaluation_metrics_json(e)); }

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
  return json::parse(evaluation_json(e, fine, coarse, p_source, fine_vertices, coarse_vertices));
}

}  // namespace specsimp::cli
