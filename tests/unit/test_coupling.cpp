// The body-fluid coupling against potential-flow starts (docs/bodies.md, section 5): a body released
// from rest in still water, much lighter than the water it displaces, has at its first instant the
// acceleration of (M_rigid + M_added) a = buoyancy + weight, with the closed-form added masses of
// the circle and the ellipse. These reach added-to-own mass ratios of 100 to 200 in the first step,
// where a partitioned coupling without the fluid's added-mass matrix diverges, and need no case key.
#include "bodies/rigid_body.hpp"
#include "solver/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using namespace plunge;

namespace {

constexpr double pi = 3.14159265358979323846;

// A 2D body centred 8 semi-major axes `a` below the still-water level, in a domain 24 a wide and
// 24 a tall (16 a of water below the level): cells of a / 20 over the body (b / 10 for the
// ellipse's minor axis), growing by 1.1 to a / 2 towards the walls. The free surface (phi = 0 at
// impact) lowers the circle's added mass by R^2 / (2 h^2) = 0.8% at h = 8 R, the floor 12 R
// below raises it by about 0.3%: the reference is the unbounded fluid's.
solver::Case submerged_case(const std::string& body_toml, double a, const std::string& free_dofs) {
  const double h = a / 20, zone = 1.2 * a, depth = 8 * a;
  std::ostringstream t;
  t << "[case]\nname = \"submerged\"\n"
    << "[grid.x]\nlo = " << -12 * a << "\nhi = " << 12 * a << "\nstretch_ratio = 1.1\nmax_spacing = " << a / 2
    << "\n[[grid.x.zones]]\nlo = " << -zone << "\nhi = " << zone << "\nspacing = " << h << "\n"
    << "[grid.y]\nlo = 0.0\nhi = " << h << "\ncells = 1\n"
    << "[grid.z]\nlo = " << -20 * a << "\nhi = " << 4 * a << "\nstretch_ratio = 1.1\nmax_spacing = " << a / 2
    << "\n[[grid.z.zones]]\nlo = " << -depth - zone << "\nhi = " << -depth + zone << "\nspacing = " << h << "\n"
    << "[water]\nlevel = 0.0\n"
    << "[body]\n" << body_toml << "\nposition = [0.0, 0.0, " << -depth << "]\n"
    << "[motion]\nmode = \"free\"\nfree_dofs = " << free_dofs << "\n"
    << "[boundary]\nz_lo = \"wall_free_slip\"\n"
    << "[time]\nend = 0.005\ndt = 0.001\n"
    << "[solver]\nmax_outer = 10\n";
  return solver::parse_case(t.str(), "submerged_case");
}

struct Start {
  std::vector<Eigen::Vector3d> velocity, angular_velocity;  // after each step
  std::vector<double> outer_residual, body_residual;
  double outer_tolerance = 0;
  int response_solves = 0;
};

Start run_start(const solver::Case& c) {
  solver::Simulation sim(c);
  Start r;
  r.outer_tolerance = c.solver.outer_tolerance;
  std::ostringstream log;
  sim.run("", log, [&](const solver::Simulation& s, const solver::StepStats& st) {
    const auto& state = s.body()->rigid_body().state();
    r.velocity.push_back(state.velocity);
    r.angular_velocity.push_back(state.angular_velocity);
    r.outer_residual.push_back(st.outer_residual);
    r.body_residual.push_back(st.body_residual);
    r.response_solves += st.response_solves;
  });
  return r;
}

void expect_converged(const Start& r, const std::string& label) {
  for (size_t n = 0; n < r.outer_residual.size(); ++n) {
    EXPECT_LT(r.outer_residual[n], r.outer_tolerance) << label << ", step " << n + 1;
    EXPECT_LT(r.body_residual[n], r.outer_tolerance) << label << ", step " << n + 1;
  }
}

}  // namespace

TEST(Coupling, SubmergedCylinderStartsAtPotentialFlowAcceleration) {
  // A circular cylinder of radius R and density s rho released from rest: added mass rho pi R^2,
  // so a = g (1 - s) / (1 + s) upwards (buoyancy rho g pi R^2 against the weight s rho g pi R^2).
  // The tolerance: the mean acceleration over the first 5 steps within 3% (of g(1-s)/(1+s),
  // or of g where that is 0): the cut cells' volume and surface at R / h = 20 and the bounded
  // domain account for about 1%. No coupling key is set; every step's outer loop converges.
  const double radius = 0.1;
  for (double s : {1.0, 0.1, 0.01}) {
    solver::Case c = submerged_case("type = \"cylinder\"\nradius = " + std::to_string(radius) + "\nmass = 1.0",
                                    radius, "[\"heave\"]");
    c.body.mass = s * c.fluids.water_density * pi * radius * radius;
    const Start r = run_start(c);
    ASSERT_EQ(r.velocity.size(), 5u);
    const double mean = r.velocity.back().z() / 0.005;
    const double exact = c.fluids.gravity * (1 - s) / (1 + s);
    const double scale = s == 1.0 ? c.fluids.gravity : exact;
    std::printf("[ coupling ] cylinder, s = %g (added / own mass %g): mean a_z over 5 steps %.4f m/s^2, "
                "potential flow %.4f, error %.2f%% of %.3f; %d response solves\n",
                s, 1 / s, mean, exact, 100 * (mean - exact) / scale, scale, r.response_solves);
    EXPECT_NEAR(mean, exact, 0.03 * scale) << "s = " << s;
    expect_converged(r, "s = " + std::to_string(s));
  }
}

