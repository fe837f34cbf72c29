// Shared pieces of the micro-benchmarks: every kernel benchmark reports bytes/s and its ratio to
// the STREAM-triad bandwidth measured at the start of the same run (bench_main.cpp), so the
// ratio holds on a noisy or unfamiliar machine.
#pragma once

#include "kernels/types.hpp"
#include "solver/axis_spec.hpp"

#include <benchmark/benchmark.h>

#include <chrono>

namespace plunge::bench {

// A uniform axis of n cells on [0, 1] m.
inline solver::AxisSpec unit_axis(int n) {
  solver::AxisSpec a;
  a.lo = 0, a.hi = 1, a.cells = n;
  return a;
}

// Triad bandwidth [bytes/s] measured in this run before the benchmarks start.
double triad_bandwidth();

// Times one call of `kernel` with fences around it (UseManualTime), as Kokkos' perf tests do.
template <class F>
void time_kernel(benchmark::State& state, F&& kernel) {
  Kokkos::fence();
  const auto t0 = std::chrono::steady_clock::now();
  kernel();
  Kokkos::fence();
  state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

// bytes_per_iteration: the minimum traffic of the kernel (each array read or written once).
inline void report_bandwidth(benchmark::State& state, double bytes_per_iteration) {
  state.SetBytesProcessed(static_cast<int64_t>(bytes_per_iteration * state.iterations()));
  state.counters["GB/s"] = benchmark::Counter(bytes_per_iteration * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triad_ratio"] =
      benchmark::Counter(bytes_per_iteration / triad_bandwidth(), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace plunge::bench
