#include "config/config_reader.hpp"
#include "config/yaml_file.hpp"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <cerrno>
#include <cstring>
#include <map>
#include <sstream>

namespace kite::config {

namespace {

constexpr std::size_t kMaxShownValue = 80;  // long values are cut in messages

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : key) {
    if (c == '.') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

bool valid_segment(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// Appends n to *out as flow YAML, stopping as soon as *out holds more than `limit`
// characters: the cost is bounded by the limit whatever the node (a shared alias expanded a
// million times, a deep nesting), as every visited node adds at least one character.
void append_node(const YAML::Node& n, std::size_t limit, std::string* out) {
  if (out->size() > limit) return;
  if (!n.IsDefined() || n.IsNull()) {
    *out += "null";
  } else if (n.IsScalar()) {
    out->append(n.Scalar(), 0, limit + 1 - out->size());  // size() <= limit here
  } else if (n.IsSequence()) {
    *out += "[";
    bool first = true;
    for (const auto& e : n) {
      if (out->size() > limit) return;
      if (!first) *out += ", ";
      first = false;
      append_node(e, limit, out);
    }
    *out += "]";
  } else if (n.IsMap()) {
    *out += "{";
    bool first = true;
    for (const auto& kv : n) {
      if (out->size() > limit) return;
      if (!first) *out += ", ";
      first = false;
      append_node(kv.first, limit, out);
      *out += ": ";
      append_node(kv.second, limit, out);
    }
    *out += "}";
  }
}

std::string format_node(const YAML::Node& n) {
  std::string out;
  append_node(n, kMaxShownValue, &out);
  if (out.size() > kMaxShownValue) out = out.substr(0, kMaxShownValue - 3) + "...";
  return out;
}

std::string kind_of(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a section";
  if (n.IsNull()) return "nothing";
  return "a scalar";
}

bool parse_bool(const std::string& s, bool* out) {
  if (s == "true" || s == "True" || s == "TRUE") {
    *out = true;
    return true;
  }
  if (s == "false" || s == "False" || s == "FALSE") {
    *out = false;
    return true;
  }
  return false;
}

template <class T>
bool parse_number(const YAML::Node& n, T* out) {
  if (!n.IsScalar()) return false;
  try {
    *out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1);
  std::vector<std::size_t> cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

template <class T>
std::string format_value(T v) {
  return std::to_string(v);
}
template <>
std::string format_value<double>(double v) {
  return format_number(v);
}

template <class T>
std::string describe_impl(const Range<T>& r, const std::string& unit, const char* any) {
  std::string s;
  if (r.has_min() && r.has_max()) {
    s = std::string(r.min_open ? "(" : "[") + format_value(r.min) + ", " + format_value(r.max) +
        (r.max_open ? ")" : "]");
  } else if (r.has_min()) {
    s = std::string(r.min_open ? "> " : ">= ") + format_value(r.min);
  } else if (r.has_max()) {
    s = std::string(r.max_open ? "< " : "<= ") + format_value(r.max);
  } else {
    s = any;
  }
  if (!unit.empty()) s += " " + unit;
  return s;
}

}  // namespace

namespace {

template <class T>
const char* number_kind() {
  return std::is_same<T, double>::value ? "a number" : "an integer";
}

// Type, finiteness and range of one scalar number; returns the error message or "".
template <class T>
std::string check_number(const YAML::Node& n, const Range<T>& range, const std::string& unit,
                         T* v) {
  if (!parse_number(n, v)) {
    return std::string("expected ") + number_kind<T>() +
           (n.IsScalar() ? "" : ", found " + kind_of(n)) + ", allowed " + describe(range, unit);
  }
  if constexpr (std::is_same<T, double>::value) {
    if (!std::isfinite(*v)) return "not a finite number, allowed " + describe(range, unit);
  }
  if (!range.contains(*v)) return "out of range, allowed " + describe(range, unit);
  return "";
}

std::string describe_size(const SizeRange& s, const char* what) {
  if (s.min == s.max) return "a list of exactly " + std::to_string(s.min) + " " + what;
  if (s.max == std::numeric_limits<std::size_t>::max()) {
    return "a list of at least " + std::to_string(s.min) + " " + what;
  }
  return "a list of " + std::to_string(s.min) + " to " + std::to_string(s.max) + " " + what;
}

template <class T>
std::string format_list(const std::vector<T>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ", ";
    if constexpr (std::is_same<T, std::string>::value) {
      s += v[i];
    } else {
      s += format_value(v[i]);
    }
  }
  return s + "]";
}

}  // namespace

struct ConfigReader::Impl {
  YAML::Node root{YAML::NodeType::Map};
  // Full path of every leaf of root -> the file that set it, or "--set".
  std::map<std::string, std::string> sources;
  std::vector<std::string> source_order;  // the files in the order merged, then "--set"

  void note_source(const std::string& source) {
    if (std::find(source_order.begin(), source_order.end(), source) == source_order.end()) {
      source_order.push_back(source);
    }
  }

  enum class Found { kMissing, kYes, kBadParent };

  // Walks the dotted path without creating nodes. On kBadParent, *bad is the path of the
  // ancestor that is not a section and *out that ancestor.
  Found find(const std::string& key, YAML::Node* out, std::string* bad) const {
    const std::vector<std::string> segs = split_key(key);
    YAML::Node cur;
    cur.reset(root);
    std::string path;
    for (const auto& seg : segs) {
      if (!cur.IsMap()) {
        *bad = path;
        out->reset(cur);
        return Found::kBadParent;
      }
      const YAML::Node& ccur = cur;
      const YAML::Node next = ccur[seg];
      if (!next.IsDefined()) return Found::kMissing;
      cur.reset(next);
      path = join_key(path, seg);
    }
    out->reset(cur);
    return Found::kYes;
  }

  enum class Lookup { kFound, kMissing, kError };

  // Front part of every get(): marks the key consumed, finds its node, records the default
  // when missing, and reports a non-section ancestor or an empty value.
  Lookup lookup(ConfigReader* self, const std::string& key, const std::string& default_value,
                const std::string& expected, YAML::Node* n) const {
    self->consumed_.insert(key);
    std::string bad;
    const Found f = find(key, n, &bad);
    if (f == Found::kBadParent) {
      self->add_error(bad, format_node(*n),
                      "expected a section containing '" + key + "', found " + kind_of(*n));
      return Lookup::kError;
    }
    if (f == Found::kMissing) {
      self->record(key, default_value, false);
      return Lookup::kMissing;
    }
    if (n->IsNull()) {
      self->add_error(key, "", "no value given" + expected);
      return Lookup::kError;
    }
    return Lookup::kFound;
  }

  template <class T>
  bool get_number(ConfigReader* self, const std::string& key, T* out, const Range<T>& range,
                  const std::string& unit) const {
    YAML::Node n;
    const Lookup l =
        lookup(self, key, format_value(*out),
               std::string(", expected ") + number_kind<T>() + " in " + describe(range, unit), &n);
    if (l != Lookup::kFound) return l == Lookup::kMissing;
    T v{};
    const std::string err = check_number(n, range, unit, &v);
    if (!err.empty()) {
      self->add_error(key, format_node(n), err);
      return false;
    }
    *out = v;
    self->record(key, format_value(v), true);
    return true;
  }

  // A list of `what` ("numbers") of `size` elements, each checked by check(node, &elem),
  // which returns "" or the error of that element.
  template <class T, class Check>
  bool get_list(ConfigReader* self, const std::string& key, std::vector<T>* out,
                const SizeRange& size, const std::string& expected, Check check) const {
    YAML::Node n;
    const Lookup l = lookup(self, key, format_list(*out), ", " + expected, &n);
    if (l != Lookup::kFound) return l == Lookup::kMissing;
    if (!n.IsSequence() || n.size() < size.min || n.size() > size.max) {
      self->add_error(key, format_node(n), expected);
      return false;
    }
    std::vector<T> v(n.size());
    bool ok = true;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string err = check(n[i], &v[i]);
      if (!err.empty()) {
        self->add_error(key + "[" + std::to_string(i) + "]", format_node(n[i]), err);
        ok = false;
      }
    }
    if (!ok) return false;
    *out = v;
    self->record(key, format_list(v), true);
    return true;
  }

  template <class T>
  bool get_number_list(ConfigReader* self, const std::string& key, std::vector<T>* out,
                       const SizeRange& size, const Range<T>& range,
                       const std::string& unit) const {
    const char* what = std::is_same<T, double>::value ? "numbers" : "integers";
    return get_list(self, key, out, size,
                    "expected " + describe_size(size, what) + " in " + describe(range, unit),
                    [&](const YAML::Node& e, T* v) { return check_number(e, range, unit, v); });
  }
};

std::string ConfigError::to_string() const {
  std::string s;
  if (!key.empty()) {
    s = key;
    if (!value.empty()) s += " = " + value;
    s += ": ";
  } else if (!value.empty()) {
    s = value + ": ";
  }
  s += message;
  if (source == "--set") {
    s += " (from --set)";
  } else if (!source.empty()) {
    s += " (in " + source + ")";
  }
  return s;
}

std::string format_errors(const std::vector<ConfigError>& errors) {
  std::string out;
  for (const auto& e : errors) {
    out += e.to_string();
    out += '\n';
  }
  return out;
}

std::string join_key(const std::string& prefix, const std::string& name) {
  if (prefix.empty()) return name;
  if (name.empty()) return prefix;
  return prefix + "." + name;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  int prec = 1;
  for (; prec < 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  // Plain notation for everyday magnitudes: 100000 rather than 1e+05.
  const double mag = std::fabs(v);
  if (mag >= 1e-4 && mag < 1e15) {
    const int exponent = static_cast<int>(std::floor(std::log10(mag)));
    prec = std::max(prec, exponent + 1);
  }
  std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
  return buf;
}

std::string describe(const Range<int>& r, const std::string& unit) {
  return describe_impl(r, unit, "any integer");
}
std::string describe(const Range<std::int64_t>& r, const std::string& unit) {
  return describe_impl(r, unit, "any integer");
}
std::string describe(const Range<double>& r, const std::string& unit) {
  return describe_impl(r, unit, "any finite number");
}

ConfigReader::ConfigReader() : impl_(std::make_unique<Impl>()) {}
ConfigReader::~ConfigReader() = default;
ConfigReader::ConfigReader(ConfigReader&&) noexcept = default;
ConfigReader& ConfigReader::operator=(ConfigReader&&) noexcept = default;

namespace {

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string not_regular(mode_t mode) {
  return std::string("is ") + file_kind(mode) + ", expected a regular YAML file";
}

ConfigError file_error(const std::string& option, const std::string& path,
                       const std::string& message) {
  return ConfigError{option, path, message, ""};
}

std::string too_large() {
  return "larger than " + std::to_string(kMaxFileBytes) + " bytes (" +
         std::to_string(kMaxFileBytes >> 20) + " MiB), the limit of a config file";
}

// Reads a whole file, or says why not (as a ConfigError naming the command-line option).
// Only a regular file of at most kMaxFileBytes: stat() first, then open with O_NONBLOCK
// (a FIFO that appeared in between never blocks the open) and fstat() the descriptor, so
// that what is read is what was checked; reading stops one byte past the limit (a file
// that grows meanwhile, /proc files that report size 0).
bool read_file(const std::string& path, const std::string& option, std::string* text,
               ConfigError* err) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    *err = file_error(option, path,
                      e == ENOENT ? std::string("config file not found")
                                  : std::string("cannot open config file: ") + std::strerror(e));
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    *err = file_error(option, path, not_regular(st.st_mode));
    return false;
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxFileBytes) {
    *err = file_error(option, path, too_large());
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    *err =
        file_error(option, path, std::string("cannot open config file: ") + std::strerror(errno));
    return false;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    *err = file_error(option, path, not_regular(st.st_mode));
    return false;
  }
  text->clear();
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *err =
          file_error(option, path, std::string("cannot read config file: ") + std::strerror(errno));
      return false;
    }
    if (n == 0) break;
    text->append(buf, static_cast<std::size_t>(n));
    if (text->size() > kMaxFileBytes) {
      *err = file_error(option, path, too_large());
      return false;
    }
  }
  return true;
}

