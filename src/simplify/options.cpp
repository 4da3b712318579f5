// SPDX-License-Identifier: GPL-3.0-or-later
// The table of simplify()'s options (options.h) and the checks and texts made from it.
#include <specsimp/errors.h>
#include <specsimp/options.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <type_traits>

namespace specsimp {
namespace {

constexpr double kIndexMax = std::numeric_limits<Index>::max();

/// Reads a member as an OptionValue: integers as long long, reals as double.
template <class T>
OptionValue to_value(const T& v) {
  if constexpr (std::is_same_v<T, bool>)
    return v;
  else if constexpr (std::is_integral_v<T>)
    return static_cast<long long>(v);
  else
    return v;  // double, std::vector<double>
}

template <class T>
T from_value(const OptionValue& v) {
  if constexpr (std::is_same_v<T, bool>)
    return std::get<bool>(v);
  else if constexpr (std::is_integral_v<T>)
    return static_cast<T>(std::get<long long>(v));
  else
    return std::get<T>(v);
}

/// get/set of a plain member.
template <class T>
void bind(OptionSpec& row, T& (*member)(SimplifyOptions&)) {
  row.get = [member](const SimplifyOptions& o) -> std::optional<OptionValue> {
    return to_value(member(const_cast<SimplifyOptions&>(o)));
  };
  row.set = [member](SimplifyOptions& o, const std::optional<OptionValue>& v) {
    if (v) member(o) = from_value<T>(*v);
  };
}

/// get/set of an std::optional member (automatic when unset).
template <class T>
void bind(OptionSpec& row, std::optional<T>& (*member)(SimplifyOptions&)) {
  row.automatic = true;
  row.get = [member](const SimplifyOptions& o) -> std::optional<OptionValue> {
    const std::optional<T>& m = member(const_cast<SimplifyOptions&>(o));
    if (!m) return std::nullopt;
    return to_value(*m);
  };
  row.set = [member](SimplifyOptions& o, const std::optional<OptionValue>& v) {
    if (v)
      member(o) = from_value<T>(*v);
    else
      member(o).reset();
  };
}

struct Row {
  OptionSpec spec;
  Row(const char* key, const char* flag, OptionType type, OptionGroup group, const char* help) {
    spec.key = key;
    spec.flag = flag;
    spec.type = type;
    spec.group = group;
    spec.help = help;
  }
  Row& range(double lo, double hi, bool lo_open = false, bool hi_open = false) {
    spec.min = lo;
    spec.max = hi;
    spec.min_open = lo_open;
    spec.max_open = hi_open;
    return *this;
  }
  Row& methods(std::vector<SimplifyMethod> m) {
    spec.methods = std::move(m);
    return *this;
  }
  Row& automatic(const char* text) {
    spec.automatic_help = text;
    return *this;
  }
  Row& negated() {
    spec.flag_negates = true;
    return *this;
  }
  template <class T>
  Row& member(T& (*m)(SimplifyOptions&)) {
    bind(spec, m);
    return *this;
  }
};

/// "30 for fast, 15 for exact and lowpass": a MethodInfo field's non-zero defaults, the
/// methods sharing a value named together.
std::string method_defaults(int MethodInfo::*field) {
  std::vector<std::pair<int, std::vector<std::string>>> groups;
  for (const MethodInfo& m : simplify_methods()) {
    if (m.*field == 0) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.first == m.*field; });
    if (it == groups.end())
      groups.push_back({m.*field, {m.name}});
    else
      it->second.push_back(m.name);
  }
  std::string text;
  for (const auto& [value, names] : groups) {
    text += (text.empty() ? "" : ", ") + std::to_string(value) + " for ";
    for (size_t i = 0; i < names.size(); ++i)
      text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  }
  return text;
}

using M = SimplifyMethod;
const std::vector<M> kSpectral = {M::Fast, M::Exact, M::Lowpass};  // methods with a k
const std::vector<M> kPartitioned = {M::Fast, M::Exact};

