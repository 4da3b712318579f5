// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp eval`: spectral metrics of a coarse mesh against a fine one.
#include "commands.h"
#include "validators.h"

#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

namespace specsimp::cli {
using json = nlohmann::json;

CLI::App* add_eval_command(CLI::App& app, EvalArgs& args) {
  CLI::App* eval_cmd =
      app.add_subcommand("eval", "Spectral metrics of a coarse mesh against a fine one");
  eval_cmd->add_option("fine", args.fine, "Fine (original) mesh")->required();
  eval_cmd->add_option("coarse", args.coarse, "Coarse (simplified) mesh")->required();
  eval_cmd->add_option("--P", args.P,
                       "Projection, Matrix Market (coarse rows x fine columns); "
                       "default: closest-point projection");
  eval_cmd->add_option("--k", args.k, "Eigenvectors in the functional map")
      ->check(integer_in(1, kMaxEvalK));
  eval_cmd->add_option("--k-levd", args.k_levd, "Eigenvalues in L_evd and the first error")
      ->check(integer_in(1, kMaxEvalK));
  eval_cmd->add_flag("--json", args.json, "Print JSON");
  eval_cmd->add_flag("--repair", args.repair,
                     "Repair the fine mesh as simplify --repair does (give it when simplify "
                     "had it: P's columns are the vertices of the repaired mesh)");
  eval_cmd->add_flag("--drop-nonorientable", args.drop_nonorientable,
                     "Remove non-orientable components of the fine mesh, as simplify "
                     "--drop-nonorientable does");
  return eval_cmd;
}

void print_cut_note(const SpectralEvaluation& e) {
  const std::string note = cut_note(e);
  if (!note.empty()) std::printf("note: %s\n", note.c_str());
}

int run_eval(const EvalArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  // The fine mesh as simplify saw it: its P's columns are the prepared mesh's vertices.
  const Mesh fine = prepare_input(args.fine, repair_options(args.repair, args.drop_nonorientable));
  ReadInfo coarse_info;
  const Mesh coarse = read_mesh(args.coarse, &coarse_info);
  naming_file(args.coarse, [&] { check_far_outlier(coarse, coarse_info.file_to_mesh); });
  Eigen::SparseMatrix<double> P;
  std::string p_source;
  if (!args.P.empty()) {
    // The shape first, before a large matrix is allocated.
    P = read_matrix_market(args.P, coarse.num_vertices(), fine.num_vertices());
    naming_file(args.P, [&] {
      check_projection(P, coarse.num_vertices(), fine.num_vertices());
      check_projection_fits(P, fine, coarse);
    });
    p_source = args.P;
  } else {
    P = closest_point_projection(fine, coarse.V);
    p_source = "closest-point";
  }
  EvaluationOptions eo;
  eo.k_eval = args.k;
  eo.k_levd = args.k_levd;
  const SpectralEvaluation e = naming_file(args.coarse + " against " + args.fine,
                                           [&] { return evaluate_spectral(fine, coarse, P, eo); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (args.json) {
    json j = specsimp::cli::eval_json(args.fine, args.coarse, p_source, fine.num_vertices(),
                                      coarse.num_vertices(), e);
    j["seconds"] = seconds;
    std::cout << json_text(j, 2) << "\n";
    return 0;
  }
  std::printf("fine:    %s (%d vertices)\n", printable(args.fine).c_str(), fine.num_vertices());
  std::printf("coarse:  %s (%d vertices)\n", printable(args.coarse).c_str(), coarse.num_vertices());
  std::printf("P:       %s\n", printable(p_source).c_str());
  std::printf("||C||_L (k=%d):              %.6g\n", e.k_used, e.CL);
  std::printf("||C||_D (k=%d):              %.6g\n", e.k_used, e.CD);
  if (e.fine_zero_eigenvalues > 1 || e.coarse_zero_eigenvalues > 1)
    std::printf(
        "components (zero eigenvalues): fine %d, coarse %d; compared: one zero and "
        "the next %d eigenvalues\n",
        e.fine_zero_eigenvalues, e.coarse_zero_eigenvalues, e.compared - 1);
  std::printf("L_evd (first %d):            %.6g\n", e.k_levd_used, e.levd);
  std::printf("mean rel. eig. error 1-%d:   %.6g\n", e.k_levd_used, e.eig_rel_err_first);
  std::printf("mean rel. eig. error 1-%d:  %.6g\n", e.compared, e.eig_rel_err_all);
  if (!e.hks_diag_err.empty())
    std::printf("diag. HKS rel. error (k=%d): %s\n", e.k_used, hks_diag_text(e).c_str());
  print_cut_note(e);
  return 0;
}

}  // namespace specsimp::cli