// Thrown by BoundsCheck to stop the parser at the first violation.
struct BoundsExceeded {
  std::string message;
};

// A first pass over the document's events, before yaml-cpp builds any node: depth, alias
// cycles and the expanded size are checked while parsing, and parsing stops at the first
// violation. Sizes and heights of every closed anchor are kept, so an alias costs O(1)
// however large its expansion (the "billion laughs" file: 9 anchors of 9 aliases each).
class BoundsCheck : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                const std::string&) override {
    leaf(m, a);
  }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    if (a < open_.size() && open_[a]) {
      throw BoundsExceeded{at(m) + "alias inside its own anchor (a recursive structure)"};
    }
    const Closed c = a < closed_.size() ? closed_[a] : Closed{1, 1};
    add(m, c.size, c.height);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                       YAML::EmitterStyle::value) override {
    start(m, a);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                  YAML::EmitterStyle::value) override {
    start(m, a);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Closed {
    std::uint64_t size;  // nodes, aliases expanded
    int height;          // levels, 1 for a scalar
  };
  struct Frame {
    YAML::anchor_t anchor;
    std::uint64_t size;
    int height;
  };

  static std::string at(const YAML::Mark& m) {
    return "line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ": ";
  }
  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1, 1);
    close_anchor(a, Closed{1, 1});
  }
  void start(const YAML::Mark& m, YAML::anchor_t a) {
    if (static_cast<int>(stack_.size()) >= kMaxDepth) {
      throw BoundsExceeded{at(m) + "nested deeper than " + std::to_string(kMaxDepth) + " levels"};
    }
    if (a != 0) {
      if (open_.size() <= a) open_.resize(a + 1, false);
      open_[a] = true;
    }
    count(m, 1);
    stack_.push_back(Frame{a, 1, 1});
  }
  void end() {
    const Frame f = stack_.back();
    stack_.pop_back();
    if (f.anchor != 0) open_[f.anchor] = false;
    close_anchor(f.anchor, Closed{f.size, f.height});
    add_to_parent(f.size, f.height);  // counted into total_ as they came
  }
  void close_anchor(YAML::anchor_t a, const Closed& c) {
    if (a == 0) return;
    if (closed_.size() <= a) closed_.resize(a + 1, Closed{1, 1});
    closed_[a] = c;
  }
  // A node (or an expanded alias) of `size` nodes and `height` levels below the open
  // frames.
  void add(const YAML::Mark& m, std::uint64_t size, int height) {
    if (static_cast<int>(stack_.size()) + height > kMaxDepth + 1) {
      throw BoundsExceeded{at(m) + "nested deeper than " + std::to_string(kMaxDepth) +
                           " levels (aliases expanded)"};
    }
    count(m, size);
    add_to_parent(size, height);
  }
  void count(const YAML::Mark& m, std::uint64_t size) {
    total_ += size;  // size <= kMaxNodes + 1: no overflow
    if (total_ > kMaxNodes) {
      throw BoundsExceeded{at(m) + "more than " + std::to_string(kMaxNodes) +
                           " nodes with every alias expanded"};
    }
  }
  void add_to_parent(std::uint64_t size, int height) {
    if (stack_.empty()) return;
    Frame& p = stack_.back();
    p.size = std::min<std::uint64_t>(p.size + size, kMaxNodes + 1);
    p.height = std::max(p.height, height + 1);
  }

  std::vector<Frame> stack_;
  std::vector<bool> open_;
  std::vector<Closed> closed_;
  std::uint64_t total_ = 0;
};