TEST(Coupling, SubmergedEllipseStartsAtThe3x3AddedMassSolve) {
  // An elliptic cylinder a = 2 b, density 0.01 rho, its centre of mass a / 4 ahead of the centroid
  // along the major axis, free in surge, heave and pitch, released from rest with the major axis
  // at 0 and 30 degrees. Potential flow about the centroid, body axes (x along the major axis):
  // m11 = rho pi b^2, m33 = rho pi a^2, m55 = rho pi (a^2 - b^2)^2 / 8; about the centre of mass
  // (d = a / 4 ahead) the centroid's normal velocity is w_z + d w_y, which adds m33 d to the
  // heave-pitch term and m33 d^2 to the pitch term. Buoyancy acts at the centroid, the weight at
  // the centre of mass. The first step's accelerations must be within 5% of
  // (M_rigid + M_added) a = F (the tolerance; ratios 200 in heave, 50 in surge, 45 in pitch).
  const double a = 0.1, b = 0.05, d = a / 4, s = 0.01;
  for (double angle : {0.0, 30.0}) {
    std::ostringstream body;
    body << "type = \"elliptic_cylinder\"\nsemi_axes = [" << a << ", " << b << "]\nmass = 1.0\n"
         << "centre_of_mass = [" << d << ", 0.0, 0.0]\npitch_deg = " << angle;
    solver::Case c = submerged_case(body.str(), a, "[\"surge\", \"heave\", \"pitch\"]");
    const double rho = c.fluids.water_density, g = c.fluids.gravity;
    const double mass = s * rho * pi * a * b, inertia = mass * (a * a + b * b) / 4;
    c.body.mass = mass;
    c.body.inertia = {inertia, inertia, inertia};
    const Start r = run_start(c);
    ASSERT_EQ(r.velocity.size(), 5u);

    // The reference, in the integrator's unknowns (inertial dv/dt, body-axis dw/dt).
    const double m11 = rho * pi * b * b, m33 = rho * pi * a * a, m55 = rho * pi * std::pow(a * a - b * b, 2) / 8;
    Eigen::Matrix3d body_added;  // (body u_x, body u_z, w_y)
    body_added << m11, 0, 0, 0, m33, m33 * d, 0, m33 * d, m55 + m33 * d * d;
    const double th = angle * pi / 180;  // nose-up: the body x axis is (cos, 0, sin) inertial
    Eigen::Matrix3d t;                   // (inertial v_x, v_z, w_y) -> (body u_x, u_z, w_y)
    t << std::cos(th), std::sin(th), 0, -std::sin(th), std::cos(th), 0, 0, 0, 1;
    const Eigen::Matrix3d added = t.transpose() * body_added * t;
    const Eigen::Matrix3d total = added + Eigen::Vector3d(mass, mass, inertia).asDiagonal().toDenseMatrix();
    const double buoyancy = rho * g * pi * a * b;
    // The moment of the buoyancy about the centre of mass, about body y (positive nose-down):
    // the centroid lies d behind it along the major axis.
    const Eigen::Vector3d load(0, buoyancy - mass * g, d * std::cos(th) * buoyancy);
    const Eigen::Vector3d exact = total.partialPivLu().solve(load);
    const Eigen::Vector3d got(r.velocity[0].x() / 0.001, r.velocity[0].z() / 0.001, r.angular_velocity[0].y() / 0.001);
    std::printf("[ coupling ] ellipse at %g deg: first step (a_x, a_z, dw_y/dt) = (%.4f, %.4f, %.3f), "
                "3 x 3 solve (%.4f, %.4f, %.3f); %d response solves\n",
                angle, got[0], got[1], got[2], exact[0], exact[1], exact[2], r.response_solves);
    const double scale_a = std::hypot(exact[0], exact[1]);
    EXPECT_NEAR(got[0], exact[0], 0.05 * scale_a) << angle << " deg";
    EXPECT_NEAR(got[1], exact[1], 0.05 * scale_a) << angle << " deg";
    EXPECT_NEAR(got[2], exact[2], 0.05 * std::abs(exact[2])) << angle << " deg";
    expect_converged(r, std::to_string(angle) + " deg");
  }
}
