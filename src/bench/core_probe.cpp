#include "bench/core_probe.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>

namespace kdtrace {
namespace {

// The arithmetic probe on the calling thread's core.
double arithmeticProbeNanoseconds() {
  constexpr long kRounds = 1 << 19;
  std::uint64_t a = 1, b = 2, c = 3, d = 4;
  const auto start = std::chrono::steady_clock::now();
  for (long round = 0; round < kRounds; ++round) {
    a = a * 3 + 1;
    b = b * 5 + 1;
    c = c * 7 + 1;
    d = d * 9 + 1;
    // Keeps the chains in registers and the loop as written: without it
    // the compiler may fold or vectorise the rounds.
    asm volatile("" : "+r"(a), "+r"(b), "+r"(c), "+r"(d));
  }
  const std::chrono::duration<double, std::nano> elapsed = std::chrono::steady_clock::now() - start;
  return elapsed.count() / kRounds;
}

// One cache line of the cache probe's cycle: the index of the next line.
struct alignas(64) CycleLine {
  std::uint32_t next;
};

// Lines filling half the L2 cache (512 KB where the system does not say),
// linked into one cycle in a random order, so that the processor can
// neither prefetch the next line nor load two at once.
std::vector<CycleLine> randomCycle() {
  const long l2_bytes = sysconf(_SC_LEVEL2_CACHE_SIZE);
  const std::size_t lines = std::size_t(l2_bytes > 0 ? l2_bytes : 1 << 20) / 2 / sizeof(CycleLine);
  std::vector<std::uint32_t> order(lines);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin() + 1, order.end(), std::mt19937(1));
  std::vector<CycleLine> cycle(lines);
  for (std::size_t i = 0; i < lines; ++i) cycle[order[i]].next = order[(i + 1) % lines];
  return cycle;
}

// The cache probe on the calling thread's core.
double cacheProbeNanoseconds(const std::vector<CycleLine>& cycle) {
  std::uint32_t line = 0;
  for (std::size_t step = 0; step < cycle.size(); ++step) line = cycle[line].next;
  const std::size_t steps = 2 * cycle.size();
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t step = 0; step < steps; ++step) line = cycle[line].next;
  const std::chrono::duration<double, std::nano> elapsed = std::chrono::steady_clock::now() - start;
  // Keeps the walk, whose end nothing else reads.
  asm volatile("" : : "r"(line));
  return elapsed.count() / double(steps);
}

// probe() on each core the process may run on (on the calling thread's
// core alone where it cannot move).
template <typename Probe>
std::vector<double> onEachCore(Probe probe) {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return {probe()};
  std::vector<double> probes;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &allowed)) continue;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    if (sched_setaffinity(0, sizeof one, &one) == 0) probes.push_back(probe());
  }
  sched_setaffinity(0, sizeof allowed, &allowed);
  if (probes.empty()) probes.push_back(probe());
  return probes;
}

}  // namespace

std::vector<double> coreProbesNanoseconds() { return onEachCore(arithmeticProbeNanoseconds); }

std::vector<double> cacheProbesNanoseconds() {
  static const std::vector<CycleLine> cycle = randomCycle();
  return onEachCore([] { return cacheProbeNanoseconds(cycle); });
}

}  // namespace kdtrace