// yaml-cpp's scanner reads a whole run of flow openings ("[[[[...") before the parser sees
// the first one (each may start a simple key), holding a token per bracket: 2 s and 250 MB
// for 1 MiB of '['. So the flow nesting is bounded on the raw text first: brackets outside
// quotes and comments. Brackets inside plain scalars ("a[1]") are counted too, which can
// only refuse a document that nests 32 of them.
std::string check_flow_depth(const std::string& yaml) {
  int depth = 0;
  int line = 1;
  int column = 0;
  char quote = 0;  // ' or " while inside a quoted scalar
  bool comment = false;
  char prev = '\n';
  for (std::size_t i = 0; i < yaml.size(); ++i) {
    const char c = yaml[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
    } else if (comment) {
    } else if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;  // an escaped character (a newline there is a line too, rare enough to ignore)
        ++column;
      } else if (c == quote) {
        quote = 0;
      }
    } else if (c == '#' && (prev == ' ' || prev == '\t' || prev == '\n')) {
      comment = true;
    } else if ((c == '\'' || c == '"') && std::strchr(" \t\n[{,:-?", prev) != nullptr) {
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) {
        return "line " + std::to_string(line) + ", column " + std::to_string(column) +
               ": nested deeper than " + std::to_string(kMaxDepth) + " levels";
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    prev = c;
  }
  return "";
}

