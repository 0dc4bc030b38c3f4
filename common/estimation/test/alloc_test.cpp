// The per-sample paths of the estimator and the identifier (including the identification at a
// crossing) must not allocate: count global operator new calls around them.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"
#include "synthetic_flight.hpp"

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

namespace kite::estimation {
namespace {

TEST(Allocation, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(Allocation, UpdatesDoNotAllocate) {
  test::FlightConfig c;
  c.duration = 40.0;
  c.slow_from = 20.0;
  c.slow_to = 24.0;
  const auto f = test::generate_flight(c);
  StateEstimator est;
  OnlineIdentifier id;
  int updates = 0;
  const long before = g_allocations.load();
  for (const auto& fs : f) {
    const auto& e = est.update(fs.m);
    IdentifierSample s;
    s.stamp_ns = e.stamp_ns;
    s.seq = e.seq;
    s.theta = e.theta;
    s.phi = e.phi;
    s.r = e.r;
    s.v_theta_phi = e.v_theta_phi;
    s.gamma = e.gamma;
    s.delta = fs.delta;
    s.valid = e.status == EstimateStatus::kOk || e.status == EstimateStatus::kDegraded;
    updates += id.update(s) == IdentifierEvent::kUpdated ? 1 : 0;
  }
  id.identify_now(40.0);
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(updates, 3);  // the identification path did run
}

}  // namespace
}  // namespace kite::estimation
