// Typed, validating reader of the YAML configuration (DESIGN rule 5).
//
// Used once per process, before any DDS entity exists:
//   ConfigReader r;
//   r.load_file(path);                       // missing or unparsable file -> error
//   r.apply_overrides({"mpc.horizon=40"});   // --set a.b.c=value, value parsed as YAML
//   bind(r, "mpc", &cfg.mpc);                // one small bind() per settings struct
//   r.check_unknown_keys();                  // YAML keys that nothing bound -> error
//   if (!r.ok()) { print format_errors(r.errors()); exit 2; }
//
// Nothing throws to the caller: every problem becomes a ConfigError naming the full key
// path, the offending value, what is allowed (range with its unit, enum names, list size)
// and where the value came from (the file that set it, or --set), so that a user sees all
// of them at once. A key missing from the YAML leaves the destination untouched, i.e. it
// keeps the default of its plain settings struct.
//
// Input is bounded before yaml-cpp builds anything: only regular files (a FIFO or a device
// is refused without blocking) of at most kMaxFileBytes, at most kMaxDepth levels of
// nesting, no alias inside its own anchor (a cycle), at most kMaxNodes nodes with every
// alias expanded (a "billion laughs" file is refused after reading it once).
//
// A bind function for a settings struct looks like
//   void bind(ConfigReader& r, const std::string& prefix, MpcConfig* c) {
//     r.get(join_key(prefix, "horizon"), &c->horizon, Range<int>{1, 128}, "steps");
//     r.get(join_key(prefix, "lm_rad"), &c->lm_rad, Range<double>::open(0.0, kPi), "rad");
//   }
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace kite::config {

// One problem found in the configuration. `key` is the full dotted path ("mpc.horizon",
// "mpc.q_diag[1]"); empty for problems of the file itself. `value` is the offending value
// as written (empty when there is none).
// `source` is where the value came from: the file that set it (the last one, for a key that
// several files set; all of them for a section), "--set", or empty (a default, or a problem
// of the file itself, which `value` names).
struct ConfigError {
  std::string key;
  std::string value;
  std::string message;
  std::string source;
  // "mpc.horizon = 500: out of range, allowed [1, 128] steps (in scenario.yaml)",
  // "... (from --set)".
  std::string to_string() const;
};

// Bounds of the configuration input (a file, a string, a --set value).
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // [bytes] 1 MiB per file
inline constexpr int kMaxDepth = 32;              // [levels] sections and lists, nested
inline constexpr std::size_t kMaxNodes = 100000;  // [nodes] per document, aliases expanded

// One error per line, in the order found.
std::string format_errors(const std::vector<ConfigError>& errors);

// The effective value of one bound key after loading (default or from the YAML).
struct BoundValue {
  std::string key;
  std::string value;   // formatted like YAML ("30", "[1, 2]", "fixed")
  std::string source;  // "default", "file" or "--set"
};

// "a.b" + "c" -> "a.b.c"; an empty prefix gives "c".
std::string join_key(const std::string& prefix, const std::string& name);

// Shortest decimal form that reads back to the same double ("0.01", "1e+05").
std::string format_number(double v);

// Allowed interval of a number, inclusive by default: Range<int>{1, 128}.
template <class T>
struct Range {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
  bool min_open = false;  // true: min itself is not allowed
  bool max_open = false;

  static Range any() { return Range{}; }
  static Range closed(T lo, T hi) { return Range{lo, hi, false, false}; }
  static Range open(T lo, T hi) { return Range{lo, hi, true, true}; }
  static Range closed_open(T lo, T hi) { return Range{lo, hi, false, true}; }
  static Range open_closed(T lo, T hi) { return Range{lo, hi, true, false}; }
  static Range at_least(T lo) { return Range{lo, std::numeric_limits<T>::max(), false, false}; }
  static Range greater_than(T lo) { return Range{lo, std::numeric_limits<T>::max(), true, false}; }
  static Range at_most(T hi) { return Range{std::numeric_limits<T>::lowest(), hi, false, false}; }
  static Range less_than(T hi) { return Range{std::numeric_limits<T>::lowest(), hi, false, true}; }

  bool contains(T v) const {
    const bool lo_ok = min_open ? v > min : v >= min;
    const bool hi_ok = max_open ? v < max : v <= max;
    return lo_ok && hi_ok;
  }
  bool has_min() const { return min != std::numeric_limits<T>::lowest(); }
  bool has_max() const { return max != std::numeric_limits<T>::max(); }
};

// "[1, 128] steps", "> 0 s", "any finite number rad".
std::string describe(const Range<int>& r, const std::string& unit);
std::string describe(const Range<std::int64_t>& r, const std::string& unit);
std::string describe(const Range<double>& r, const std::string& unit);

// Allowed strings of an enumerated key.
struct OneOf {
  std::vector<std::string> values;
};

// Allowed number of elements of a list: SizeRange{2, 2} for a 2-element diagonal.
struct SizeRange {
  std::size_t min = 0;
  std::size_t max = std::numeric_limits<std::size_t>::max();
};

class ConfigReader {
 public:
  ConfigReader();
  ~ConfigReader();
  ConfigReader(ConfigReader&&) noexcept;
  ConfigReader& operator=(ConfigReader&&) noexcept;
  ConfigReader(const ConfigReader&) = delete;
  ConfigReader& operator=(const ConfigReader&) = delete;

  // Replaces the tree by the file's content. Missing, unreadable or malformed file (or a
  // top level that is not a map) -> error, returns false. An empty file is an empty map.
  bool load_file(const std::string& path);
  // Same from a string; `origin` names it in messages (empty: "<string>", and the errors of
  // its values name no source).
  bool load_string(const std::string& yaml, const std::string& origin = "");
  // Overlays a file on the tree loaded so far (e.g. a scenario over default.yaml): sections
  // merge key by key, any other value replaces the earlier one. Same errors as load_file.
  bool merge_file(const std::string& path);
  bool merge_string(const std::string& yaml, const std::string& origin = "");

  // "a.b.c=value": value parsed as a YAML scalar or flow sequence ("[1, 2]"), the path is
  // created if absent. A key that no binding consumes is later reported by
  // check_unknown_keys() as unknown, naming it and saying it came from --set.
  bool apply_override(const std::string& assignment);
  bool apply_overrides(const std::vector<std::string>& assignments);

  // Typed bindings. Each returns true when no error was recorded for the key (a missing key
  // is fine: *out keeps its value). On error *out is left unchanged. Numbers must be finite.
  bool get(const std::string& key, bool* out);
  bool get(const std::string& key, int* out, const Range<int>& range = Range<int>::any(),
           const std::string& unit = "");
  bool get(const std::string& key, std::int64_t* out,
           const Range<std::int64_t>& range = Range<std::int64_t>::any(),
           const std::string& unit = "");
  bool get(const std::string& key, double* out, const Range<double>& range = Range<double>::any(),
           const std::string& unit = "");
  bool get(const std::string& key, std::string* out);
  bool get(const std::string& key, std::string* out, const OneOf& allowed);
  bool get(const std::string& key, std::vector<double>* out, const SizeRange& size,
           const Range<double>& range = Range<double>::any(), const std::string& unit = "");
  bool get(const std::string& key, std::vector<int>* out, const SizeRange& size,
           const Range<int>& range = Range<int>::any(), const std::string& unit = "");
  bool get(const std::string& key, std::vector<std::string>* out, const SizeRange& size);

  // Fixed-size list, e.g. a diagonal of 2 weights.
  template <std::size_t N>
  bool get(const std::string& key, std::array<double, N>* out,
           const Range<double>& range = Range<double>::any(), const std::string& unit = "") {
    std::vector<double> v(out->begin(), out->end());
    const bool ok = get(key, &v, SizeRange{N, N}, range, unit);
    if (ok && v.size() == N) {
      for (std::size_t i = 0; i < N; ++i) (*out)[i] = v[i];
    }
    return ok;
  }

  // An enum spelled by name in the YAML: names = {{"fixed", Mode::kFixed}, ...}.
  template <class E>
  bool get_enum(const std::string& key, E* out,
                const std::vector<std::pair<std::string, E>>& names) {
    OneOf allowed;
    std::string current;
    for (const auto& n : names) {
      allowed.values.push_back(n.first);
      if (n.second == *out) current = n.first;
    }
    if (!get(key, &current, allowed)) return false;
    for (const auto& n : names) {
      if (n.first == current) *out = n.second;
    }
    return true;
  }

  // Marks a key (and everything under it) as handled without binding it, e.g. a section
  // that another program reads. It is then never reported as unknown.
  void consume(const std::string& key);

  // True when the key exists in the tree (from file or override).
  bool has(const std::string& key) const;

  // For checks that involve several keys, or a settings struct's validate() message.
  void add_error(const std::string& key, const std::string& value, const std::string& message);
  // Adds `message` (if not empty) under `key`; meant for `r.add_validation("mpc", s.validate())`.
  void add_validation(const std::string& key, const std::string& message);

  // Records an "unknown key" error for every key of the tree that no get()/consume() has
  // touched, naming its full path (the highest unknown node, e.g. "mpc.horizn" or "foo").
  void check_unknown_keys();

  bool ok() const { return errors_.empty(); }
  const std::vector<ConfigError>& errors() const { return errors_; }
  // Every bound key with its effective value, in binding order.
  const std::vector<BoundValue>& values() const { return values_; }
  const std::string& origin() const { return origin_; }

 private:
  struct Impl;
  bool merge_file_as(const std::string& path, const std::string& option);
  void record(const std::string& key, const std::string& value, bool from_tree);
  std::string source_of(const std::string& key) const;
  void add_error_from(const std::string& key, const std::string& value, const std::string& message,
                      const std::string& source);

  std::unique_ptr<Impl> impl_;
  std::string origin_;
  std::vector<ConfigError> errors_;
  std::vector<BoundValue> values_;
  std::set<std::string> consumed_;
  std::set<std::string> overridden_;
};

}  // namespace kite::config