// YAML::Load within the bounds above; "" or the error.
std::string load_bounded(const std::string& yaml, YAML::Node* out) {
  if (std::string e = check_flow_depth(yaml); !e.empty()) return e;
  try {
    std::istringstream in(yaml);
    YAML::Parser parser(in);
    BoundsCheck check;
    parser.HandleNextDocument(check);
  } catch (const BoundsExceeded& e) {
    return e.message;
  } catch (const YAML::Exception& e) {
    return std::string("malformed YAML: ") + e.what();
  }
  try {
    *out = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return std::string("malformed YAML: ") + e.what();
  }
  return "";
}

// Parses a document whose top level must be a map (or empty).
bool parse_document(const std::string& yaml, const std::string& origin, YAML::Node* out,
                    ConfigError* err) {
  const std::string name = origin.empty() ? "<string>" : origin;
  YAML::Node root;
  if (const std::string e = load_bounded(yaml, &root); !e.empty()) {
    *err = ConfigError{"", name, e, ""};
    return false;
  }
  if (!root.IsDefined() || root.IsNull()) {
    *out = YAML::Node(YAML::NodeType::Map);
    return true;
  }
  if (!root.IsMap()) {
    *err = ConfigError{"", name, "the top level must be a map of sections, found " + kind_of(root),
                       ""};
    return false;
  }
  *out = root;
  return true;
}

