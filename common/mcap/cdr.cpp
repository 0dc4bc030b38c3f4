#include "mcap/cdr.hpp"

#include <cmath>
#include <cstring>

namespace kite::mcap {

using idl::Kind;
using idl::TypeRef;

namespace {

class CdrReader {
 public:
  CdrReader(const idl::TypeLibrary& lib, const uint8_t* d, size_t n, bool little,
            uint32_t max_depth)
      : lib_(lib), d_(d), n_(n), little_(little), max_depth_(max_depth) {}

  size_t pos() const { return pos_; }
  const std::string& error() const { return err_; }
  size_t error_pos() const { return err_pos_; }

  bool read_struct(const std::string& name, Json& out, uint32_t depth) {
    if (depth > max_depth_) return fail("nesting deeper than " + std::to_string(max_depth_));
    const idl::StructDef* sd = lib_.find_struct(name);
    if (sd == nullptr) return fail("struct " + name + " is not defined in the schema");
    out = Json::object();
    return read_members(*sd, out, depth);
  }

 private:
  bool read_members(const idl::StructDef& sd, Json& out, uint32_t depth) {
    if (!sd.base.empty()) {
      const idl::StructDef* b = lib_.find_struct(sd.base);
      if (b == nullptr) return fail("base struct " + sd.base + " is not defined");
      if (depth > max_depth_) return fail("inheritance deeper than " + std::to_string(max_depth_));
      if (!read_members(*b, out, depth + 1)) return false;
    }
    for (const idl::Member& m : sd.members) {
      path_.push_back(m.name);
      Json v;
      if (!read_with_dims(m.type, 0, v, depth)) return false;
      out[m.name] = std::move(v);
      path_.pop_back();
    }
    return true;
  }

  bool read_with_dims(const TypeRef& t, size_t dim, Json& out, uint32_t depth) {
    if (dim == t.dims.size()) return read_value(t, out, depth);
    const uint64_t n = t.dims[dim];
    // Each element takes at least one byte: refuse arrays the payload cannot hold.
    if (min_size(t, dim, 0) > remaining()) return fail("fixed array longer than the payload");
    out = Json::array();
    for (uint64_t i = 0; i < n; ++i) {
      Json v;
      if (!read_with_dims(t, dim + 1, v, depth)) return false;
      out.push_back(std::move(v));
    }
    return true;
  }

  // Lower bound of the serialized size of t (from dimension `dim` on), ignoring
  // alignment; used to reject bogus counts before allocating.
  uint64_t min_size(const TypeRef& t, size_t dim, uint32_t depth) const {
    uint64_t mult = 1;
    for (size_t k = dim; k < t.dims.size(); ++k) {
      mult *= t.dims[k];
      if (mult > (1ULL << 40)) return 1ULL << 40;
    }
    uint64_t base = 1;
    switch (t.kind) {
      case Kind::kInt16:
      case Kind::kUInt16:
        base = 2;
        break;
      case Kind::kInt32:
      case Kind::kUInt32:
      case Kind::kFloat:
      case Kind::kEnum:
      case Kind::kString:
      case Kind::kSequence:
        base = 4;
        break;
      case Kind::kInt64:
      case Kind::kUInt64:
      case Kind::kDouble:
        base = 8;
        break;
      case Kind::kStruct: {
        base = 0;
        const idl::StructDef* sd = depth < 8 ? lib_.find_struct(t.name) : nullptr;
        if (sd != nullptr) {
          for (const idl::Member& m : sd->members) base += min_size(m.type, 0, depth + 1);
        }
        if (base == 0) base = 1;
        break;
      }
      default:
        base = 1;
        break;
    }
    return mult * base;
  }

  uint64_t remaining() const { return n_ - pos_; }

  bool fail(const std::string& what) {
    if (err_.empty()) {
      std::string p;
      for (const std::string& s : path_) p += (p.empty() || s[0] == '[' ? "" : ".") + s;
      err_ = (p.empty() ? "" : "member '" + p + "': ") + what;
      err_pos_ = pos_ + 4;
    }
    return false;
  }

  bool align(size_t a) {
    size_t pad = (a - pos_ % a) % a;
    if (pad > remaining()) return fail("payload ends inside alignment padding");
    pos_ += pad;
    return true;
  }

