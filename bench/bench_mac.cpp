// Micro-benchmarks of the foundation's cell-wise kernels, at two grid sizes.
#include "bench/bench_common.hpp"
#include "kernels/divergence.hpp"
#include "kernels/mixture.hpp"
#include "solver/grid.hpp"

namespace plunge::bench {

namespace {
solver::Grid cube(int n) { return solver::Grid(unit_axis(n), unit_axis(n), unit_axis(n)); }

void BM_Divergence(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  solver::Grid grid = cube(n);
  FaceField u = grid.make_face_field("bench::u");
  CellField div = grid.make_cell_field("bench::div");
  const IndexBox box = grid.range(solver::Range::interior);
  for (auto _ : state) time_kernel(state, [&] { kernels::divergence(box, grid.metric(), u, div); });
  // Three face arrays read, one cell array written.
  report_bandwidth(state, 4.0 * sizeof(Real) * box.size());
}
BENCHMARK(BM_Divergence)->Arg(64)->Arg(128)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_MixtureProperties(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  solver::Grid grid = cube(n);
  CellField alpha = grid.make_cell_field("bench::alpha"), rho = grid.make_cell_field("bench::rho"),
            mu = grid.make_cell_field("bench::mu");
  const IndexBox box = grid.range(solver::Range::interior);
  const kernels::PhaseProperties p{998.2, 1.225, 1.003e-3, 1.7894e-5};
  for (auto _ : state) time_kernel(state, [&] { kernels::mixture_properties(box, alpha, rho, mu, p); });
  report_bandwidth(state, 3.0 * sizeof(Real) * box.size());
}
BENCHMARK(BM_MixtureProperties)->Arg(64)->Arg(128)->UseManualTime()->Unit(benchmark::kMicrosecond);
}  // namespace

}  // namespace plunge::bench