// yaml-cpp keeps both entries of a repeated key and lookups see the first: a likely slip,
// so every repeated key is an error (found before merging, which would hide it). The tree
// is acyclic and at most kMaxDepth deep (load_bounded).
void find_duplicates(const YAML::Node& map, const std::string& path,
                     std::vector<ConfigError>* out) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) {
      out->push_back(ConfigError{path, format_node(kv.first), "keys must be plain names", ""});
      continue;
    }
    const std::string full = join_key(path, kv.first.Scalar());
    if (!seen.insert(kv.first.Scalar()).second) {
      out->push_back(ConfigError{full, "", "duplicate key", ""});
    } else if (kv.second.IsMap()) {
      find_duplicates(kv.second, full, out);
    }
  }
}

// Every leaf (a scalar, a list, an empty section) under `path` came from `source`.
void note_sources(const YAML::Node& n, const std::string& path, const std::string& source,
                  std::map<std::string, std::string>* sources) {
  if (n.IsMap() && n.size() > 0) {
    for (const auto& kv : n) {
      note_sources(kv.second, join_key(path, kv.first.Scalar()), source, sources);
    }
    return;
  }
  // A value replacing a section replaces its leaves' sources too.
  const std::string p = path + ".";
  for (auto it = sources->lower_bound(p);
       it != sources->end() && it->first.compare(0, p.size(), p) == 0;) {
    it = sources->erase(it);
  }
  (*sources)[path] = source;
}

