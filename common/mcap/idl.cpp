#include "mcap/idl.hpp"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace kite::mcap::idl {

namespace {

struct Token {
  enum Type { kEnd, kIdent, kInt, kFloat, kString, kChar, kPunct } type = kEnd;
  std::string text;
  uint64_t value = 0;
  int line = 1;
  int col = 1;
};

class Lexer {
 public:
  explicit Lexer(const std::string& s) : s_(s) {}

  // Returns an empty string, or the error.
  std::string run(std::vector<Token>& out) {
    while (true) {
      skip_space();
      Token t;
      t.line = line_;
      t.col = col_;
      if (i_ >= s_.size()) {
        out.push_back(t);
        return {};
      }
      char c = s_[i_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        size_t b = i_;
        while (i_ < s_.size() &&
               (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) {
          adv();
        }
        t.type = Token::kIdent;
        t.text = s_.substr(b, i_ - b);
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        size_t b = i_;
        bool is_float = false;
        if (c == '0' && i_ + 1 < s_.size() && (s_[i_ + 1] == 'x' || s_[i_ + 1] == 'X')) {
          adv();
          adv();
          while (i_ < s_.size() && std::isxdigit(static_cast<unsigned char>(s_[i_]))) adv();
        } else {
          while (i_ < s_.size() &&
                 (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                  ((s_[i_] == '+' || s_[i_] == '-') && (s_[i_ - 1] == 'e' || s_[i_ - 1] == 'E')))) {
            if (s_[i_] == '.' || s_[i_] == 'e' || s_[i_] == 'E') is_float = true;
            adv();
          }
        }
        t.text = s_.substr(b, i_ - b);
        if (is_float) {
          t.type = Token::kFloat;
        } else {
          t.type = Token::kInt;
          std::string digits = t.text;
          while (!digits.empty() && (digits.back() == 'u' || digits.back() == 'U' ||
                                     digits.back() == 'l' || digits.back() == 'L')) {
            digits.pop_back();
          }
          errno = 0;
          char* end = nullptr;
          t.value = std::strtoull(digits.c_str(), &end, 0);
          if (digits.empty() || end == nullptr || *end != '\0' || errno != 0) {
            return where(t) + "bad integer literal '" + t.text + "'";
          }
        }
      } else if (c == '"' || c == '\'') {
        char q = c;
        adv();
        size_t b = i_;
        while (i_ < s_.size() && s_[i_] != q) {
          if (s_[i_] == '\\') adv();
          adv();
        }
        if (i_ >= s_.size()) return where(t) + "unterminated literal";
        t.type = q == '"' ? Token::kString : Token::kChar;
        t.text = s_.substr(b, i_ - b);
        adv();
      } else {
        t.type = Token::kPunct;
        if ((c == ':' || c == '<' || c == '>') && i_ + 1 < s_.size() && s_[i_ + 1] == c) {
          t.text = std::string(2, c);
          adv();
          adv();
        } else if (std::string("{}();,=[]<>:@+-*/%|&^~").find(c) != std::string::npos) {
          t.text = std::string(1, c);
          adv();
        } else {
          return where(t) + "unexpected character '" + std::string(1, c) + "'";
        }
      }
      out.push_back(t);
    }
  }

 private:
  static std::string where(const Token& t) {
    return "line " + std::to_string(t.line) + ", column " + std::to_string(t.col) + ": ";
  }
  void adv() {
    if (i_ < s_.size() && s_[i_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++i_;
  }
  void skip_space() {
    while (i_ < s_.size()) {
      char c = s_[i_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        adv();
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') adv();
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        adv();
        adv();
        while (i_ < s_.size() && !(s_[i_] == '*' && i_ + 1 < s_.size() && s_[i_ + 1] == '/')) adv();
        adv();
        adv();
      } else if (c == '#' && at_line_start()) {
        // Preprocessor line (with backslash continuations).
        while (i_ < s_.size() && s_[i_] != '\n') {
          if (s_[i_] == '\\' && i_ + 1 < s_.size() && s_[i_ + 1] == '\n') adv();
          adv();
        }
      } else {
        return;
      }
    }
  }
  bool at_line_start() const {
    for (size_t k = i_; k > 0; --k) {
      char p = s_[k - 1];
      if (p == '\n') return true;
      if (p != ' ' && p != '\t') return false;
    }
    return true;
  }

  const std::string& s_;
  size_t i_ = 0;
  int line_ = 1;
  int col_ = 1;
};

}  // namespace

class Parser {
 public:
  Parser(std::vector<Token> toks, TypeLibrary& lib) : t_(std::move(toks)), lib_(lib) {}

  std::string run() {
    while (peek().type != Token::kEnd) {
      if (!definition()) return err_;
    }
    return {};
  }

 private:
  const Token& peek(size_t k = 0) const { return t_[std::min(p_ + k, t_.size() - 1)]; }
  const Token& next() {
    const Token& t = t_[p_];
    if (p_ + 1 < t_.size()) ++p_;
    return t;
  }
  bool is(const char* punct_or_kw, size_t k = 0) const {
    const Token& t = peek(k);
    return (t.type == Token::kPunct || t.type == Token::kIdent) && t.text == punct_or_kw;
  }
  bool fail(const std::string& what) {
    if (err_.empty()) {
      const Token& t = peek();
      err_ = "line " + std::to_string(t.line) + ", column " + std::to_string(t.col) + ": " + what +
             (t.type == Token::kEnd ? " (found end of text)" : " (found '" + t.text + "')");
    }
    return false;
  }
  bool expect(const char* s) {
    if (!is(s)) return fail(std::string("expected '") + s + "'");
    next();
    return true;
  }
  bool ident(std::string& out) {
    if (peek().type != Token::kIdent) return fail("expected an identifier");
    out = next().text;
    return true;
  }
  std::string scope_prefix() const {
    std::string s;
    for (const std::string& m : scope_) s += m + "::";
    return s;
  }

  // Annotations before a definition or member. Collects @value(n); rejects what would
  // change the XCDR1 layout.
  bool annotations(int64_t* value_out = nullptr) {
    while (is("@")) {
      next();
      std::string name;
      if (!ident(name)) return false;
      while (is("::")) {
        next();
        if (!ident(name)) return false;
      }
      if (name == "optional" || name == "mutable" || name == "external") {
        return fail("@" + name +
                    " is not supported by the kite CDR decoder (XCDR1 final types only)");
      }
      if (name == "extensibility" && is("(") && peek(1).type == Token::kIdent &&
          peek(1).text == "MUTABLE") {
        return fail("@extensibility(MUTABLE) is not supported (XCDR1 final types only)");
      }
      if (is("(")) {
        if (name == "value" && value_out != nullptr) {
          next();
          int64_t v = 0;
          if (!const_expr(v)) return false;
          *value_out = v;
          if (!expect(")")) return false;
          continue;
        }
        int depth = 0;
        do {
          if (peek().type == Token::kEnd) return fail("unterminated annotation");
          if (is("(")) ++depth;
          if (is(")")) --depth;
          next();
        } while (depth > 0);
      }
    }
    return true;
  }

  bool definition() {
    DepthGuard g(depth_);
    if (too_deep()) return false;
    if (!annotations()) return false;
    if (is(";")) {
      next();
      return true;
    }
    if (is("module")) {
      next();
      std::string name;
      if (!ident(name) || !expect("{")) return false;
      scope_.push_back(name);
      while (!is("}")) {
        if (peek().type == Token::kEnd) return fail("expected '}' closing module " + name);
        if (!definition()) return false;
      }
      next();
      scope_.pop_back();
      return expect(";");
    }
    if (is("struct")) return struct_def();
    if (is("enum")) return enum_def();
    if (is("union")) return union_def();
    if (is("typedef")) return typedef_def();
    if (is("const")) return const_def();
    return fail("expected module, struct, enum, union, typedef or const");
  }

  bool struct_def() {
    next();
    std::string name;
    if (!ident(name)) return false;
    const std::string full = scope_prefix() + name;
    if (is(";")) {  // forward declaration
      next();
      lib_.forward_[full] = true;
      return true;
    }
    StructDef sd;
    sd.full_name = full;
    if (is(":")) {
      next();
      std::string base;
      Kind k;
      if (!scoped_name(base) || !resolve(base, k, base)) return false;
      if (k != Kind::kStruct) return fail("base of struct " + name + " is not a struct");
      sd.base = base;
    }
    if (!expect("{")) return false;
    lib_.forward_[full] = true;  // members may refer to the struct through sequences
    while (!is("}")) {
      if (peek().type == Token::kEnd) return fail("expected '}' closing struct " + name);
      if (!member_decls(sd.members)) return false;
    }
    next();
    if (!expect(";")) return false;
    lib_.structs_[full] = std::move(sd);
    return true;
  }

  bool member_decls(std::vector<Member>& members) {
    if (!annotations()) return false;
    TypeRef t;
    if (!type_spec(t)) return false;
    while (true) {
      Member m;
      if (!ident(m.name)) return false;
      m.type = t;
      std::vector<uint64_t> dims;
      if (!array_dims(dims)) return false;
      m.type.dims.insert(m.type.dims.begin(), dims.begin(), dims.end());
      if (m.type.dims.size() > kMaxDims) {
        return fail("more than " + std::to_string(kMaxDims) + " array dimensions");
      }
      members.push_back(std::move(m));
      if (is(",")) {
        next();
        continue;
      }
      return expect(";");
    }
  }

  bool array_dims(std::vector<uint64_t>& dims) {
    while (is("[")) {
      next();
      int64_t n = 0;
      if (!const_expr(n)) return false;
      if (n <= 0 || n > (1 << 24)) {
        return fail("array dimension " + std::to_string(n) + " out of range 1..16777216");
      }
      dims.push_back(static_cast<uint64_t>(n));
      if (!expect("]")) return false;
    }
    return true;
  }

  bool enum_def() {
    next();
    std::string name;
    if (!ident(name) || !expect("{")) return false;
    EnumDef ed;
    ed.full_name = scope_prefix() + name;
    int64_t v = 0;
    while (true) {
      int64_t explicit_v = INT64_MIN;
      if (!annotations(&explicit_v)) return false;
      std::string e;
      if (!ident(e)) return false;
      if (explicit_v != INT64_MIN) v = explicit_v;
      ed.values.emplace_back(e, v);
      // Enumerators are constants of the enclosing scope (usable as union labels).
      lib_.constants_[scope_prefix() + e] = v;
      ++v;
      if (is(",")) {
        next();
        if (is("}")) break;
        continue;
      }
      break;
    }
    if (!expect("}") || !expect(";")) return false;
    lib_.enums_[ed.full_name] = std::move(ed);
    return true;
  }

  bool union_def() {
    next();
    std::string name;
    if (!ident(name)) return false;
    const std::string full = scope_prefix() + name;
    if (is(";")) {
      next();
      lib_.forward_[full] = false;  // false: a union
      return true;
    }
    UnionDef ud;
    ud.full_name = full;
    if (!expect("switch") || !expect("(")) return false;
    if (!type_spec(ud.discriminator) || !expect(")") || !expect("{")) return false;
    switch (ud.discriminator.kind) {
      case Kind::kBool:
      case Kind::kChar:
      case Kind::kOctet:
      case Kind::kInt8:
      case Kind::kUInt8:
      case Kind::kInt16:
      case Kind::kUInt16:
      case Kind::kInt32:
      case Kind::kUInt32:
      case Kind::kInt64:
      case Kind::kUInt64:
      case Kind::kEnum:
        break;
      default:
        return fail("union " + name + ": discriminator must be an integer, char, boolean or enum");
    }
    while (!is("}")) {
      UnionCase uc;
      if (!is("case") && !is("default")) return fail("expected 'case' or 'default'");
      while (is("case") || is("default")) {
        if (is("default")) {
          next();
          uc.is_default = true;
        } else {
          next();
          int64_t v = 0;
          if (peek().type == Token::kChar && !peek().text.empty()) {
            v = static_cast<unsigned char>(next().text[0]);
          } else if (is("TRUE") || is("FALSE")) {
            v = next().text == "TRUE" ? 1 : 0;
          } else if (!const_expr(v)) {
            return false;
          }
          uc.labels.push_back(v);
        }
        if (!expect(":")) return false;
      }
      std::vector<Member> ms;
      if (!annotations()) return false;
      TypeRef t;
      if (!type_spec(t) || !ident(uc.member.name)) return false;
      uc.member.type = t;
      std::vector<uint64_t> dims;
      if (!array_dims(dims)) return false;
      uc.member.type.dims = dims;
      if (!expect(";")) return false;
      ud.cases.push_back(std::move(uc));
    }
    next();
    if (!expect(";")) return false;
    lib_.unions_[full] = std::move(ud);
    return true;
  }

  bool typedef_def() {
    next();
    if (!annotations()) return false;
    TypeRef t;
    if (!type_spec(t)) return false;
    while (true) {
      std::string name;
      if (!ident(name)) return false;
      std::vector<uint64_t> dims;
      if (!array_dims(dims)) return false;
      TypeRef td = t;
      td.dims.insert(td.dims.begin(), dims.begin(), dims.end());
      if (td.dims.size() > kMaxDims) {
        return fail("more than " + std::to_string(kMaxDims) + " array dimensions");
      }
      lib_.typedefs_[scope_prefix() + name] = td;
      if (is(",")) {
        next();
        continue;
      }
      return expect(";");
    }
  }

  bool const_def() {
    next();
    TypeRef t;
    if (!type_spec(t)) return false;
    std::string name;
    if (!ident(name) || !expect("=")) return false;
    if (t.kind == Kind::kString || t.kind == Kind::kFloat || t.kind == Kind::kDouble ||
        t.kind == Kind::kChar || t.kind == Kind::kBool) {
      // Non-integer constants cannot size arrays: accept and skip their value.
      while (!is(";")) {
        if (peek().type == Token::kEnd) return fail("expected ';'");
        next();
      }
      return expect(";");
    }
    int64_t v = 0;
    if (!const_expr(v)) return false;
    lib_.constants_[scope_prefix() + name] = v;
    return expect(";");
  }

  bool scoped_name(std::string& out) {
    out.clear();
    if (is("::")) {
      next();
      out = "::";
    }
    std::string part;
    if (!ident(part)) return false;
    out += part;
    while (is("::")) {
      next();
      if (!ident(part)) return false;
      out += "::" + part;
    }
    return true;
  }

  // Looks `name` up from the current scope outwards. Sets kind (struct/enum/union) and
  // the full name; typedefs are reported through `typedef_out`.
  template <typename Map>
  bool lookup(const Map& m, const std::string& name, std::string& full) const {
    if (name.rfind("::", 0) == 0) {
      full = name.substr(2);
      return m.count(full) > 0;
    }
    for (size_t depth = scope_.size() + 1; depth-- > 0;) {
      std::string cand;
      for (size_t k = 0; k < depth; ++k) cand += scope_[k] + "::";
      cand += name;
      if (m.count(cand) > 0) {
        full = cand;
        return true;
      }
    }
    return false;
  }

  bool resolve(const std::string& name, Kind& kind, std::string& full,
               TypeRef* typedef_out = nullptr) {
    std::string f;
    if (lookup(lib_.structs_, name, f) || lookup(lib_.forward_, name, f)) {
      auto fw = lib_.forward_.find(f);
      const bool fwd_union =
          lib_.structs_.count(f) == 0 && fw != lib_.forward_.end() && !fw->second;
      kind = lib_.unions_.count(f) > 0 || fwd_union ? Kind::kUnion : Kind::kStruct;
      full = f;
      return true;
    }
    if (lookup(lib_.unions_, name, f)) {
      kind = Kind::kUnion;
      full = f;
      return true;
    }
    if (lookup(lib_.enums_, name, f)) {
      kind = Kind::kEnum;
      full = f;
      return true;
    }
    if (typedef_out != nullptr && lookup(lib_.typedefs_, name, f)) {
      *typedef_out = lib_.typedefs_.at(f);
      full = f;
      return true;
    }
    return fail("unknown type '" + name + "'");
  }

  bool type_spec(TypeRef& t) {
    DepthGuard g(depth_);
    if (too_deep()) return false;
    t = TypeRef{};
    auto kw = [&](const char* s) {
      if (is(s)) {
        next();
        return true;
      }
      return false;
    };
    if (kw("sequence")) {
      if (!expect("<")) return false;
      auto el = std::make_shared<TypeRef>();
      if (!type_spec(*el)) return false;
      t.kind = Kind::kSequence;
      t.element = el;
      if (is(",")) {
        next();
        int64_t n = 0;
        if (!const_expr_no_gt(n)) return false;
        if (n <= 0) return fail("sequence bound must be positive");
        t.bound = static_cast<uint64_t>(n);
      }
      return close_angle();
    }
    if (kw("string")) {
      t.kind = Kind::kString;
      if (is("<")) {
        next();
        int64_t n = 0;
        if (!const_expr_no_gt(n)) return false;
        if (n <= 0) return fail("string bound must be positive");
        t.bound = static_cast<uint64_t>(n);
        return close_angle();
      }
      return true;
    }
    if (is("wstring") || is("wchar") || is("fixed") || is("any") || is("map") || is("bitset") ||
        is("bitmask")) {
      return fail("type '" + peek().text + "' is not supported");
    }
    if (kw("unsigned")) {
      if (kw("short")) {
        t.kind = Kind::kUInt16;
      } else if (kw("long")) {
        t.kind = kw("long") ? Kind::kUInt64 : Kind::kUInt32;
      } else {
        return fail("expected 'short' or 'long' after 'unsigned'");
      }
      return true;
    }
    if (kw("short")) {
      t.kind = Kind::kInt16;
      return true;
    }
    if (kw("long")) {
      if (is("double")) return fail("long double is not supported");
      t.kind = kw("long") ? Kind::kInt64 : Kind::kInt32;
      return true;
    }
    static const std::map<std::string, Kind> simple = {
        {"boolean", Kind::kBool},  {"char", Kind::kChar},     {"octet", Kind::kOctet},
        {"int8", Kind::kInt8},     {"uint8", Kind::kUInt8},   {"int16", Kind::kInt16},
        {"uint16", Kind::kUInt16}, {"int32", Kind::kInt32},   {"uint32", Kind::kUInt32},
        {"int64", Kind::kInt64},   {"uint64", Kind::kUInt64}, {"float", Kind::kFloat},
        {"double", Kind::kDouble}};
    if (peek().type == Token::kIdent) {
      auto it = simple.find(peek().text);
      if (it != simple.end()) {
        next();
        t.kind = it->second;
        return true;
      }
    }
    std::string name;
    const size_t name_at = p_;
    if (!scoped_name(name)) return fail("expected a type");
    TypeRef td;
    td.kind = Kind::kBool;
    td.bound = UINT64_MAX;  // marker: stays so unless a typedef matched
    std::string full;
    const size_t after = p_;
    p_ = name_at;  // errors point at the name
    const bool found = resolve(name, t.kind, full, &td);
    p_ = after;
    if (!found) return false;
    if (td.bound != UINT64_MAX || td.kind != Kind::kBool) {
      t = td;
      return true;
    }
    t.name = full;
    return true;
  }

  // Closes a template angle: '>' (or the first half of a '>>' token).
  bool close_angle() {
    if (is(">")) {
      next();
      return true;
    }
    if (is(">>")) {
      t_[p_].text = ">";  // consume one of the two
      return true;
    }
    return fail("expected '>'");
  }

  // Integer constant expressions (C precedence subset).
  bool const_expr(int64_t& v) { return expr_or(v, true); }
  bool const_expr_no_gt(int64_t& v) { return expr_or(v, false); }
  bool expr_or(int64_t& v, bool gt) {
    if (!expr_xor(v, gt)) return false;
    while (is("|")) {
      next();
      int64_t r;
      if (!expr_xor(r, gt)) return false;
      v |= r;
    }
    return true;
  }
  bool expr_xor(int64_t& v, bool gt) {
    if (!expr_and(v, gt)) return false;
    while (is("^")) {
      next();
      int64_t r;
      if (!expr_and(r, gt)) return false;
      v ^= r;
    }
    return true;
  }
  bool expr_and(int64_t& v, bool gt) {
    if (!expr_shift(v, gt)) return false;
    while (is("&")) {
      next();
      int64_t r;
      if (!expr_shift(r, gt)) return false;
      v &= r;
    }
    return true;
  }
  bool expr_shift(int64_t& v, bool gt) {
    if (!expr_add(v)) return false;
    while (is("<<") || (gt && is(">>"))) {
      bool left = next().text == "<<";
      int64_t r;
      if (!expr_add(r)) return false;
      if (r < 0 || r > 62) return fail("shift out of range");
      v = left ? static_cast<int64_t>(static_cast<uint64_t>(v) << r) : v >> r;
    }
    return true;
  }
  bool expr_add(int64_t& v) {
    if (!expr_mul(v)) return false;
    while (is("+") || is("-")) {
      bool plus = next().text == "+";
      int64_t r;
      if (!expr_mul(r)) return false;
      v = static_cast<int64_t>(plus ? static_cast<uint64_t>(v) + static_cast<uint64_t>(r)
                                    : static_cast<uint64_t>(v) - static_cast<uint64_t>(r));
    }
    return true;
  }
  bool expr_mul(int64_t& v) {
    if (!expr_unary(v)) return false;
    while (is("*") || is("/") || is("%")) {
      std::string op = next().text;
      int64_t r;
      if (!expr_unary(r)) return false;
      if (op == "*") {
        v = static_cast<int64_t>(static_cast<uint64_t>(v) * static_cast<uint64_t>(r));
      } else {
        if (r == 0 || (v == INT64_MIN && r == -1)) {
          return fail("division by zero in constant expression");
        }
        v = op == "/" ? v / r : v % r;
      }
    }
    return true;
  }
  bool expr_unary(int64_t& v) {
    DepthGuard g(depth_);
    if (too_deep()) return false;
    if (is("-")) {
      next();
      if (!expr_unary(v)) return false;
      v = static_cast<int64_t>(0 - static_cast<uint64_t>(v));
      return true;
    }
    if (is("+")) {
      next();
      return expr_unary(v);
    }
    if (is("~")) {
      next();
      if (!expr_unary(v)) return false;
      v = ~v;
      return true;
    }
    if (is("(")) {
      next();
      if (!const_expr(v)) return false;
      return expect(")");
    }
    if (peek().type == Token::kInt) {
      v = static_cast<int64_t>(next().value);
      return true;
    }
    if (peek().type == Token::kIdent || is("::")) {
      std::string name, full;
      if (!scoped_name(name)) return false;
      if (!lookup(lib_.constants_, name, full)) return fail("unknown constant '" + name + "'");
      v = lib_.constants_.at(full);
      return true;
    }
    return fail("expected an integer constant expression");
  }

  // Bounds the recursion of nested modules, sequences and expressions, so hostile text
  // cannot overflow the stack.
  struct DepthGuard {
    explicit DepthGuard(int& d) : d_(d) { ++d_; }
    ~DepthGuard() { --d_; }
    int& d_;
  };
  static constexpr int kMaxDepth = 100;
  static constexpr size_t kMaxDims = 32;
  bool too_deep() {
    if (depth_ <= kMaxDepth) return false;
    fail("nesting deeper than " + std::to_string(kMaxDepth));
    return true;
  }

  int depth_ = 0;
  std::vector<Token> t_;
  size_t p_ = 0;
  TypeLibrary& lib_;
  std::vector<std::string> scope_;
  std::string err_;
};

Status TypeLibrary::parse(const std::string& text) {
  std::vector<Token> toks;
  Lexer lx(text);
  std::string e = lx.run(toks);
  if (!e.empty()) return Status::error(e);
  Parser p(std::move(toks), *this);
  e = p.run();
  if (!e.empty()) return Status::error(e);
  return {};
}

const StructDef* TypeLibrary::find_struct(const std::string& name) const {
  std::string n = name;
  if (n.rfind("::", 0) == 0) n = n.substr(2);
  for (size_t k; (k = n.find('/')) != std::string::npos;) n.replace(k, 1, "::");
  auto it = structs_.find(n);
  if (it != structs_.end()) return &it->second;
  // "pkg::msg::Type" written by ROS-style tools for "pkg::Type".
  size_t m = n.find("::msg::");
  if (m != std::string::npos) {
    it = structs_.find(n.substr(0, m) + n.substr(m + 5));
    if (it != structs_.end()) return &it->second;
  }
  return nullptr;
}

const EnumDef* TypeLibrary::find_enum(const std::string& full_name) const {
  auto it = enums_.find(full_name);
  return it == enums_.end() ? nullptr : &it->second;
}

const UnionDef* TypeLibrary::find_union(const std::string& full_name) const {
  auto it = unions_.find(full_name);
  return it == unions_.end() ? nullptr : &it->second;
}

namespace {
Status bundle_rec(const std::string& file, const std::vector<std::string>& dirs,
                  std::set<std::string>& seen, std::string& out, int depth) {
  if (depth > 32) return Status::error(file + ": #include nesting deeper than 32");
  std::ifstream in(file);
  if (!in) return Status::error(file + ": cannot open");
  std::string dir = file.find('/') == std::string::npos ? "." : file.substr(0, file.rfind('/'));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t b = line.find_first_not_of(" \t");
    if (b != std::string::npos && line[b] == '#') {
      size_t inc = line.find("include", b);
      if (inc != std::string::npos) {
        size_t q0 = line.find_first_of("\"<", inc);
        size_t q1 = q0 == std::string::npos ? q0 : line.find_first_of("\">", q0 + 1);
        if (q1 == std::string::npos) {
          return Status::error(file + ":" + std::to_string(n) + ": malformed #include");
        }
        std::string name = line.substr(q0 + 1, q1 - q0 - 1);
        std::vector<std::string> cands{dir + "/" + name};
        for (const std::string& d : dirs) cands.push_back(d + "/" + name);
        std::string found;
        for (const std::string& c : cands) {
          if (std::ifstream(c)) {
            found = c;
            break;
          }
        }
        if (found.empty()) {
          return Status::error(file + ":" + std::to_string(n) + ": cannot find included " + name);
        }
        std::string key = found.substr(found.rfind('/') + 1);
        if (seen.insert(key).second) {
          Status s = bundle_rec(found, dirs, seen, out, depth + 1);
          if (!s.ok()) return s;
        }
      }
      continue;  // every preprocessor line is dropped
    }
    out += line;
    out += '\n';
  }
  return {};
}
}  // namespace

Status bundle_idl(const std::string& file, const std::vector<std::string>& include_dirs,
                  std::string& out) {
  out.clear();
  std::set<std::string> seen{file.substr(file.rfind('/') + 1)};
  return bundle_rec(file, include_dirs, seen, out, 0);
}

}  // namespace kite::mcap::idl
