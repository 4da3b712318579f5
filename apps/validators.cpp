// SPDX-License-Identifier: GPL-3.0-or-later
#include "validators.h"

#include <specsimp/io.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

namespace specsimp::cli {

namespace {

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

/// Parses the whole of `text` as a double; false if it is not a number.
bool parse_real(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

}  // namespace

CLI::Validator real_in(double lo, double hi, bool open_low, bool open_high) {
  const std::string range = std::string(open_low ? "(" : "[") + number_text(lo) + ", " +
                            number_text(hi) + (open_high ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        const bool ok = parse_real(text, &v) && std::isfinite(v) && (open_low ? v > lo : v >= lo) &&
                        (open_high ? v < hi : v <= hi);
        return ok ? std::string() : "expected a number in " + range + ", got '" + text + "'";
      },
      "in " + range);
}

CLI::Validator finite_real() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        return parse_real(text, &v) && std::isfinite(v)
                   ? std::string()
                   : "expected a finite number, got '" + text + "'";
      },
      "finite");
}

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        const bool ok =
            !text.empty() && end == text.c_str() + text.size() && errno == 0 && v >= lo && v <= hi;
        return ok ? std::string() : "expected an integer in " + range + ", got '" + text + "'";
      },
      "in " + range);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string fmt(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

void check_writable(const std::string& path, const std::vector<std::string>& extensions,
                    const std::string& option, const std::string& what) {
  namespace fs = std::filesystem;
  std::string list;
  for (std::size_t i = 0; i < extensions.size(); ++i)
    list += (i == 0 ? "" : i + 1 == extensions.size() ? " or " : ", ") + extensions[i];
  std::error_code ec;
  if ((!path.empty() && path.back() == '/') || fs::is_directory(path, ec))
    throw ParameterError(option + " " + path + " is a directory; give a file name (" + list + ")");
  const std::string ext = lower_extension(path);
  if (!extensions.empty() &&
      std::find(extensions.begin(), extensions.end(), ext) == extensions.end())
    throw ParameterError(option + " " + path + ": " +
                         (ext.empty() ? "no file extension" : "cannot write '" + ext + "' files") +
                         "; " + what + " can be written as " + list);
  check_output_path(path);
}

void check_not_input(const std::string& input, const std::string& output, const std::string& option,
                     bool overwrite) {
  std::error_code ec;
  if (overwrite || !std::filesystem::equivalent(input, output, ec)) return;
  throw ParameterError(option + " " + output + " is the input file " + input +
                       "; give another output, or --overwrite to replace the input");
}

std::string naming(const std::string& path, const std::string& message) {
  if (message.find(path) != std::string::npos) return message;
  return path + ": " + message;
}

namespace {

/// Levenshtein distance.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string command_list(const CLI::App& app) {
  std::string list;
  const auto subs = app.get_subcommands([](const CLI::App*) { return true; });
  for (std::size_t i = 0; i < subs.size(); ++i)
    list += (i == 0 ? "" : i + 1 == subs.size() ? " or " : ", ") + subs[i]->get_name();
  return list;
}

}  // namespace

std::string check_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "give a command: " + command_list(app);
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return "";  // --help, --version, or CLI11's own error
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == first) return "";
  return "unknown command '" + first + "' (commands: " + command_list(app) + ")";
}

std::string explain_parse_error(const CLI::App& app, const CLI::ParseError& error) {
  std::string msg = error.what();
  for (char& c : msg)
    if (c == '\n') c = ' ';
  if (!dynamic_cast<const CLI::ExtrasError*>(&error)) return msg;
  // Which subcommand was given, and the closest of its options to each unknown one.
  const CLI::App* given = nullptr;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->parsed()) given = sub;
  if (!given) return msg;
  std::string hints;
  std::istringstream words(msg.substr(msg.find(':') + 1));
  for (std::string word; words >> word;) {
    if (word.size() < 3 || word.rfind("--", 0) != 0) continue;
    std::string best;
    std::size_t best_distance = 3;  // suggest only close names
    for (const CLI::Option* o : given->get_options()) {
      for (const std::string& name : o->get_lnames()) {
        const std::size_t d = edit_distance(word.substr(2), name);
        if (d < best_distance) best_distance = d, best = "--" + name;
      }
    }
    hints +=
        "unknown option " + word + (best.empty() ? "" : " (did you mean " + best + "?)") + "; ";
  }
  if (hints.empty()) return msg;
  return hints.substr(0, hints.size() - 2);
}

int capped_threads(int requested, bool quiet) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (requested <= cores) return requested;
  if (!quiet)
    std::fprintf(stderr, "specsimp: warning: --threads %d is more than the %d cores; using %d\n",
                 requested, cores, cores);
  return cores;
}

}  // namespace specsimp::cli