void merge_into(YAML::Node dst, const YAML::Node& src, const std::string& path,
                const std::string& source, std::map<std::string, std::string>* sources) {
  for (const auto& kv : src) {
    const std::string key = kv.first.Scalar();
    const std::string full = join_key(path, key);
    YAML::Node d = dst[key];
    if (d.IsDefined() && d.IsMap() && kv.second.IsMap()) {
      merge_into(d, kv.second, full, source, sources);
    } else {
      dst[key] = YAML::Clone(kv.second);
      note_sources(kv.second, full, source, sources);
    }
  }
}

}  // namespace

bool load_yaml_file(const std::string& path, const std::string& option, YAML::Node* out,
                    ConfigError* err) {
  std::string text;
  if (!read_file(path, option, &text, err)) return false;
  if (const std::string e = load_bounded(text, out); !e.empty()) {
    *err = ConfigError{"", path, e, ""};
    return false;
  }
  return true;
}

// Loading is merging into an empty tree.
bool ConfigReader::load_file(const std::string& path) {
  origin_ = path;
  impl_->root = YAML::Node(YAML::NodeType::Map);
  impl_->sources.clear();
  impl_->source_order.clear();
  return merge_file_as(path, "--config");
}

bool ConfigReader::load_string(const std::string& yaml, const std::string& origin) {
  origin_ = origin;
  impl_->root = YAML::Node(YAML::NodeType::Map);
  impl_->sources.clear();
  impl_->source_order.clear();
  return merge_string(yaml, origin);
}

bool ConfigReader::merge_file(const std::string& path) { return merge_file_as(path, "--overlay"); }

bool ConfigReader::merge_file_as(const std::string& path, const std::string& option) {
  std::string text;
  ConfigError err;
  if (!read_file(path, option, &text, &err)) {
    add_error_from(err.key, err.value, err.message, "");
    return false;
  }
  return merge_string(text, path);
}

bool ConfigReader::merge_string(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  ConfigError err;
  if (!parse_document(yaml, origin, &root, &err)) {
    add_error(err.key, err.value, err.message);
    return false;
  }
  std::vector<ConfigError> dups;
  find_duplicates(root, "", &dups);
  for (const auto& d : dups) add_error_from(d.key, d.value, d.message, origin);
  if (!dups.empty()) return false;
  impl_->note_source(origin);
  merge_into(impl_->root, root, "", origin, &impl_->sources);
  return true;
}

bool ConfigReader::apply_override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    add_error_from("--set", assignment, "expected key.path=value", "");
    return false;
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::vector<std::string> segs = split_key(key);
  for (const auto& s : segs) {
    if (!valid_segment(s)) {
      add_error_from(key, text, "malformed key (segments of letters, digits, '_', '-')", "--set");
      return false;
    }
  }
  YAML::Node value;
  if (const std::string e = load_bounded(text, &value); !e.empty()) {
    add_error_from(key, text, "value is not valid: " + e, "--set");
    return false;
  }
  if (!value.IsDefined() || value.IsNull()) {
    add_error_from(key, text, "empty value", "--set");
    return false;
  }
  if (value.IsMap()) {
    add_error_from(key, text, "value must be a scalar or a [list]; set section keys one by one",
                   "--set");
    return false;
  }
  YAML::Node cur;
  cur.reset(impl_->root);
  std::string path;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    path = join_key(path, segs[i]);
    YAML::Node child = cur[segs[i]];
    if (!child.IsDefined() || child.IsNull()) {
      child = YAML::Node(YAML::NodeType::Map);
    } else if (!child.IsMap()) {
      add_error_from(key, text, "'" + path + "' is not a section", "--set");
      return false;
    }
    cur.reset(child);
  }
  const YAML::Node& ccur = cur;
  const YAML::Node existing = ccur[segs.back()];
  if (existing.IsDefined() && existing.IsMap()) {
    add_error_from(key, text, "'" + key + "' is a section; set its keys one by one", "--set");
    return false;
  }
  cur[segs.back()] = value;
  impl_->note_source("--set");
  note_sources(value, key, "--set", &impl_->sources);
  overridden_.insert(key);
  return true;
}

