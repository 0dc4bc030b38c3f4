// McapWriter::write() does not allocate per message once its buffers have grown (the
// recorder writes ~900 messages/s from a non-real-time thread, but should stay cheap).
// Counts global operator new calls in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "mcap/writer.hpp"
#include "test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace kite::mcap {
namespace {

TEST(WriterAlloc, SteadyStateWritesDoNotAllocate) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    const std::string path = test::temp_path("alloc.mcap");
    McapWriter w;
    WriterOptions o;
    o.compression = c;
    o.chunk_duration_ns = 0;  // only size closes chunks: none closes while we count
    ASSERT_TRUE(w.open(path, o).ok());
    uint16_t s =
        w.add_schema("m::S", "omgidl", std::string("module m { struct S { double x; }; };"));
    uint16_t ch[3];
    for (int k = 0; k < 3; ++k) ch[k] = w.add_channel("t" + std::to_string(k), s, "cdr");
    std::vector<uint8_t> payload(150, 0x3F);
    uint64_t t = 1000;
    auto burst = [&](int n) {
      for (int i = 0; i < n; ++i) {
        t += 1'000'000;
        ASSERT_TRUE(w.write(ch[i % 3], static_cast<uint32_t>(i), t, t, payload).ok());
      }
    };
    burst(3000);  // grows the index vectors
    ASSERT_TRUE(w.flush().ok());
    const long before = g_allocations.load();
    burst(3000);  // same shape: must reuse every buffer
    const long during = g_allocations.load() - before;
    EXPECT_EQ(during, 0) << compression_name(c);
    ASSERT_TRUE(w.close().ok());
    std::remove(path.c_str());
  }
}

}  // namespace
}  // namespace kite::mcap
