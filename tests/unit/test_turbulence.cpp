// The k-omega model in the time step (solver/turbulence.hpp, issue 18): still water with the
// model on, against Wilcox's decay of homogeneous turbulence; the case keys.
#include "kernels/projection.hpp"
#include "solver/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

using namespace plunge;
using namespace plunge::solver;

namespace {

// The still water of test_two_phase.cpp (a free surface inside a cell of a stretched z axis,
// open top), at density ratio 1000 exactly, with the model on and k, omega given; free-slip walls,
// since the decay of homogeneous turbulence is the reference: a no-slip wall holds omega at its
// wall value in the cells beside it (docs/turbulence.md, section 3), which is not homogeneous.
std::string still_water_k_omega(double k0, double omega0, const std::string& extra = "") {
  std::ostringstream s;
  s << "[case]\nname = \"still_k_omega\"\n"
    << "[grid.x]\nlo = 0.0\nhi = 0.2\ncells = 20\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.01\ncells = 1\n"
    << "[grid.z]\nlo = 0.0\nhi = 0.2\nstretch_ratio = 1.1\nmax_spacing = 0.02\n"
    << "[[grid.z.zones]]\nlo = 0.08\nhi = 0.12\nspacing = 0.004\n"
    << "[fluids]\nwater_density = 1000.0\nair_density = 1.0\n"
    << "[water]\nlevel = 0.1013\n"
    << "[boundary]\nx_lo = \"wall_free_slip\"\nx_hi = \"wall_free_slip\"\nz_lo = \"wall_free_slip\"\n"
    << "z_hi = \"pressure_outlet\"\n"
    << "[time]\nend = 1.0\ndt = 1e-3\nadaptive = true\ndt_max = 5e-3\n"
    << "[turbulence]\nmodel = \"k_omega\"\nk = " << k0 << "\nomega = " << omega0 << "\n" << extra;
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

TEST(Turbulence, LowReynoldsDecayFollowsItsOwnOde) {
  // The low-Re correction (docs/turbulence.md, section 2) in still water: homogeneous decay with
  // Re_T = k / (omega nu) from 10 in the water (k0 = 1e-4 m^2/s^2, omega0 = 10 1/s) and 0.56 in
  // the air, where alpha* and beta* differ from the standard values by 37% and 21% (water), 89%
  // and 73% (air): dk/dt = -beta*(Re_T) omega k, domega/dt = -beta_0 omega^2, integrated here
  // by RK4 on 1e5 steps per fluid, against every cell wholly in one fluid and 30 mm or more from
  // the surface, within the 1e-3 of the standard decay test. The standard decay's k at the end is 13% lower (water), so the
  // correction is what is measured.
  const double k0 = 1e-4, omega0 = 10;
  Simulation sim(parse_case(still_water_k_omega(k0, omega0, "low_re = true\n"), "still_low_re"));
  std::ostringstream log;
  sim.run("", log);
  const double t = sim.time();
  kernels::KOmegaConstants c;
  c.low_re = 1;
  auto ode = [&](double nu) {
    double k = k0, w = omega0;
    const int n = 100000;
    const double h = t / n;
    auto rhs = [&](double kk, double ww, double& dk, double& dw) {
      const kernels::LowReFactors f = kernels::low_re_factors(kk / (ww * nu), c);
      dk = -c.beta_star0 * f.beta_star_factor * ww * kk;
      dw = -c.beta0 * ww * ww;
    };
    for (int m = 0; m < n; ++m) {
      double k1, w1, k2, w2, k3, w3, k4, w4;
      rhs(k, w, k1, w1);
      rhs(k + 0.5 * h * k1, w + 0.5 * h * w1, k2, w2);
      rhs(k + 0.5 * h * k2, w + 0.5 * h * w2, k3, w3);
      rhs(k + h * k3, w + h * w3, k4, w4);
      k += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      w += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
    }
    return k;
  };
  const Fluids fl = sim.config().fluids;
  const double k_water = ode(fl.water_viscosity / fl.water_density), k_air = ode(fl.air_viscosity / fl.air_density);
  const IndexBox b = sim.grid().range(Range::interior);
  auto k = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().tke);
  auto alpha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().alpha);
  double err_water = 0, err_air = 0;
  int n_water = 0, n_air = 0;
  const std::vector<double>& z = sim.grid().nodes(2);
  for (int kk = b.begin[2]; kk < b.end[2]; ++kk)
    for (int i = b.begin[0]; i < b.end[0]; ++i) {
      // The two fluids decay at different rates, and k diffuses across the surface between them
      // (sqrt(nu_eff t) about 5 mm in the air): the cells within 30 mm of it are left out.
      const int n = kk - Grid::ghosts;
      if (std::fabs(0.5 * (z[n] + z[n + 1]) - 0.1013) < 0.03) continue;
      const double a = alpha(i, b.begin[1], kk), v = k(i, b.begin[1], kk);
      // Wholly one fluid: the mixture's nu is that fluid's to 1e-9.
      if (a > 1 - 1e-12) err_water = std::max(err_water, std::fabs(v / k_water - 1)), ++n_water;
      if (a < 1e-12) err_air = std::max(err_air, std::fabs(v / k_air - 1)), ++n_air;
    }
  const double standard = k0 * std::pow(1 + c.beta0 * omega0 * t, -c.beta_star0 / c.beta0);
  std::cout << "[ k-omega ] low-Re decay to t = " << t << " s: k in the water " << k_water << " (standard model "
            << standard << "), largest error " << err_water << " over " << n_water << " cells; in the air " << k_air
            << ", largest error " << err_air << " over " << n_air << " cells\n";
  ASSERT_GT(n_water, 100);
  ASSERT_GT(n_air, 100);
  EXPECT_LT(err_water, 1e-3);
  EXPECT_LT(err_air, 1e-3);
  EXPECT_GT(std::fabs(k_water / standard - 1), 0.05);  // the correction does change the decay
}