std::vector<OptionSpec> make_table() {
  using T = OptionType;
  using G = OptionGroup;
  std::vector<Row> rows;
  auto row = [&rows](const char* key, const char* flag, OptionType type, OptionGroup group,
                     const char* help) -> Row& {
    return rows.emplace_back(key, flag, type, group, help);
  };

  Row& method = row("method", "--method", T::Choice, G::Essentials, "");
  for (const MethodInfo& m : simplify_methods()) method.spec.choices.push_back(m.name);
  method.spec.get = [](const SimplifyOptions& o) -> std::optional<OptionValue> {
    return std::string(method_name(o.method));
  };
  method.spec.set = [](SimplifyOptions& o, const std::optional<OptionValue>& v) {
    if (v) o.method = method_from_name(std::get<std::string>(*v));
  };
  row("target", "--target", T::Integer, G::Essentials, "Vertices to keep (this or ratio)")
      .range(1, kIndexMax)
      .member(+[](SimplifyOptions & o) -> auto& { return o.target_vertices; });
  row("ratio", "--ratio", T::Real, G::Essentials,
      "Fraction of the input's vertices to keep (this or target)")
      .range(0, 1, true, true)
      .member(+[](SimplifyOptions & o) -> auto& { return o.ratio; });
  row("k", "--k", T::Integer, G::Essentials, "Eigenvalues preserved per partition")
      .range(1, 500)
      .methods(kSpectral)
      .automatic("")
      .member(+[](SimplifyOptions & o) -> auto& { return o.k; });
  row("partitions", "--partitions", T::Integer, G::Essentials, "Partitions at the finest level")
      .range(1, 1000000)
      .methods(kPartitioned)
      .automatic(
          "one per vertices_per_partition input vertices; fast: one for targets of at most 1.5 % "
          "of a one-component input of at most one_partition_vertices (250,000) vertices, and "
          "on a larger one for targets of at most 1.5 % of that bound one from there")
      .member(+[](SimplifyOptions & o) -> auto& { return o.partitions; });
  row("vertices_per_partition", "--vertices-per-partition", T::Integer, G::Essentials,
      "Input vertices per partition when partitions is automatic")
      .range(1, kIndexMax)
      .methods(kPartitioned)
      .automatic("")
      .member(+[](SimplifyOptions & o) -> auto& { return o.vertices_per_partition; });
  row("threads", "--threads", T::Integer, G::Essentials, "Worker threads (0: all cores)")
      .range(0, 1024)
      .member(+[](SimplifyOptions & o) -> auto& { return o.threads; });

  Row& cost = row("cost", "--cost", T::Choice, G::Tuning, "Eigenvalue distance");
  cost.spec.choices = {"levd", "l2"};
  cost.spec.methods = kPartitioned;
  cost.spec.get = [](const SimplifyOptions& o) -> std::optional<OptionValue> {
    return std::string(o.cost == SpectralCost::L2 ? "l2" : "levd");
  };
  cost.spec.set = [](SimplifyOptions& o, const std::optional<OptionValue>& v) {
    if (v) o.cost = std::get<std::string>(*v) == "l2" ? SpectralCost::L2 : SpectralCost::Levd;
  };
  row("max_dihedral", "--max-dihedral", T::Real, G::Tuning,
      "Dihedral-angle limit in degrees (legality rule 4)")
      .range(0, 180)
      .member(+[](SimplifyOptions & o) -> auto& { return o.legality.max_dihedral_degrees; });
  row("surface_check", "--no-surface-check", T::Flag, G::Tuning,
      "Refuse collapses that turn a triangle against the input surface where it lies "
      "(legality rule 5; every method)")
      .negated()
      .member(+[](SimplifyOptions & o) -> auto& { return o.legality.check_input_surface; });
  row("polish", "--polish", T::Integer, G::Tuning,
      "Steps of the spectral polish after simplifying (every method): the output's vertices "
      "move, within polish_move of their edges, to make the functional map over the first "
      "polish_k eigenvectors orthonormal and keep those eigenvalues; outputs of at most "
      "10,000 vertices; 0: none")
      .range(0, 10000)
      .automatic("30 on a strong reduction by the fast method (target at most 1.5 % of the "
                 "input and 2,000 vertices, input at most 300,000), else 0")
      .member(+[](SimplifyOptions & o) -> auto& { return o.polish.steps; });
  row("polish_k", "--polish-k", T::Integer, G::Tuning,
      "Eigenvectors the polish matches (at most half the output's vertices)")
      .range(1, 1000)
      .member(+[](SimplifyOptions & o) -> auto& { return o.polish.k; });
  row("polish_move", "--polish-move", T::Real, G::Tuning,
      "How far the polish may move a vertex, in its mean edge lengths")
      .range(0, 1, true, false)
      .member(+[](SimplifyOptions & o) -> auto& { return o.polish.max_move; });

  const std::vector<M> fast = {M::Fast};
  row("placements", "--placements", T::RealList, G::Fast,
      "Merged positions tried, as alpha in (1-alpha) u + alpha v")
      .range(0, 1)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.placements; });
  row("refresh_fraction", "--refresh", T::Real, G::Fast,
      "Exact eigensolve after losing this fraction of a partition")
      .range(0.001, 1)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.refresh_fraction; });
  row("placement_margin", "--placement-margin", T::Real, G::Fast,
      "Correct only the placements whose screened cost is within this relative margin of "
      "the best one (negative: all)")
      .range(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity())
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.placement_margin; });
  row("global_stage", "--global-stage", T::Real, G::Fast,
      "Partitioned meshes: the partitions stop at this many times the target (automatic "
      "partitions: no later than at 1,000 vertices each, 20,000 in all) and one partition "
      "over the whole mesh finishes (<= 1: none)")
      .range(0, 1000)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.global_stage; });
  row("final_stage", "--final-stage", T::Real, G::Fast,
      "One-partition meshes: the level stops at this many times the target and a final "
      "stage with more eigenvalues finishes (a strong reduction's: no later than at 20,000 "
      "vertices after a whole-mesh level or with 100 eigenvalues; <= 1: none)")
      .range(0, 1000)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.final_stage; });
  row("one_partition_vertices", "--one-partition-vertices", T::Integer, G::Fast,
      "Strong reductions (target at most 1.5 % of this or of the input) of a one-component "
      "input with automatic partitions: one partition over the whole mesh from at most this "
      "many vertices, a larger input partitioned down to it first (time and memory grow "
      "with it)")
      .range(1, kIndexMax)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.one_partition_vertices; });
  row("global_k", "--global-k", T::Integer, G::Fast, "Eigenvalues of the global or final stage")
      .range(1, 500)
      .methods(fast)
      .automatic(
          "target/20 in [k, 100]; one partition 2k (strong reductions: the larger); at most "
          "target/3")
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.global_k; });
  row("cost_head", "--cost-head", T::Integer, G::Fast,
      "Eigenvalues the key weighs by L_evd's terms, those beyond by their relative error "
      "(0: none)")
      .range(0, 500)
      .methods(fast)
      .automatic("k/2 in the final stage, none elsewhere")
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.cost_head; });
  row("step_weight", "--step-weight", T::Real, G::Fast,
      "Weight of a collapse's own spectral change (L_evd between the spectra before and "
      "after) beside its change of the distance to the input's spectrum (0: that change "
      "alone)")
      .range(0, 1e12)
      .methods(fast)
      .automatic("2 on one-partition meshes, 0 on partitioned ones")
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.step_weight; });
  row("geometric_weight", "--geometric-weight", T::Real, G::Fast,
      "Weight of the plane-quadric (shape) error beside the spectral cost in a collapse's "
      "key (0: spectral cost alone)")
      .range(0, 1e12)
      .methods(fast)
      .automatic("30 on one-partition meshes, 300 on partitioned ones")
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.geometric_weight; });
  row("rescore_every", "--rescore-every", T::Integer, G::Fast,
      "Re-estimate all candidates after this many collapses (0: local only)")
      .range(0, 1000000000)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.rescore_every; });
  row("screening", "--no-screening", T::Flag, G::Fast,
      "Correct only the estimate of the candidate at the top of the queue (off: every "
      "candidate's; slower, slightly better)")
      .negated()
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.screening; });
  row("local_correction", "--no-local-correction", T::Flag, G::Fast,
      "Enrich the estimates with the hat functions around the merged vertex (off: plain "
      "first-order estimates)")
      .negated()
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.local_correction; });
  row("scale_invariant", "--raw-eigenvalues", T::Flag, G::Fast,
      "Compare eigenvalues at the scale of the input's area, charging a collapse that "
      "shrinks the surface for it (off: the eigenvalues as they are)")
      .negated()
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.scale_invariant; });
  row("key_seed", "--key-seed", T::Integer, G::Fast,
      "Break near-ties between collapses another way: keys moved by at most 1e-5 "
      "(relative), fixed per edge and seed; other seeds, other outputs of the same "
      "expected quality (0: none)")
      .range(0, 1000000000)
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.key_seed; });
  row("part_optimum", "--no-part-optimum", T::Flag, G::Fast,
      "Meshes of several components: the parts other than the largest also try the "
      "position minimising the plane quadrics, off the edge (off: on the edges only)")
      .negated()
      .methods(fast)
      .member(+[](SimplifyOptions & o) -> auto& { return o.fast.part_optimum; });

  const std::vector<M> exact = {M::Exact};
  row("similar", "--similar", T::Integer, G::Exact, "Similar collapses after each full sweep (x)")
      .range(0, 1000)
      .methods(exact)
      .member(+[](SimplifyOptions & o) -> auto& { return o.exact.similar; });
  row("candidates", "--candidates", T::Integer, G::Exact,
      "Candidate set for the similar collapses (n)")
      .range(1, 100000)
      .methods(exact)
      .member(+[](SimplifyOptions & o) -> auto& { return o.exact.candidates; });

  std::vector<OptionSpec> table;
  for (Row& r : rows) table.push_back(std::move(r.spec));
  for (OptionSpec& s : table) {
    if (s.key == "k")
      s.automatic_help = method_defaults(&MethodInfo::default_k) + ", at most #vertices / 3";
    if (s.key == "vertices_per_partition")
      s.automatic_help = method_defaults(&MethodInfo::vertices_per_partition);
  }
  return table;
}

