#include "mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>

namespace kite::mcap {

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
    case Compression::kNone:
      break;
  }
  return "";
}

bool parse_compression(const std::string& name, Compression& out) {
  if (name.empty() || name == "none") {
    out = Compression::kNone;
  } else if (name == "lz4") {
    out = Compression::kLz4;
  } else if (name == "zstd") {
    out = Compression::kZstd;
  } else {
    return false;
  }
  return true;
}

Compressor::Compressor() = default;

Compressor::~Compressor() {
  if (zstd_cctx_ != nullptr) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_));
}

std::string Compressor::compress(Compression c, const uint8_t* in, size_t n,
                                 std::vector<uint8_t>& out) {
  if (c == Compression::kLz4) {
    LZ4F_preferences_t prefs;
    std::memset(&prefs, 0, sizeof(prefs));
    prefs.frameInfo.contentSize = n;
    out.resize(LZ4F_compressFrameBound(n, &prefs));
    size_t r = LZ4F_compressFrame(out.data(), out.size(), in, n, &prefs);
    if (LZ4F_isError(r)) return std::string("lz4 compression failed: ") + LZ4F_getErrorName(r);
    out.resize(r);
    return {};
  }
  if (c == Compression::kZstd) {
    if (zstd_cctx_ == nullptr) zstd_cctx_ = ZSTD_createCCtx();
    if (zstd_cctx_ == nullptr) return "zstd: cannot create context";
    out.resize(ZSTD_compressBound(n));
    // Level 3 (zstd's default): a good ratio at a few hundred MB/s, far above our rate.
    size_t r =
        ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_), out.data(), out.size(), in, n, 3);
    if (ZSTD_isError(r)) return std::string("zstd compression failed: ") + ZSTD_getErrorName(r);
    out.resize(r);
    return {};
  }
  out.assign(in, in + n);
  return {};
}

std::string decompress(const std::string& name, const uint8_t* in, size_t n, uint64_t expected,
                       std::vector<uint8_t>& out) {
  if (name.empty()) {
    if (n != expected) {
      return "uncompressed chunk: records length " + std::to_string(n) +
             " differs from uncompressed_size " + std::to_string(expected);
    }
    out.assign(in, in + n);
    return {};
  }
  if (name == "lz4") {
    out.resize(expected);
    LZ4F_dctx* dctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) {
      return "lz4: cannot create context";
    }
    size_t dst_pos = 0, src_pos = 0;
    std::string err;
    while (true) {
      size_t dst_size = expected - dst_pos;
      size_t src_size = n - src_pos;
      size_t r =
          LZ4F_decompress(dctx, out.data() + dst_pos, &dst_size, in + src_pos, &src_size, nullptr);
      if (LZ4F_isError(r)) {
        err = std::string("lz4 data corrupt: ") + LZ4F_getErrorName(r);
        break;
      }
      dst_pos += dst_size;
      src_pos += src_size;
      if (r == 0) break;  // frame complete
      if (src_size == 0 && dst_size == 0) {
        err = "lz4 data truncated or larger than uncompressed_size";
        break;
      }
    }
    LZ4F_freeDecompressionContext(dctx);
    if (err.empty() && dst_pos != expected) {
      err = "lz4 data decompresses to " + std::to_string(dst_pos) +
            " bytes, uncompressed_size says " + std::to_string(expected);
    }
    return err;
  }
  if (name == "zstd") {
    out.resize(expected);
    size_t r = ZSTD_decompress(out.data(), expected, in, n);
    if (ZSTD_isError(r)) return std::string("zstd data corrupt: ") + ZSTD_getErrorName(r);
    if (r != expected) {
      return "zstd data decompresses to " + std::to_string(r) + " bytes, uncompressed_size says " +
             std::to_string(expected);
    }
    return {};
  }
  return "unknown compression '" + name + "' (supported: none, lz4, zstd)";
}

}  // namespace kite::mcap
