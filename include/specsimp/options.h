// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file options.h
/// The table of simplify()'s options: one row per option of SimplifyOptions with its
/// name, its command-line flag, its range, its help line, its group and the methods that
/// read it. The command line's options, the library's validation, the report's options
/// and the Python keywords (with their documentation) all come from this table; the
/// defaults are SimplifyOptions' own member initializers.

#include <specsimp/simplify.h>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace specsimp {

/// What an option takes.
enum class OptionType {
  Flag,      ///< true or false
  Integer,   ///< a whole number within [min, max]
  Real,      ///< a finite number within the range
  RealList,  ///< one or more finite numbers, each within the range
  Choice,    ///< one of `choices`
};

/// Lower-case name of a type: "flag", "integer", "real", "real_list", "choice".
const char* option_type_name(OptionType type);

/// Where `specsimp simplify --help` lists an option, in this order.
enum class OptionGroup {
  Essentials,
  Tuning,  ///< every method's tuning (the eigenvalue distance, legality)
  Fast,    ///< the fast engine's tuning
  Exact,   ///< the exact (thesis) engine's tuning
};

/// The title of a group in --help ("Essentials", "Engine tuning", "Engine tuning: fast",
/// "Engine tuning: exact (thesis)").
const char* option_group_title(OptionGroup group);

/// A value of an option; std::nullopt in an std::optional<OptionValue> is "automatic"
/// (the option left unset: chosen per mesh and method, as the help says).
using OptionValue = std::variant<bool, long long, double, std::vector<double>, std::string>;

/// One row of the table.
struct OptionSpec {
  std::string key;   ///< snake_case: the Python keyword, the report's key, messages
  std::string flag;  ///< the command line's long flag ("--refresh", "--no-screening")
  /// For a Flag: the command-line flag sets the option to false (--no-screening turns
  /// `screening` off); the Python keyword takes the value itself.
  bool flag_negates = false;
  OptionType type = OptionType::Integer;
  OptionGroup group = OptionGroup::Essentials;
  /// The methods that read it; empty: every method.
  std::vector<SimplifyMethod> methods;
  double min = 0, max = 0;                  ///< Integer, Real, RealList: the range...
  bool min_open = false, max_open = false;  ///< ...open at either end
  /// May be left automatic (an std::optional member): `automatic_help` says what is
  /// chosen then. Without it the option always has a value (its default).
  bool automatic = false;
  std::vector<std::string> choices;  ///< Choice: the values, the default first
  std::string help;                  ///< one line: what it does
  std::string automatic_help;        ///< automatic: what is chosen when it is left unset
  /// The option's value in `options` (std::nullopt: automatic).
  std::function<std::optional<OptionValue>(const SimplifyOptions&)> get;
  /// Sets it (std::nullopt: automatic; only for automatic options). Unchecked:
  /// check_option() first.
  std::function<void(SimplifyOptions&, const std::optional<OptionValue>&)> set;

  /// Whether `method` reads this option.
  bool used_by(SimplifyMethod method) const;
  /// The range as text: "[0.001, 1]", "(0, 1)", "an integer in [1, 500]".
  std::string range_text() const;
};

/// Every option of SimplifyOptions but `progress` and `progress_seconds`, in --help's
/// order.
const std::vector<OptionSpec>& simplify_option_table();

/// The row of `key`; ParameterError for an unknown key, naming the known ones.
const OptionSpec& simplify_option(std::string_view key);

/// ParameterError unless `value` is one `spec` takes ("NAME: expected ..., got ...", NAME
/// being `name`, the key or the flag as the caller spelled it). std::nullopt is taken by
/// automatic options only.
void check_option(const OptionSpec& spec, const std::optional<OptionValue>& value,
                  std::string_view name);

/// check_option() for every row of the table, and the rules between options (a target
/// or a ratio, not both). ParameterError naming the option by its key.
void check_simplify_options(const SimplifyOptions& options);

/// The value as the command line writes it: "true", "30", "0.3", "0.5,0,1", "levd";
/// "auto" for std::nullopt.
std::string option_value_text(const std::optional<OptionValue>& value);

/// Parses the command line's text for `spec`: "auto" for automatic options (std::nullopt),
/// numbers (lists comma-separated), "true"/"false", a choice. Checked (check_option());
/// ParameterError naming `name`.
std::optional<OptionValue> parse_option_value(const OptionSpec& spec, std::string_view text,
                                              std::string_view name);

}  // namespace specsimp
