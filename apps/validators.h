// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Checks of command-line values shared by the subcommands: numbers (finite, in a range,
// with messages that show the range as written), output paths, and errors that name the
// file they are about; and the small text helpers of their reports.
#include <specsimp/errors.h>

#include <CLI/CLI.hpp>

#include <string>
#include <utility>
#include <vector>

namespace specsimp::cli {

/// A real number in the interval from `lo` to `hi` (open or closed at each end); NaN and
/// infinities are refused. Message: "expected a number in (0, 1), got 'nan'".
CLI::Validator real_in(double lo, double hi, bool open_low = false, bool open_high = false);

/// A finite real number of any size.
CLI::Validator finite_real();

/// An integer in [lo, hi]. Message: "expected an integer in [0, 1000000], got '-1'".
CLI::Validator integer_in(long long lo, long long hi);

/// The extension of `path` in lower case, with its dot (".ply"); "" without one.
std::string lower_extension(const std::string& path);

/// `v` through printf's `format` ("%.4g" by default).
std::string fmt(double v, const char* format = "%.4g");


/// Fails early (before a long run) when an output path cannot be written: an extension not
/// in `extensions` (ParameterError: a usage error, listing what can be written), a missing
/// or read-only directory, a directory, or an existing non-regular file (InputError).
/// `option` names the option in messages ("-o"), `what` the file ("the output mesh").
void check_writable(const std::string& path, const std::vector<std::string>& extensions,
                    const std::string& option, const std::string& what);

/// Throws ParameterError when `output` is the file `input` (the same file through any
/// symbolic or hard link: the same device and inode), unless `overwrite`: an output never
/// replaces the input unasked. `option` names the option in the message ("-o").
void check_not_input(const std::string& input, const std::string& output, const std::string& option,
                     bool overwrite);


/// `message` prefixed with "<path>: " unless it already names the path.
std::string naming(const std::string& path, const std::string& message);

/// Runs `f`; an InputError or NumericalError it throws is rethrown naming `path`.
template <class F>
auto naming_file(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(naming(path, e.what()));
  } catch (const NumericalError& e) {
    throw NumericalError(naming(path, e.what()));
  }
}

/// "" if argv names a subcommand of `app` (or asks for help or the version); otherwise
/// one line: "give a command: ..." or "unknown command 'x' (commands: ...)".
std::string check_command(const CLI::App& app, int argc, char** argv);

/// The message of a parse error, one line, with "did you mean --target?" for an unknown
/// option close to a known one of the subcommand that was given.
std::string explain_parse_error(const CLI::App& app, const CLI::ParseError& error);

/// The number of worker threads to use for `requested` (0: all cores): at most the
/// machine's cores, with one warning line (unless `quiet`) when more were asked for.
int capped_threads(int requested, bool quiet);

}  // namespace specsimp::cli