/// The shortest text that reads back as v ("150", "0.3", "1e+12").
std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, v);
  return error == std::errc() ? std::string(text, end) : std::to_string(v);
}

bool in_range(const OptionSpec& s, double v) {
  if (!std::isfinite(v)) return false;
  const bool above = s.min_open ? v > s.min : v >= s.min;
  const bool below = s.max_open ? v < s.max : v <= s.max;
  return above && below;
}

[[noreturn]] void refuse(const OptionSpec& s, std::string_view name, const std::string& got) {
  std::string expected;
  switch (s.type) {
    case OptionType::Flag:
      expected = "true or false";
      break;
    case OptionType::Choice:
      for (size_t i = 0; i < s.choices.size(); ++i)
        expected += (i == 0 ? "one of " : ", ") + s.choices[i];
      break;
    case OptionType::RealList:
      expected = "one or more numbers, each " + s.range_text();
      break;
    default:
      expected = s.range_text();
  }
  if (!s.automatic_help.empty()) expected += ", or left automatic";
  throw ParameterError(std::string(name) + ": expected " + expected + ", got " + got);
}

}  // namespace

const char* option_type_name(OptionType type) {
  static const char* const names[] = {"flag", "integer", "real", "real_list", "choice"};
  return names[static_cast<int>(type)];
}

