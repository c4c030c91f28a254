#include "bench/core_probe.h"

#include <sched.h>

#include <chrono>
#include <cstdint>

namespace kdtrace {
namespace {

// The probe on the calling thread's core.
double coreProbeNanoseconds() {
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

}  // namespace

std::vector<double> coreProbesNanoseconds() {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return {coreProbeNanoseconds()};
  std::vector<double> probes;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &allowed)) continue;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    if (sched_setaffinity(0, sizeof one, &one) == 0) probes.push_back(coreProbeNanoseconds());
  }
  sched_setaffinity(0, sizeof allowed, &allowed);
  if (probes.empty()) probes.push_back(coreProbeNanoseconds());
  return probes;
}

}  // namespace kdtrace