  bool raw(size_t size, uint64_t& v) {
    if (!align(size)) return false;
    if (size > remaining()) {
      return fail("payload ends inside a " + std::to_string(size) + "-byte value");
    }
    v = 0;
    for (size_t i = 0; i < size; ++i) {
      uint64_t b = d_[pos_ + (little_ ? i : size - 1 - i)];
      v |= b << (8 * i);
    }
    pos_ += size;
    return true;
  }

  bool read_u32(uint32_t& v) {
    uint64_t x = 0;
    if (!raw(4, x)) return false;
    v = static_cast<uint32_t>(x);
    return true;
  }

  bool read_integer(Kind k, int64_t& s, uint64_t& u, bool& is_signed) {
    uint64_t x = 0;
    size_t size = 1;
    is_signed = false;
    switch (k) {
      case Kind::kBool:
      case Kind::kChar:
      case Kind::kOctet:
      case Kind::kUInt8:
        size = 1;
        break;
      case Kind::kInt8:
        size = 1;
        is_signed = true;
        break;
      case Kind::kInt16:
        size = 2;
        is_signed = true;
        break;
      case Kind::kUInt16:
        size = 2;
        break;
      case Kind::kInt32:
        size = 4;
        is_signed = true;
        break;
      case Kind::kUInt32:
      case Kind::kEnum:
        size = 4;
        break;
      case Kind::kInt64:
        size = 8;
        is_signed = true;
        break;
      case Kind::kUInt64:
        size = 8;
        break;
      default:
        return fail("internal: not an integer kind");
    }
    if (!raw(size, x)) return false;
    u = x;
    if (is_signed && size < 8 && (x >> (8 * size - 1)) != 0) x |= ~0ULL << (8 * size);
    s = static_cast<int64_t>(x);
    return true;
  }

  bool read_value(const TypeRef& t, Json& out, uint32_t depth) {
    switch (t.kind) {
      case Kind::kBool: {
        uint64_t x = 0;
        if (!raw(1, x)) return false;
        if (x > 1) return fail("boolean byte " + std::to_string(x) + " is neither 0 nor 1");
        out = x != 0;
        return true;
      }
      case Kind::kChar: {
        uint64_t x = 0;
        if (!raw(1, x)) return false;
        out = std::string(1, static_cast<char>(x));
        return true;
      }
      case Kind::kFloat: {
        uint64_t x = 0;
        if (!raw(4, x)) return false;
        uint32_t b = static_cast<uint32_t>(x);
        float f;
        std::memcpy(&f, &b, 4);
        if (std::isfinite(f)) {
          out = static_cast<double>(f);
        } else {
          out = nullptr;
        }
        return true;
      }
      case Kind::kDouble: {
        uint64_t x = 0;
        if (!raw(8, x)) return false;
        double f;
        std::memcpy(&f, &x, 8);
        if (std::isfinite(f)) {
          out = f;
        } else {
          out = nullptr;
        }
        return true;
      }
      case Kind::kEnum: {
        uint32_t v = 0;
        if (!read_u32(v)) return false;
        const idl::EnumDef* ed = lib_.find_enum(t.name);
        if (ed != nullptr) {
          for (const auto& e : ed->values) {
            if (e.second == static_cast<int64_t>(v)) {
              out = e.first;
              return true;
            }
          }
        }
        out = v;
        return true;
      }
      case Kind::kString: {
        uint32_t len = 0;
        if (!read_u32(len)) return false;
        if (len > remaining()) {
          return fail("string length " + std::to_string(len) + " runs past the payload");
        }
        size_t n = len;
        // Fast CDR writes the terminating NUL and counts it.
        if (n > 0 && d_[pos_ + n - 1] == 0) --n;
        if (t.bound != 0 && n > t.bound) {
          return fail("string of " + std::to_string(n) + " characters exceeds its bound " +
                      std::to_string(t.bound));
        }
        out = std::string(reinterpret_cast<const char*>(d_ + pos_), n);
        pos_ += len;
        return true;
      }
      case Kind::kSequence: {
        if (depth > max_depth_) return fail("nesting deeper than " + std::to_string(max_depth_));
        uint32_t count = 0;
        if (!read_u32(count)) return false;
        if (t.bound != 0 && count > t.bound) {
          return fail("sequence of " + std::to_string(count) + " elements exceeds its bound " +
                      std::to_string(t.bound));
        }
        if (static_cast<uint64_t>(count) * min_size(*t.element, 0, 0) > remaining()) {
          return fail("sequence count " + std::to_string(count) + " runs past the payload");
        }
        out = Json::array();
        for (uint32_t i = 0; i < count; ++i) {
          path_.push_back("[" + std::to_string(i) + "]");
          Json v;
          if (!read_with_dims(*t.element, 0, v, depth + 1)) return false;
          out.push_back(std::move(v));
          path_.pop_back();
        }
        return true;
      }
      case Kind::kStruct:
        return read_struct(t.name, out, depth + 1);
      case Kind::kUnion:
        return read_union(t.name, out, depth + 1);
      default: {
        int64_t s = 0;
        uint64_t u = 0;
        bool is_signed = false;
        if (!read_integer(t.kind, s, u, is_signed)) return false;
        if (is_signed) {
          out = s;
        } else {
          out = u;
        }
        return true;
      }
    }
  }

