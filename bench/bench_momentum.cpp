// Momentum predictor kernels: one red-black Gauss-Seidel sweep (both colours, coefficients
// recomputed in the sweep) and the row residual, at two grid sizes.
#include "bench/bench_common.hpp"
#include "kernels/momentum.hpp"
#include "solver/grid.hpp"

namespace plunge::bench {

namespace {
struct MomentumSetup {
  solver::Grid grid;
  FaceField u, un, unm1;
  CellField rho, mu, p;
  kernels::MomentumInputs in;
  explicit MomentumSetup(int n, bool is_2d)
      : grid(unit_axis(n), is_2d ? unit_axis(1) : unit_axis(n), unit_axis(n)),
        u(grid.make_face_field("bench::u")),
        un(grid.make_face_field("bench::un")),
        unm1(grid.make_face_field("bench::unm1")),
        rho(grid.make_cell_field("bench::rho")),
        mu(grid.make_cell_field("bench::mu")),
        p(grid.make_cell_field("bench::p")) {
    Kokkos::deep_copy(rho, 998.2);
    Kokkos::deep_copy(mu, 1e-3);
    for (int c = 0; c < 3; ++c) {
      Kokkos::deep_copy(u[c], 0.1);
      Kokkos::deep_copy(un[c], 0.1);
      Kokkos::deep_copy(unm1[c], 0.1);
    }
    in.g = grid.metric();
    in.uk = u;
    in.un = un;
    in.unm1 = unm1;
    in.rho = rho;
    in.mu = mu;
    in.p = p;
    for (int a = 0; a < 3; ++a) in.gravity[a] = 0;
    in.gravity[2] = -9.81;
    in.c0 = 1.5, in.c1 = -2, in.c2 = 0.5, in.inv_dt = 1e3, in.relax = 1, in.is_2d = is_2d;
  }
};

// Minimum traffic of one x-momentum row: the unknown read and written, u^n, u^{n-1}, the two
// other advecting components, rho, mu and p once each: 9 doubles per face.
void BM_MomentumSweep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool is_2d = state.range(1) != 0;
  MomentumSetup s(n, is_2d);
  IndexBox box = s.grid.faces(0);
  box.begin[0] += 1;
  box.end[0] -= 1;
  View3 x = s.u.x;
  for (auto _ : state)
    time_kernel(state, [&] {
      kernels::momentum_sweep(s.in, 0, box, x, 0);
      kernels::momentum_sweep(s.in, 0, box, x, 1);
    });
  report_bandwidth(state, 9.0 * sizeof(Real) * box.size());
  state.counters["faces"] = double(box.size());
}
BENCHMARK(BM_MomentumSweep)->Args({512, 1})->Args({1024, 1})->Args({64, 0})->Args({128, 0})
    ->UseManualTime()->Unit(benchmark::kMillisecond);
}  // namespace

}  // namespace plunge::bench
