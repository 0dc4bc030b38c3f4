// Chunk compression for MCAP: "" (none), "lz4" (LZ4 frame format), "zstd" (Zstandard
// frame), the well-known MCAP compression names.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kite::mcap {

enum class Compression { kNone, kLz4, kZstd };

// The MCAP name of a compression: "", "lz4", "zstd".
const char* compression_name(Compression c);
// Parses "none"/""/"lz4"/"zstd"; false for anything else.
bool parse_compression(const std::string& name, Compression& out);

// Reusable compressor state (zstd context), so closing a chunk does not allocate it anew.
class Compressor {
 public:
  Compressor();
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  // Compresses `in` into `out` (resized). Returns an empty string or the error.
  std::string compress(Compression c, const uint8_t* in, size_t n, std::vector<uint8_t>& out);

 private:
  void* zstd_cctx_ = nullptr;
};

// Decompresses a chunk's records: `name` is the chunk's compression string, `expected`
// its uncompressed_size (the output must be exactly that size). Returns an empty string
// or the problem ("unknown compression 'br'", "lz4 frame corrupt", ...).
std::string decompress(const std::string& name, const uint8_t* in, size_t n, uint64_t expected,
                       std::vector<uint8_t>& out);

}  // namespace kite::mcap
