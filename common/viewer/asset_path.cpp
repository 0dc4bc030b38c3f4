#include "viewer/asset_path.hpp"

#include <cstring>

namespace kite::viewer {

std::string resolve_asset(const std::string& target, std::string* relative) {
  std::string path = target.substr(0, target.find_first_of("?#"));
  if (path.empty() || path[0] != '/') return "target does not start with '/'";
  if (path.size() > 200) return "target longer than 200 characters";
  if (path == "/") {
    *relative = "index.html";
    return {};
  }
  std::string out;
  size_t i = 1;
  while (i <= path.size()) {
    size_t j = path.find('/', i);
    if (j == std::string::npos) j = path.size();
    const std::string seg = path.substr(i, j - i);
    if (seg.empty()) return "empty path segment";
    if (seg[0] == '.') return "path segment starts with '.'";
    for (char c : seg) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
      if (!ok) return "character not allowed in an asset path";
    }
    if (!out.empty()) out += '/';
    out += seg;
    i = j + 1;
  }
  *relative = out;
  return {};
}

const char* content_type(const std::string& file) {
  struct Entry {
    const char* ext;
    const char* type;
  };
  static const Entry kTypes[] = {{".html", "text/html; charset=utf-8"},
                                 {".js", "text/javascript; charset=utf-8"},
                                 {".mjs", "text/javascript; charset=utf-8"},
                                 {".css", "text/css; charset=utf-8"},
                                 {".png", "image/png"},
                                 {".svg", "image/svg+xml"},
                                 {".json", "application/json"},
                                 {".ico", "image/x-icon"}};
  for (const Entry& e : kTypes) {
    const size_t n = std::strlen(e.ext);
    if (file.size() >= n && file.compare(file.size() - n, n, e.ext) == 0) return e.type;
  }
  return "application/octet-stream";
}

}  // namespace kite::viewer