const char* option_group_title(OptionGroup group) {
  static const char* const titles[] = {"Essentials", "Engine tuning", "Engine tuning: fast",
                                       "Engine tuning: exact (thesis)"};
  return titles[static_cast<int>(group)];
}

bool OptionSpec::used_by(SimplifyMethod method) const {
  if (methods.empty()) return true;
  for (SimplifyMethod m : methods)
    if (m == method) return true;
  return false;
}

std::string OptionSpec::range_text() const {
  const bool whole = type == OptionType::Integer;
  const bool unbounded = std::isinf(min) && std::isinf(max);
  if (unbounded) return whole ? "an integer" : "a finite number";
  auto text = [whole](double v) {
    return whole ? std::to_string(static_cast<long long>(v)) : number_text(v);
  };
  const std::string lo = text(min), hi = text(max);
  if (whole && max >= kIndexMax) return min == 1 ? "a positive integer" : "an integer >= " + lo;
  return std::string(whole ? "an integer in " : "a number in ") + (min_open ? "(" : "[") + lo +
         ", " + hi + (max_open ? ")" : "]");
}

const std::vector<OptionSpec>& simplify_option_table() {
  static const std::vector<OptionSpec> table = make_table();
  return table;
}

const OptionSpec& simplify_option(std::string_view key) {
  std::string keys;
  for (const OptionSpec& s : simplify_option_table()) {
    if (s.key == key) return s;
    keys += (keys.empty() ? "" : ", ") + s.key;
  }
  throw ParameterError("unknown option '" + std::string(key) + "' (options: " + keys + ")");
}

