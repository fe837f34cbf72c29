// The wall-resolved channel of tests/unit/test_channel.cpp on finer wall-normal grids (label
// `long`): the same bounds (issue 18) on each, and the grid sequence printed.
#include "tests/unit/channel_cases.hpp"

#include <gtest/gtest.h>

#include <iostream>

using namespace plunge::validation;

TEST(ChannelLong, WallResolvedReTau1000GridSequence) {
  // The CI grid (first cell 5e-4, stretch 1.05 up to 0.02: 107 cells) halved twice in every
  // length: 2.5e-4, 1.03, 0.01 (193 cells) and 1.25e-4, 1.015, 0.005 (about 370 cells). The
  // momentum sweeps a predictor grow with the cells (the stretched axis' implicit diffusion is
  // solved by red-black sweeps: with 50 on 193 cells the spin-up had not ended by 150 s). Bounds,
  // those of the CI test on every grid: U+ within 3% at y+ = 50, 100, 200, 300 and 7% at y+ = 30,
  // U_b+ within 4%, the spin-up ended (1e-3 over the last 10 s).
  struct Grid {
    double wall, stretch, max_spacing;
    int sweeps;
  };
  for (const Grid g : {Grid{2.5e-4, 1.03, 0.01, 200}, Grid{1.25e-4, 1.015, 0.005, 600}}) {
    ChannelSetup s;
    s.wall_spacing = g.wall;
    s.stretch = g.stretch;
    s.max_spacing = g.max_spacing;
    s.sweeps = g.sweeps;
    const ChannelResult r = run_channel(s);
    report("wall-resolved, finer", r);
    EXPECT_LT(r.first_y_plus, 1.0);
    EXPECT_LT(r.bulk_change, 1e-3);
    EXPECT_NEAR(r.bulk / lm_bulk, 1.0, 0.04);
    EXPECT_NEAR(r.u_at(30) / lm_u[0], 1.0, 0.07);
    for (int m = 1; m < 5; ++m) EXPECT_NEAR(r.u_at(lm_y[m]) / lm_u[m], 1.0, 0.03) << "y+ = " << lm_y[m];
  }
}

TEST(ChannelLong, CutCellWallsRotatedTenDegrees) {
  // Issue 18's second cut-cell check: the wall-function channel between body walls at 10 degrees
  // to the grid (tan = 12 / 68 on cells of 0.2 delta, periodic in x and z;
  // tests/unit/channel_cases.hpp) gives the domain-wall channel's U_b+ on the same cells within
  // 2%, the bound the issue set before the run. It failed at +24% until the mostly-solid cut
  // cells held their samples' wall values and the convection took its flux form
  // (docs/turbulence.md, section 3): -1.0% since; 2 min on 2 cores.
  ChannelSetup wall;
  wall.cells = 5;
  const ChannelResult reference = run_channel(wall);
  BodyChannelSetup s;
  s.cells = 5;
  s.rotated = true;
  s.stl = testing::TempDir() + "rotated_slabs.stl";
  const BodyChannelResult r = run_body_channel(s);
  report_body_channel("rotated 10 deg", r, reference);
  EXPECT_LT(r.bulk_change, 1e-3);
  EXPECT_NEAR(r.bulk / reference.bulk, 1.0, 0.02);
}