bool ConfigReader::apply_overrides(const std::vector<std::string>& assignments) {
  bool ok = true;
  for (const auto& a : assignments) ok = apply_override(a) && ok;
  return ok;
}

std::string ConfigReader::source_of(const std::string& key) const {
  if (key.empty()) return "";
  // "a.b[1]" is an element of the list a.b.
  const std::string k = key.substr(0, key.find('['));
  const auto& src = impl_->sources;
  if (const auto it = src.find(k); it != src.end()) return it->second;
  // A section: every source of a leaf below it, in the order merged.
  std::set<std::string> found;
  const std::string p = k + ".";
  for (auto it = src.lower_bound(p); it != src.end() && it->first.compare(0, p.size(), p) == 0;
       ++it) {
    found.insert(it->second);
  }
  std::string out;
  for (const auto& f : impl_->source_order) {
    if (found.count(f) != 0) out += (out.empty() ? "" : ", ") + f;
  }
  return out;
}

void ConfigReader::record(const std::string& key, const std::string& value, bool from_tree) {
  std::string source = "default";
  if (from_tree) source = overridden_.count(key) != 0 ? "--set" : "file";
  values_.push_back(BoundValue{key, value, source});
}

void ConfigReader::add_error(const std::string& key, const std::string& value,
                             const std::string& message) {
  add_error_from(key, value, message, source_of(key));
}

void ConfigReader::add_error_from(const std::string& key, const std::string& value,
                                  const std::string& message, const std::string& source) {
  for (const auto& e : errors_) {
    if (e.key == key && e.value == value && e.message == message && e.source == source) {
      return;  // once per problem
    }
  }
  errors_.push_back(ConfigError{key, value, message, source});
}

void ConfigReader::add_validation(const std::string& key, const std::string& message) {
  if (!message.empty()) add_error(key, "", message);
}

void ConfigReader::consume(const std::string& key) { consumed_.insert(key); }

bool ConfigReader::has(const std::string& key) const {
  YAML::Node n;
  std::string bad;
  return impl_->find(key, &n, &bad) == Impl::Found::kYes;
}

bool ConfigReader::get(const std::string& key, bool* out) {
  YAML::Node n;
  const auto l = impl_->lookup(this, key, *out ? "true" : "false", ", expected true or false", &n);
  if (l != Impl::Lookup::kFound) return l == Impl::Lookup::kMissing;
  bool v = false;
  if (!n.IsScalar() || !parse_bool(n.Scalar(), &v)) {
    add_error(key, format_node(n), "expected true or false");
    return false;
  }
  *out = v;
  record(key, v ? "true" : "false", true);
  return true;
}

bool ConfigReader::get(const std::string& key, int* out, const Range<int>& range,
                       const std::string& unit) {
  return impl_->get_number(this, key, out, range, unit);
}
bool ConfigReader::get(const std::string& key, std::int64_t* out, const Range<std::int64_t>& range,
                       const std::string& unit) {
  return impl_->get_number(this, key, out, range, unit);
}
bool ConfigReader::get(const std::string& key, double* out, const Range<double>& range,
                       const std::string& unit) {
  return impl_->get_number(this, key, out, range, unit);
}

