// Fully developed channel flow with the k-omega model (issue 18): periodic along the flow, driven
// by the mean pressure gradient, no-slip walls with the wall treatment of docs/turbulence.md
// (section 3), against Lee and Moser's DNS at Re_tau = 1000 and the log law (the setup:
// tests/unit/channel_cases.hpp).
#include "tests/unit/channel_cases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

using namespace plunge::validation;

TEST(Channel, WallResolvedReTau1000AgainstLeeMoser) {
  // Issue 18's bounds, set before the run: with the first cell below y+ = 1, U+ within 3% of the
  // DNS at y+ = 50, 100, 200, 300 and within 7% at y+ = 30 (k-omega models sit about 5% low
  // there), U_b+ within 4%. The spin-up must have ended: U_b+ moving by less than 1e-3 over the
  // last 10 s. The wall shear from the wall function's viscosity within 1% of G delta (the
  // momentum balance of the steady state). First cell 5e-4 (y+ = 0.25 at its centre), stretched
  // by 1.05 up to 0.02 (107 cells).
  ChannelSetup s;
  s.wall_spacing = 5e-4;
  s.stretch = 1.05;
  s.max_spacing = 0.02;
  const ChannelResult r = run_channel(s);
  report("wall-resolved", r);
  EXPECT_LT(r.first_y_plus, 1.0);
  EXPECT_LT(r.bulk_change, 1e-3);
  EXPECT_NEAR(r.wall_shear, 1.0, 0.01);
  EXPECT_NEAR(r.bulk / lm_bulk, 1.0, 0.04);
  EXPECT_NEAR(r.u_at(30) / lm_u[0], 1.0, 0.07);
  for (int m = 1; m < 5; ++m) EXPECT_NEAR(r.u_at(lm_y[m]) / lm_u[m], 1.0, 0.03) << "y+ = " << lm_y[m];
  RecordProperty("bulk", std::to_string(r.bulk));
}

TEST(Channel, WallFunctionReTau1000AgainstLeeMoser) {
  // The same channel on a uniform grid of 10 cells (the first cell centre at y+ = 50, in the log
  // layer: the wall function carries the wall shear). Issue 18's bounds, set before the run: U+
  // within 3% at the DNS points at or beyond the first cell centre (y+ = 50, 100, 200, 300), U_b+
  // within 4% (its cell average against the DNS's), the spin-up ended (1e-3 over 10 s), the wall
  // shear within 1% of G delta.
  ChannelSetup s;
  s.cells = 10;
  const ChannelResult r = run_channel(s);
  report("wall function, y+ = 50", r);
  EXPECT_NEAR(r.first_y_plus, 50, 1e-9);
  EXPECT_LT(r.bulk_change, 1e-3);
  EXPECT_NEAR(r.wall_shear, 1.0, 0.01);
  EXPECT_NEAR(r.bulk / lm_bulk, 1.0, 0.04);
  for (int m = 1; m < 5; ++m) EXPECT_NEAR(r.u_at(lm_y[m]) / lm_u[m], 1.0, 0.03) << "y+ = " << lm_y[m];
}

TEST(Channel, WallFunctionAtYPlus1000FollowsTheLogLaw) {
  // The paper's helicopter spacing puts the first water cell near y+ = 1000 (docs/turbulence.md,
  // section 3): a channel at Re_tau = 10000 on 5 uniform cells has its first cell centre there.
  // Issue 18's bound, set before the run: U+ at the first cell within 3% of the log law with
  // kappa = 0.41, B = 5.2 (22.05); the spin-up ended and the wall shear within 1% of G delta.
  ChannelSetup s;
  s.re_tau = 10000;
  s.cells = 5;
  const ChannelResult r = run_channel(s);
  const double log_law = std::log(1000.0) / 0.41 + 5.2;
  std::cout << "[ channel ] wall function, Re_tau = 10000: first cell y+ " << r.first_y_plus << ", U+ "
            << r.u_plus[0] << " (log law " << log_law << ", " << std::showpos << 100 * (r.u_plus[0] / log_law - 1)
            << std::noshowpos << "%); U_b+ " << r.bulk << ", its change over the last 10 s " << r.bulk_change
            << "; tau_w " << r.wall_shear << "\n";
  EXPECT_NEAR(r.first_y_plus, 1000, 1e-9);
  EXPECT_LT(r.bulk_change, 1e-3);
  EXPECT_NEAR(r.wall_shear, 1.0, 0.01);
  EXPECT_NEAR(r.u_plus[0] / log_law, 1.0, 0.03);
}

TEST(Channel, WallFunctionOnCutCellWallsGivesTheDomainWallsBulkVelocity) {
  // Issue 18's check of the cut-cell wall treatment: the wall-function channel with its wall as a
  // body whose face lies 0.3 of a cell off the grid lines (tests/unit/channel_cases.hpp) gives the
  // domain-wall channel's U_b+ (the same Re_tau, cells of 0.1 delta) within 2%, the bound the
  // issue set before the run. The same channel rotated 10 degrees to the grid is the long test
  // ChannelLong.CutCellWallsRotatedTenDegrees.
  ChannelSetup wall;
  wall.cells = 10;
  const ChannelResult reference = run_channel(wall);
  BodyChannelSetup s;
  s.stl = testing::TempDir() + "aligned_slab.stl";
  const BodyChannelResult r = run_body_channel(s);
  report_body_channel("aligned, offset 0.3 h", r, reference);
  EXPECT_LT(r.bulk_change, 1e-3);
  EXPECT_NEAR(r.bulk / reference.bulk, 1.0, 0.02);
}

TEST(Channel, ABodyAcrossAPeriodicSideMustRepeatWithTheDomain) {
  // The same slab reaching only 1 m beyond x = 0 and x = 4: the ghost cells 2 and 4 m beyond
  // the seam are water where the cells they wrap to are cut, so the seam's cells would see
  // another wall than the other side's. Refused before any step, naming the body and the axis.
  BodyChannelSetup s;
  s.pad = 1;
  s.stl = testing::TempDir() + "short_slab.stl";
  try {
    plunge::solver::Simulation sim(plunge::solver::parse_case(body_channel_case(s), "short_slab.toml"));
    std::ostringstream log;
    sim.run("", log);  // the body is cut at the run's start
    FAIL() << "a body that does not repeat across the periodic x sides was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("short_slab.toml: [body] crosses the periodic x sides but does not repeat"), std::string::npos)
        << what;
  }
}