std::string option_value_text(const std::optional<OptionValue>& value) {
  if (!value) return "auto";
  return std::visit(
      [](const auto& v) -> std::string {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<V, long long>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<V, double>)
          return number_text(v);
        else if constexpr (std::is_same_v<V, std::string>)
          return v;
        else {
          std::string text;
          for (double a : v) text += (text.empty() ? "" : ",") + number_text(a);
          return text;
        }
      },
      *value);
}

void check_option(const OptionSpec& s, const std::optional<OptionValue>& value,
                  std::string_view name) {
  if (!value) {
    if (!s.automatic) refuse(s, name, "auto");
    return;
  }
  const std::string got = option_value_text(value);
  switch (s.type) {
    case OptionType::Flag:
      if (!std::holds_alternative<bool>(*value)) refuse(s, name, got);
      return;
    case OptionType::Choice: {
      const auto* text = std::get_if<std::string>(&*value);
      if (!text) refuse(s, name, got);
      for (const std::string& c : s.choices)
        if (c == *text) return;
      // The method also takes its aliases (method_from_name()).
      if (s.key == "method") try {
          method_from_name(*text);
          return;
        } catch (const ParameterError&) {
        }
      refuse(s, name, "'" + got + "'");
    }
    case OptionType::Integer: {
      const auto* v = std::get_if<long long>(&*value);
      if (!v || !in_range(s, static_cast<double>(*v))) refuse(s, name, got);
      return;
    }
    case OptionType::Real: {
      const auto* v = std::get_if<double>(&*value);
      if (!v || !in_range(s, *v)) refuse(s, name, got);
      return;
    }
    case OptionType::RealList: {
      const auto* v = std::get_if<std::vector<double>>(&*value);
      if (!v || v->empty()) refuse(s, name, got.empty() ? "none" : got);
      for (double a : *v)
        if (!in_range(s, a)) refuse(s, name, got);
      return;
    }
  }
}

void check_simplify_options(const SimplifyOptions& options) {
  for (const OptionSpec& s : simplify_option_table()) check_option(s, s.get(options), s.key);
  if (options.target_vertices && options.ratio)
    throw ParameterError("target and ratio: give one of them, not both");
}

std::optional<OptionValue> parse_option_value(const OptionSpec& s, std::string_view text,
                                              std::string_view name) {
  const std::string shown = "'" + std::string(text) + "'";
  if (!s.automatic_help.empty() && text == "auto") return std::nullopt;
  auto real = [&](std::string_view t) {
    const std::string copy(t);
    char* end = nullptr;
    const double v = std::strtod(copy.c_str(), &end);
    if (copy.empty() || end != copy.c_str() + copy.size()) refuse(s, name, shown);
    return v;
  };
  std::optional<OptionValue> value;
  switch (s.type) {
    case OptionType::Flag:
      if (text == "true" || text == "1")
        value = true;
      else if (text == "false" || text == "0")
        value = false;
      else
        refuse(s, name, shown);
      break;
    case OptionType::Choice:
      value = std::string(text);
      break;
    case OptionType::Integer: {
      long long v = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (error != std::errc() || end != text.data() + text.size()) refuse(s, name, shown);
      value = v;
      break;
    }
    case OptionType::Real:
      value = real(text);
      break;
    case OptionType::RealList: {
      std::vector<double> list;
      size_t start = 0;
      while (start <= text.size()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        list.push_back(real(text.substr(start, comma - start)));
        start = comma + 1;
      }
      value = list;
      break;
    }
  }
  check_option(s, value, name);
  return value;
}

}  // namespace specsimp
