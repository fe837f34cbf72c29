// Coupling validations too long for CI (label `long`; docs/bodies.md, section 5):
//  - the Yettou drop on 4 mm cells to 20 ms (tests/unit/yettou_cases.hpp), the CI size,
//    158 s on two quiet cores (session 10, 676 steps; 55 minutes on a machine shared with other
//    two-thread runs in session 8): its step follows the air squeezed out from under the wedge
//    (39 m/s at Courant 0.29 before contact). A heavy-to-light transition nobody tuned
//    (the added mass passes the body's at 16 ms), with no coupling key. Over the measured points
//    to 8.59 ms the rms difference must be at most 0.10 m/s (the bound), the run must not
//    be stopped by the guard, and the last outer residual must stay below 10 x outer_tolerance;
//  - the same drop on 2 mm cells to 40 ms after contact, every measured point (its CLI run's
//    first ETA: 57 minutes on two quiet cores);
//  - the asymmetric wedge light in pitch against a strongly coupled run (two runs, 71 s);
//  - the light wedge: the 20-degree free fall at a tenth of its mass on 0.158 mm cells, against
//    momentum theory until the added mass is 5 times the body's.
#include "analysis/logvinovich.hpp"
#include "bodies/rigid_body.hpp"
#include "solver/case.hpp"
#include "solver/simulation.hpp"
#include "tests/unit/yettou_cases.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using namespace plunge;

TEST(CouplingLong, YettouDropFollowsTheMeasuredVelocityOn4mmCells) {
  const solver::Case c = solver::load_case(std::string(PLUNGE_SOURCE_DIR) + "/cases/yettou_drop_half.toml");
  const validation::YettouRun r = validation::run_yettou(c);  // throws DivergenceError if the guard stops it
  ASSERT_FALSE(std::isnan(r.contact));
  // The measured drop's initial condition: 5.05 m/s when the keel reaches the water, given to
  // three figures (+- 0.005). The air under the keel costs 0.0068 m/s on 4 mm cells and 0.0038 on
  // 2 mm (session 10), which the case's start at 5.0490 m/s makes up for on the 4 mm grid.
  EXPECT_NEAR(r.v_contact, 5.05, 0.005);
  const validation::YettouErrors e = validation::compare_yettou(r, 8.6, "4 mm");
  validation::compare_yettou(r, 20, "4 mm, to 20 ms (not checked)");
  EXPECT_EQ(e.points, 5);
  EXPECT_LE(e.rms, 0.10);
  EXPECT_LT(r.worst_outer, 10.0);
}

TEST(CouplingLong, YettouDropFollowsTheMeasuredVelocityOn2mmCellsTo40ms) {
  // The fine run: 2 mm cells over the same region, to 40 ms after contact, every measured
  // point. Bounds: rms at most 0.19 m/s and largest at most 0.40 m/s, where a 2D OpenFOAM interFoam
  // run of this drop gives 0.174 and 0.369 on these points (the issue). About 2 h on two threads.
  solver::Case c = solver::load_case(std::string(PLUNGE_SOURCE_DIR) + "/cases/yettou_drop_half.toml");
  c.axis[0].zones.at(0).spacing = 0.002;
  c.axis[2].zones.at(0).spacing = 0.002;
  c.time.end = 0.0408;
  c.output.snapshot_interval = 0;
  const validation::YettouRun r = validation::run_yettou(c);
  ASSERT_FALSE(std::isnan(r.contact));
  EXPECT_NEAR(r.v_contact, 5.05, 0.005);  // as on 4 mm: 5.0530 in session 10
  const validation::YettouErrors e = validation::compare_yettou(r, 40, "2 mm, to 40 ms");
  EXPECT_EQ(e.points, 10);
  EXPECT_LE(e.rms, 0.19);
  EXPECT_LE(e.worst, 0.40);
  EXPECT_LT(r.worst_outer, 10.0);
}