  bool read_union(const std::string& name, Json& out, uint32_t depth) {
    if (depth > max_depth_) return fail("nesting deeper than " + std::to_string(max_depth_));
    const idl::UnionDef* ud = lib_.find_union(name);
    if (ud == nullptr) return fail("union " + name + " is not defined in the schema");
    Json disc;
    int64_t s = 0;
    uint64_t u = 0;
    bool is_signed = false;
    if (!read_integer(ud->discriminator.kind, s, u, is_signed)) return false;
    const int64_t d = is_signed ? s : static_cast<int64_t>(u);
    const idl::UnionCase* chosen = nullptr;
    for (const idl::UnionCase& c : ud->cases) {
      for (int64_t l : c.labels) {
        if (l == d) chosen = &c;
      }
    }
    if (chosen == nullptr) {
      for (const idl::UnionCase& c : ud->cases) {
        if (c.is_default) chosen = &c;
      }
    }
    out = Json::object();
    out["_d"] = d;
    if (chosen != nullptr) {
      path_.push_back(chosen->member.name);
      Json v;
      if (!read_with_dims(chosen->member.type, 0, v, depth)) return false;
      out[chosen->member.name] = std::move(v);
      path_.pop_back();
    }
    return true;
  }

  const idl::TypeLibrary& lib_;
  const uint8_t* d_;
  size_t n_;
  size_t pos_ = 0;
  bool little_;
  uint32_t max_depth_;
  std::vector<std::string> path_;
  std::string err_;
  size_t err_pos_ = 0;
};

}  // namespace

Status decode_cdr(const idl::TypeLibrary& lib, const std::string& type_name, const uint8_t* data,
                  size_t size, Json& out, const CdrDecodeOptions& options) {
  if (size < 4) {
    return Status::at(
        0, "CDR payload of " + std::to_string(size) + " bytes has no encapsulation header");
  }
  if (data[0] != 0 || data[1] > 1) {
    char buf[96];
    std::snprintf(buf, sizeof(buf),
                  "encapsulation %02x %02x is not plain CDR (only XCDR1 CDR_BE/CDR_LE)", data[0],
                  data[1]);
    return Status::at(0, buf);
  }
  CdrReader r(lib, data + 4, size - 4, data[1] == 1, options.max_depth);
  if (!r.read_struct(type_name, out, 0)) {
    return Status::at(r.error_pos(), type_name + " " + r.error());
  }
  if (!options.allow_trailing && r.pos() != size - 4) {
    return Status::at(r.pos() + 4,
                      std::to_string(size - 4 - r.pos()) + " trailing bytes after " + type_name);
  }
  return {};
}

Status ChannelDecoder::init(const Schema& schema, const std::string& message_encoding) {
  if (schema.encoding != "omgidl") {
    return Status::error("schema " + std::to_string(schema.id) + " '" + schema.name +
                         "' has encoding '" + schema.encoding +
                         "': only omgidl schemas can be decoded");
  }
  if (message_encoding != "cdr") {
    return Status::error("message encoding '" + message_encoding + "': only cdr can be decoded");
  }
  lib_ = idl::TypeLibrary();
  Status s = lib_.parse(std::string(schema.data.begin(), schema.data.end()));
  if (!s.ok()) return Status::error("schema '" + schema.name + "': IDL " + s.message);
  if (lib_.find_struct(schema.name) == nullptr) {
    return Status::error("schema '" + schema.name +
                         "': the IDL text defines no struct of that name");
  }
  root_ = schema.name;
  return {};
}

Status ChannelDecoder::decode(const uint8_t* data, size_t size, Json& out) const {
  return decode_cdr(lib_, root_, data, size, out);
}

}  // namespace kite::mcap
