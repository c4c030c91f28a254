#pragma once
// How much of its cores the bench has. A virtual machine's core may be one
// hyperthread of a physical core whose other hyperthread runs someone
// else's work; the two then share the core's arithmetic units, caches and
// branch predictors. On the AMD EPYC KVM guest of the performance log
// (2026-12-24) the engine's single rays then took 1.5 to 1.7 times as long
// and Embree's 1.15 to 1.3: the course teapot's ratio went from 0.94 to
// about 1.3. Each of the guest's cores is shared or not on its own, from
// moment to moment. A bench figure means little without knowing which
// machine it was measured on, so the bench times these probes on every
// core before each run of its images and reports them.

#include <vector>

namespace kdtrace {

// The arithmetic probe on each core the process may run on, in the order
// of their numbers: nanoseconds per round of a loop of four independent
// integer chains, which keeps all of the core's arithmetic units busy.
// Alone on its core a thread runs it at the core's full rate; with the
// other hyperthread busy, at up to half of it. (A single chain of dependent
// operations, which waits on each result, runs at the same rate either
// way.) About half a million rounds a core, a millisecond at most; the
// calling thread moves to each core in turn, then back to the cores it was
// allowed before.
std::vector<double> coreProbesNanoseconds();

// The cache probe on each core, in the same order: nanoseconds per load of
// a walk through a random cycle of cache lines filling half the core's L2
// cache, timed for two rounds of the cycle after one that brings it in.
// The arithmetic probe misses a neighbour that only thrashes the caches: on
// the AMD EPYC (Zen 5) guest of 2026-12-25 the arithmetic probe read 0.9 ns
// throughout, while a one-thread image of the 100k teapot took 5.6 ms or
// 7.5 to 8.4 ms, from one stretch of seconds to the next, and a walk of the
// core's whole L2 took about 20 ns a load in the first and 150 in the
// second, as if from memory (the performance log, stop 36).
std::vector<double> cacheProbesNanoseconds();

}  // namespace kdtrace