namespace {

// The asymmetric wedge (beta_L, beta_R) = (20, 40) deg of the paper's section 3.2.1, 4.6842 kg/m,
// 5.5 m/s at contact, free in heave and pitch about its keel, 1 mm cells, a fixed step of 2e-5 s
// to 1.2 ms after contact.
solver::Case asymmetric_free_case(double pitch_inertia, int max_outer, double outer_tolerance) {
  std::ostringstream t;
  t << "[case]\nname = \"asymmetric_free\"\n"
    << "[grid.x]\nlo = -0.3\nhi = 0.3\nstretch_ratio = 1.1\nmax_spacing = 0.01\n"
    << "[[grid.x.zones]]\nlo = -0.04\nhi = 0.04\nspacing = 0.001\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.001\ncells = 1\n"
    << "[grid.z]\nlo = -0.25\nhi = 0.15\nstretch_ratio = 1.1\nmax_spacing = 0.01\n"
    << "[[grid.z.zones]]\nlo = -0.012\nhi = 0.004\nspacing = 0.001\n"
    << "[water]\nlevel = 0.0\n"
    << "[body]\ntype = \"asymmetric_wedge\"\nbeta_left_deg = 20.0\nbeta_right_deg = 40.0\nheight = 0.06\n"
    << "mass = 4.6842\ninertia = [1.0, " << pitch_inertia << ", 1.0]\nposition = [0.0, 0.0, 0.001]\n"
    << "[motion]\nmode = \"free\"\nfree_dofs = [\"heave\", \"pitch\"]\nvelocity = [0.0, 0.0, -5.4982]\n"
    << "[boundary]\nx_lo = \"velocity_inlet\"\nx_hi = \"velocity_inlet\"\nz_lo = \"velocity_inlet\"\n"
    << "z_hi = \"pressure_outlet\"\n"
    << "[time]\nend = 0.0014\ndt = 2e-5\n"
    << "[solver]\nmax_outer = " << max_outer << "\nouter_tolerance = " << outer_tolerance << "\n";
  return solver::parse_case(t.str(), "asymmetric_free_case");
}

struct Motion {
  std::vector<double> theta, a_z;  // pitch [deg] and heave acceleration per step
  double added_pitch_inertia = 0;  // the computed S(pitch, pitch) at the end [kg m^2 per metre]
};

Motion run_motion(const solver::Case& c) {
  solver::Simulation sim(c);
  Motion m;
  std::ostringstream log;
  sim.run("", log, [&](const solver::Simulation& s, const solver::StepStats&) {
    const bodies::RigidBody& b = s.body()->rigid_body();
    m.theta.push_back(bodies::pitch_deg(b.state().attitude));
    m.a_z.push_back(b.state().acceleration.z());
    m.added_pitch_inertia = b.fluid_response()(bodies::pitch, bodies::pitch);
  });
  return m;
}

// max |a - b| over max |b|.
double sup_error(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0, scale = 0;
  for (size_t n = 0; n < b.size(); ++n) {
    diff = std::max(diff, std::abs(a[n] - b[n]));
    scale = std::max(scale, std::abs(b[n]));
  }
  return diff / scale;
}

}  // namespace

TEST(CouplingLong, AsymmetricWedgeLightInPitchMatchesAStronglyCoupledRun) {
  // A free-surface case with rotation: the pitch inertia, 5.75e-5 kg m^2 per metre, is a tenth of
  // the added pitch inertia about the keel that the solver computes at the run's end (checked
  // below, within [1/14, 1/7]; 5.75e-4 in a run at 2.5e-6, session 9), so the pitch passes from
  // heavier to ten times lighter than its added inertia through the impact, with the heave-pitch
  // cross terms of an asymmetric body. (At 2.5e-6, an added-to-own ratio of 230, the same checks
  // gave theta within 0.13% and a_z within 0.85% of the strongly coupled run.)
  // theta(t) and a_z(t) with the case's outer loop (6 iterations, 1e-3) must be within 2% (of
  // their largest values) of the same run with max_outer = 50 and outer_tolerance = 1e-5 at the
  // same dt, the strongly coupled reference (the issue asks 1e-6, which this outer loop does
  // not reach: it stalls near 2e-5 before contact, and the divergence guard then stops the
  // reference run at step 3 as it should, 3 steps above 10 x outer_tolerance).
  const double inertia = 5.75e-5;
  const Motion loose = run_motion(asymmetric_free_case(inertia, 6, 1e-3));
  const Motion strong = run_motion(asymmetric_free_case(inertia, 50, 1e-5));
  ASSERT_EQ(loose.theta.size(), strong.theta.size());
  const double e_theta = sup_error(loose.theta, strong.theta), e_az = sup_error(loose.a_z, strong.a_z);
  std::printf("[ coupling ] asymmetric wedge, pitch inertia %.3g kg m^2 (added %.3g at the end, ratio %.1f): final "
              "theta %.3f deg (strong %.3f), largest a_z %.1f m/s^2; theta error %.2f%%, a_z error %.2f%%\n",
              inertia, strong.added_pitch_inertia, strong.added_pitch_inertia / inertia, loose.theta.back(),
              strong.theta.back(), *std::max_element(strong.a_z.begin(), strong.a_z.end()), 100 * e_theta,
              100 * e_az);
  EXPECT_GT(strong.added_pitch_inertia / inertia, 7.0);
  EXPECT_LT(strong.added_pitch_inertia / inertia, 14.0);
  EXPECT_LT(e_theta, 0.02);
  EXPECT_LT(e_az, 0.02);
}

