// SPDX-License-Identifier: GPL-3.0-or-later
// specsimp command-line tool: parse -> options struct -> library call -> exit code.
// Exit codes: 0 success, 1 input/numerical error, 2 usage error, 3 target not reached
// (simplify) or a method failed (compare). Each subcommand lives in its own file
// (commands.h).
#include "commands.h"
#include "validators.h"

#include <specsimp/errors.h>
#include <specsimp/version.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>
#include <string>

int main(int argc, char** argv) {
  specsimp::cli::install_termination_handlers();
  CLI::App app{"specsimp: spectrum-preserving triangle mesh simplification"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", std::string("specsimp ") + specsimp::version());

  specsimp::cli::InfoArgs info;
  CLI::App* info_cmd = specsimp::cli::add_info_command(app, info);

  specsimp::cli::EvalArgs eval;
  CLI::App* eval_cmd = specsimp::cli::add_eval_command(app, eval);

  specsimp::cli::SimplifyArgs simp;
  CLI::App* simp_cmd = specsimp::cli::add_simplify_command(app, simp);

  specsimp::cli::CompareArgs compare;
  CLI::App* compare_cmd = specsimp::cli::add_compare_command(app, compare);

  if (const std::string problem = specsimp::cli::check_command(app, argc, argv); !problem.empty()) {
    std::fprintf(stderr, "specsimp: usage error: %s (see --help)\n",
                 specsimp::printable(problem).c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
    if (*simp_cmd && !simp.job.simplify.target_vertices && !simp.job.simplify.ratio &&
        simp.levels.empty())
      throw CLI::ValidationError("simplify", "give --target N, --ratio r or --levels N,N,...");
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = specsimp::cli::explain_parse_error(app, e);
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "specsimp: usage error: %s (see --help)\n",
                 specsimp::printable(msg).c_str());
    return 2;
  }

  try {
    if (*info_cmd) return specsimp::cli::run_info(info);
    if (*eval_cmd) return specsimp::cli::run_eval(eval);
    if (*simp_cmd) return specsimp::cli::run_simplify(simp);
    if (*compare_cmd) return specsimp::cli::run_compare(compare);
  } catch (const specsimp::ParameterError& e) {
    std::fprintf(stderr, "specsimp: error: %s\n", specsimp::printable(e.what()).c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "specsimp: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "specsimp: error: %s\n", specsimp::printable(e.what()).c_str());
    return 1;
  }
  return 2;
}