bool ConfigReader::get(const std::string& key, std::string* out) {
  YAML::Node n;
  const auto l = impl_->lookup(this, key, *out, ", expected a string", &n);
  if (l != Impl::Lookup::kFound) return l == Impl::Lookup::kMissing;
  if (!n.IsScalar()) {
    add_error(key, format_node(n), "expected a string, found " + kind_of(n));
    return false;
  }
  *out = n.Scalar();
  record(key, *out, true);
  return true;
}

bool ConfigReader::get(const std::string& key, std::string* out, const OneOf& allowed) {
  std::string names;
  for (const auto& a : allowed.values) names += (names.empty() ? "" : ", ") + a;
  const std::string allowed_text = "allowed one of {" + names + "}";
  YAML::Node n;
  const auto l = impl_->lookup(this, key, *out, ", " + allowed_text, &n);
  if (l != Impl::Lookup::kFound) return l == Impl::Lookup::kMissing;
  if (!n.IsScalar() ||
      std::find(allowed.values.begin(), allowed.values.end(), n.Scalar()) == allowed.values.end()) {
    add_error(key, format_node(n), "not an allowed value, " + allowed_text);
    return false;
  }
  *out = n.Scalar();
  record(key, *out, true);
  return true;
}

bool ConfigReader::get(const std::string& key, std::vector<double>* out, const SizeRange& size,
                       const Range<double>& range, const std::string& unit) {
  return impl_->get_number_list(this, key, out, size, range, unit);
}
bool ConfigReader::get(const std::string& key, std::vector<int>* out, const SizeRange& size,
                       const Range<int>& range, const std::string& unit) {
  return impl_->get_number_list(this, key, out, size, range, unit);
}

bool ConfigReader::get(const std::string& key, std::vector<std::string>* out,
                       const SizeRange& size) {
  return impl_->get_list(this, key, out, size, "expected " + describe_size(size, "strings"),
                         [](const YAML::Node& e, std::string* v) {
                           if (!e.IsScalar()) return "expected a string, found " + kind_of(e);
                           *v = e.Scalar();
                           return std::string();
                         });
}

void ConfigReader::check_unknown_keys() {
  // Recursion over the tree; a node is fine when consumed itself, is walked into when some
  // consumed key lies below it, and is reported (once, at its highest level) otherwise.
  struct Walker {
    ConfigReader* self;
    bool has_consumed_below(const std::string& path) const {
      const std::string p = path + ".";
      const auto it = self->consumed_.lower_bound(p);
      return it != self->consumed_.end() && it->compare(0, p.size(), p) == 0;
    }
    std::string suggestion(const std::string& parent, const std::string& name) const {
      const std::string p = parent.empty() ? "" : parent + ".";
      std::string best;
      std::size_t best_d = 3;  // only close typos are worth a hint
      for (const auto& c : self->consumed_) {
        if (c.compare(0, p.size(), p) != 0) continue;
        std::string rest = c.substr(p.size());
        rest = rest.substr(0, rest.find('.'));
        const std::size_t d = edit_distance(rest, name);
        if (d < best_d) {
          best_d = d;
          best = p + rest;
        }
      }
      return best.empty() ? "" : " (did you mean '" + best + "'?)";
    }
    void walk(const YAML::Node& map, const std::string& path) {
      for (const auto& kv : map) {
        const std::string name = kv.first.Scalar();  // plain names: checked at parse time
        const std::string full = join_key(path, name);
        if (self->consumed_.count(full) != 0) continue;
        if (has_consumed_below(full)) {
          if (kv.second.IsMap()) walk(kv.second, full);
          continue;  // not a section: get() already reported it
        }
        self->add_error(full, format_node(kv.second), "unknown key" + suggestion(path, name));
      }
    }
  };
  Walker w{this};
  w.walk(impl_->root, "");
}

}  // namespace kite::config
