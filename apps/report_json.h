// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The command line's JSON helpers: the library's documents (job.h: the simplify report,
// eval's document, the metrics) as nlohmann::json, for the commands that add to them.
#include <specsimp/job.h>
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace specsimp::cli {

inline std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

/// The text of a JSON document (`indent` as nlohmann's dump: -1 compact). Strings that are
/// not valid UTF-8 (a file name is any bytes) have each invalid byte replaced by U+FFFD,
/// so writing a report never fails on a path.
std::string json_text(const nlohmann::json& j, int indent = -1);

/// The metrics of an evaluation as JSON (evaluation_metrics_json()): the keys of
/// `eval --json`, the simplify report and compare.
nlohmann::json metrics_json(const SpectralEvaluation& e);

/// The diagonal HKS errors on one line, "t=0.001 0.0123  t=0.01 0.00456  t=0.1 0.000789"
/// ("" when none were computed).
std::string hks_diag_text(const SpectralEvaluation& e);

/// The sentence `eval`, `simplify` and the HTML report add when the functional map's cut
/// splits a near-repeated pair of the input's eigenvalues (narrow_cut()); "" otherwise.
std::string cut_note(const SpectralEvaluation& e);

/// `eval --json` (evaluation_json()) without its "seconds" key (the caller adds it where
/// it wants it).
nlohmann::json eval_json(const std::string& fine, const std::string& coarse,
                         const std::string& p_source, Index fine_vertices, Index coarse_vertices,
                         const SpectralEvaluation& e);

}  // namespace specsimp::cli
