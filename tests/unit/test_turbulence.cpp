// The k-omega model in the time step (solver/turbulence.hpp, issue 18): still water with the
// model on, against Wilcox's decay of homogeneous turbulence; the case keys.
#include "kernels/projection.hpp"
#include "solver/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

using namespace plunge;
using namespace plunge::solver;

namespace {

// The still water of test_two_phase.cpp (a free surface inside a cell of a stretched z axis,
// open top), at density ratio 1000 exactly, with the model on and k, omega given.
std::string still_water_k_omega(double k0, double omega0) {
  std::ostringstream s;
  s << "[case]\nname = \"still_k_omega\"\n"
    << "[grid.x]\nlo = 0.0\nhi = 0.2\ncells = 20\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.01\ncells = 1\n"
    << "[grid.z]\nlo = 0.0\nhi = 0.2\nstretch_ratio = 1.1\nmax_spacing = 0.02\n"
    << "[[grid.z.zones]]\nlo = 0.08\nhi = 0.12\nspacing = 0.004\n"
    << "[fluids]\nwater_density = 1000.0\nair_density = 1.0\n"
    << "[water]\nlevel = 0.1013\n"
    << "[boundary]\nx_lo = \"wall_no_slip\"\nx_hi = \"wall_no_slip\"\nz_lo = \"wall_no_slip\"\nz_hi = \"pressure_outlet\"\n"
    << "[time]\nend = 1.0\ndt = 1e-3\nadaptive = true\ndt_max = 5e-3\n"
    << "[turbulence]\nmodel = \"k_omega\"\nk = " << k0 << "\nomega = " << omega0 << "\n";
  return s.str();
}

struct Range2 {
  double lo, hi;
};
Range2 interior_range(const Grid& grid, const CellField& f) {
  const IndexBox b = grid.range(Range::interior);
  Range2 r{1e300, -1e300};
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f);
  for (int k = b.begin[2]; k < b.end[2]; ++k)
    for (int j = b.begin[1]; j < b.end[1]; ++j)
      for (int i = b.begin[0]; i < b.end[0]; ++i) r.lo = std::min(r.lo, h(i, j, k)), r.hi = std::max(r.hi, h(i, j, k));
  return r;
}

}  // namespace

TEST(Turbulence, StillWaterWithKOmegaStaysStillAndDecaysAsWilcox) {
  // Issue 18: max |u| below 1e-5 m/s after 1 s, as laminar (test_two_phase.cpp), and k, omega
  // within 1e-3 of the decay of homogeneous turbulence, omega = omega0 / (1 + beta_0 omega0 t),
  // k = k0 (1 + beta_0 omega0 t)^(-beta*_0 / beta_0), in every cell: the still water has no
  // strain to produce k, and uniform k and omega carry no diffusion. k0 = 1e-4 m^2/s^2,
  // omega0 = 10 1/s: mu_t = rho k / omega is 10 mu in the water, beta_0 omega0 t = 0.72.
  const double k0 = 1e-4, omega0 = 10;
  Simulation sim(parse_case(still_water_k_omega(k0, omega0), "still_k_omega"));
  std::ostringstream log;
  double worst = 0;
  long floored = 0;
  sim.run("", log, [&](const Simulation& s, const StepStats& st) {
    for (int d = 0; d < 3; ++d) worst = std::max(worst, kernels::max_abs(s.grid().faces(d), s.fields().velocity[d]));
    floored += st.turbulence.floored_cells;
  });
  const double t = sim.time();
  const double s = 1 + 0.072 * omega0 * t;
  const double w_exact = omega0 / s, k_exact = k0 * std::pow(s, -0.09 / 0.072);
  const Range2 k = interior_range(sim.grid(), sim.fields().tke), w = interior_range(sim.grid(), sim.fields().omega);
  const double k_error = std::max(std::fabs(k.lo / k_exact - 1), std::fabs(k.hi / k_exact - 1));
  const double w_error = std::max(std::fabs(w.lo / w_exact - 1), std::fabs(w.hi / w_exact - 1));
  std::cout << "[ k-omega ] still water, " << sim.step() << " steps to t = " << t << " s: max |u| = " << worst
            << " m/s; k in [" << k.lo << ", " << k.hi << "] (exact " << k_exact << ", error " << k_error
            << "), omega in [" << w.lo << ", " << w.hi << "] (exact " << w_exact << ", error " << w_error << ")\n";
  EXPECT_NEAR(t, 1.0, 1e-12);
  EXPECT_LT(worst, 1e-5) << log.str();
  EXPECT_LT(k_error, 1e-3);
  EXPECT_LT(w_error, 1e-3);
  EXPECT_EQ(floored, 0);
}