TEST(CouplingLong, LightWedgeFollowsMomentumTheoryPastFiveTimesItsMass) {
  // The 20-degree free fall of cases/wedge_drop_half.toml at a tenth of its mass (0.46842 kg/m,
  // 0.23421 on the half domain), gravity off, 5.5 m/s at contact: the added mass, which passes
  // the body's mass a few hundred microseconds after contact, reaches 5 times it at a keel depth
  // z5 = tan(beta) sqrt(10 M / (rho pi)) / gamma = 11.1 mm, where the body is down to v0 / 6.
  // The mesh is the CI case's over the same region with its cells scaled by 1/sqrt(10)
  // (0.158 mm): a tenth of the mass reaches each added-mass ratio at 1/sqrt(10) of the depth.
  // Reference: von Karman's momentum theory with the paper's pile-up coefficient at 20 degrees
  // (eq 1a), v(z) = v0 M / (M + rho pi gamma^2 z^2 / (2 tan^2 beta)), gamma = 1.266, v0 the run's
  // velocity when the keel reaches the undisturbed level (the air cushion before it is outside
  // the theory). The bound: within 3% over the whole impact, to z5; no coupling key.
  // That bound is not physics past m_a/M of about 1 (issue 15 blocked on it in session 11):
  // momentum theory's one added mass, with gamma fitted to the slamming peak, under-states the
  // water's inertia, which rules once the added mass exceeds the body's. The run fails it (+16%
  // at the end on these cells) and is printed against the modified Logvinovich model as well.
  solver::Case c = solver::load_case(std::string(PLUNGE_SOURCE_DIR) + "/cases/wedge_drop_half.toml");
  const double h = 0.0005 / std::sqrt(10.0);
  c.axis[0].zones.at(0).spacing = h;
  c.axis[2].zones.at(0).spacing = h;
  c.axis[2].zones.at(0).lo = -0.013;  // the keel reaches z5 = 11.1 mm
  c.body.mass = 0.23421;
  c.fluids.gravity = 0;
  c.motion.velocity = {0, 0, -5.5};
  c.time.end = 0.0062;  // contact at 0.18 ms; z5 is reached 5.4 ms later (theory)
  c.time.dt = 2e-6 / std::sqrt(10.0);
  c.output.snapshot_interval = 0;

  const double beta = 20 * 3.14159265358979323846 / 180, gamma = 1.266, pi = 3.14159265358979323846;
  const double mass = 2 * c.body.mass, rho = c.fluids.water_density;
  const auto added_mass = [&](double z) { return rho * pi * gamma * gamma * z * z / (2 * std::tan(beta) * std::tan(beta)); };
  double v0 = 0, worst = 0, worst_z = 0, last_z = 0, last_v = 0;
  struct Reported {
    double ratio, z, t, v, theory, error;
  };
  std::vector<Reported> reported;
  double reported_ratio = 0.5;
  solver::Simulation sim(c);
  std::ostringstream log;
  sim.run("", log, [&](const solver::Simulation& s, const solver::StepStats&) {
    if (std::isnan(s.contact_time())) return;
    const double v = -s.body()->rigid_body().state().velocity.z();
    const double z = -s.body()->lowest_point_height();
    if (v0 == 0) v0 = v;
    if (z <= 0) return;
    const double theory = v0 * mass / (mass + added_mass(z));
    const double error = (v - theory) / theory;
    if (std::abs(error) > std::abs(worst)) { worst = error; worst_z = z; }
    if (added_mass(z) / mass >= reported_ratio) {
      reported.push_back({added_mass(z) / mass, z, s.time() - s.contact_time(), v, theory, error});
      reported_ratio *= 2;
    }
    last_z = z;
    last_v = v;
  });
  // The second reference, printed beside the first: the modified Logvinovich model's free fall
  // from the same v0 (analysis/logvinovich.hpp), which keeps the water's inertia (the wetted
  // wedge's added mass) apart from the slamming force that gamma was fitted to. Session 11: it
  // lies 15.4% above momentum theory at m_a/M = 5, and this run within 3.5% of it at every ratio it printed
  // (docs/validation.md, "Not yet validated").
  const std::vector<analysis::LogvinovichSample> mlm =
      analysis::logvinovich_free_fall(beta, mass, v0, rho, 1.05 * last_z, 40000);
  for (const Reported& r : reported) {
    const double v_mlm = analysis::velocity_at_depth(mlm, r.z);
    std::printf("[ light wedge ] m_a/M %.2f at z = %.2f mm, t = %.3f ms after contact: v %.4f m/s, momentum theory %.4f "
                "(%+.2f%%), modified Logvinovich %.4f (%+.2f%%)\n",
                r.ratio, 1e3 * r.z, 1e3 * r.t, r.v, r.theory, 100 * r.error, v_mlm, 100 * (r.v - v_mlm) / v_mlm);
  }
  const double v_mlm_end = analysis::velocity_at_depth(mlm, last_z);
  std::printf("[ light wedge ] %d x %d cells, %ld steps; v0 %.4f m/s; at the end z = %.2f mm (m_a/M = %.2f), v = %.4f m/s "
              "(modified Logvinovich %.4f, %+.2f%%); largest difference from momentum theory %+.2f%% at z = %.2f mm\n",
              sim.grid().cells(0), sim.grid().cells(2), sim.step(), v0, 1e3 * last_z, added_mass(last_z) / mass, last_v,
              v_mlm_end, 100 * (last_v - v_mlm_end) / v_mlm_end, 100 * worst, 1e3 * worst_z);
  EXPECT_NEAR(v0, 5.5, 0.02);
  EXPECT_GE(added_mass(last_z) / mass, 5.0);
  EXPECT_LT(std::abs(worst), 0.03);
}
