// Maps an HTTP request target of the operator page to a file below the asset directory
// (services/viewer/www), refusing everything else: only '/' separated segments of
// [A-Za-z0-9._-] that do not start with '.', no "..", no percent-escapes, no empty
// segment, at most 200 characters. "/" is "index.html"; a query string is ignored.
#pragma once

#include <string>

namespace kite::viewer {

// "" and *relative set on success; else why the target is refused (HTTP 400 or 404).
std::string resolve_asset(const std::string& target, std::string* relative);

// Content-Type of a file name by its extension ("application/octet-stream" if unknown).
const char* content_type(const std::string& file);

}  // namespace kite::viewer