namespace {

struct WedgeRun {
  double a_max = -1e300, ratio_water_at_peak = 0, t_peak = 0, y_plus_max = 0, y_plus_mean = 0;  // at the peak
  double k_min = 1e300, omega_min = 1e300;  // over the fluid cells at the end
  bool finite = true;
  long floored = 0;
  double turbulence_seconds = 0, step_seconds = 0;
};

// cases/wedge_drop_half.toml on 1 mm cells to 1.6 ms (the a_z peak is at 1.44 ms), with the
// model and its viscosity ratio as given ("" keeps the case's laminar model).
WedgeRun wedge_drop_1mm(const std::string& model, double viscosity_ratio) {
  Case c = load_case(std::string(PLUNGE_SOURCE_DIR) + "/cases/wedge_drop_half.toml");
  for (int d : {0, 2})
    for (auto& zone : c.axis[d].zones) zone.spacing = 0.001;
  c.time.end = 0.0016;
  c.output.snapshot_at_peak.clear();
  if (!model.empty()) {
    c.turbulence.model = TurbulenceModel::k_omega;
    c.turbulence.viscosity_ratio = viscosity_ratio;
  }
  Simulation sim(c);
  WedgeRun r;
  std::ostringstream log;
  sim.run("", log, [&](const Simulation& s, const StepStats& st) {
    r.floored += st.turbulence.floored_cells;
    r.turbulence_seconds += st.turbulence.seconds;
    r.step_seconds += st.step_seconds;
    if (std::isnan(s.contact_time())) return;
    const double a = s.body()->rigid_body().state().acceleration[2];
    if (a > r.a_max) {
      r.a_max = a;
      r.t_peak = s.time() - s.contact_time();
      r.ratio_water_at_peak = st.turbulence.max_ratio_water;
      r.y_plus_max = st.turbulence.y_plus_max;
      r.y_plus_mean = st.turbulence.y_plus_mean;
    }
  });
  EXPECT_FALSE(std::isnan(sim.contact_time())) << log.str();
  if (sim.fields().turbulent()) {
    const IndexBox b = sim.grid().range(Range::interior);
    auto k = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().tke);
    auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().omega);
    auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().fluid_fraction);
    for (int kk = b.begin[2]; kk < b.end[2]; ++kk)
      for (int j = b.begin[1]; j < b.end[1]; ++j)
        for (int i = b.begin[0]; i < b.end[0]; ++i) {
          if (f(i, j, kk) <= 0) continue;
          r.finite = r.finite && std::isfinite(k(i, j, kk)) && std::isfinite(w(i, j, kk));
          r.k_min = std::min(r.k_min, k(i, j, kk));
          r.omega_min = std::min(r.omega_min, w(i, j, kk));
        }
  }
  std::ostringstream what;
  if (model.empty())
    what << "laminar";
  else
    what << model << ", viscosity ratio " << viscosity_ratio;
  std::cout << "[ k-omega ] wedge drop 1 mm, " << what.str() << ": a_zmax " << r.a_max << " m/s^2 at "
            << r.t_peak * 1e3 << " ms after contact";
  if (!model.empty())
    std::cout << ", mu_t / mu in the water at the peak " << r.ratio_water_at_peak << ", y+ on the wetted wedge there "
              << r.y_plus_max << " (largest), " << r.y_plus_mean << " (mean), k min " << r.k_min
              << ", omega min " << r.omega_min << ", floored " << r.floored << ", turbulence "
              << 100 * r.turbulence_seconds / r.step_seconds << "% of the step time";
  std::cout << "\n";
  return r;
}

}  // namespace

TEST(Turbulence, FreeFallWedgeWithKOmegaKeepsTheLaminarPeak) {
  // Issue 18: the 20-degree wedge's free fall (test_wedge_entry.cpp) with the model on, 1 mm
  // cells: a_zmax within 3% of the laminar run's (the impact is inviscid at first order: its
  // pressure peak is set by the added mass, Reynolds numbers 1e5-1e6), k and omega finite and
  // positive everywhere with nothing floored, mu_t / mu in the water at the peak above 1 (or
  // the model does nothing); and the ambient omega times 10 (viscosity ratio 10 -> 1) moves
  // a_zmax by less than 1% (the ambient turbulence decays in the water long before the impact
  // shears it). y+ on the wedge is reported: the wall function gives the viscous loads their
  // shear, rho u*^2, holds omega's wall value in the wall cells and applies the wall friction
  // (kernels/wall_function.hpp; the convection then in flux form, kernels/momentum.hpp).
  const WedgeRun laminar = wedge_drop_1mm("", 0);
  const WedgeRun model = wedge_drop_1mm("k_omega", 10);
  const WedgeRun stiff = wedge_drop_1mm("k_omega", 1);
  EXPECT_NEAR(model.a_max / laminar.a_max, 1, 0.03);
  EXPECT_GT(model.y_plus_max, 1);  // a 1 mm cell beside a wedge entering at 5 m/s: y+ of hundreds
  EXPECT_NEAR(stiff.a_max / model.a_max, 1, 0.01);
  for (const WedgeRun* r : {&model, &stiff}) {
    EXPECT_TRUE(r->finite);
    EXPECT_GT(r->k_min, 0);
    EXPECT_GT(r->omega_min, 0);
    EXPECT_EQ(r->floored, 0);
    EXPECT_GT(r->ratio_water_at_peak, 1);
  }
}
