// The 6-DOF integrator (bodies/rigid_body.hpp) against closed-form motions: the parabola of a
// constant force, the invariants of torque-free rotation (Euler) to second order, the harmonic oscillator, and
// exact prescribed motion; the DOF mask, the inertia checks, the half model and the added-mass
// stabilised coupling.
#include "bodies/geometry.hpp"
#include "bodies/rigid_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace plunge::bodies;

namespace {

constexpr double pi = 3.14159265358979323846;

RigidBodySettings free_body(double mass, const Eigen::Vector3d& inertia) {
  RigidBodySettings s;
  s.mass = mass;
  s.inertia = inertia;
  s.gravity.setZero();
  return s;
}

// One step as the SIMPLE loop drives it: predict, then `corrections` corrections with the loads
// evaluated at the current trial state, then commit.
using Loads = std::function<void(const RigidBodyState&, Eigen::Vector3d&, Eigen::Vector3d&)>;
void step(RigidBody& body, double dt, int corrections, const Loads& loads) {
  body.predict(dt);
  for (int c = 0; c < corrections; ++c) {
    Eigen::Vector3d f, m;
    loads(body.trial(), f, m);
    body.correct(f, m, dt);
  }
  body.commit();
}

}  // namespace

TEST(RigidBody, ConstantForceGivesTheParabola) {
  RigidBodySettings s = free_body(2.5, {1, 1, 1});
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  RigidBodyState init;
  init.position = Eigen::Vector3d(1, -2, 3);
  init.velocity = Eigen::Vector3d(0.5, -0.25, 4);
  const Eigen::Vector3d force(3, -1.5, 20);
  RigidBody body(s, init);
  body.set_loads(force, Eigen::Vector3d::Zero());
  const Eigen::Vector3d accel = force / s.mass + s.gravity;
  const double dt = 0.01;
  double worst = 0;
  for (int n = 1; n <= 200; ++n) {
    step(body, dt, 2, [&](const RigidBodyState&, Eigen::Vector3d& f, Eigen::Vector3d& m) {
      f = force;
      m.setZero();
    });
    const double t = body.state().time;
    const Eigen::Vector3d exact = init.position + init.velocity * t + 0.5 * accel * t * t;
    worst = std::max(worst, (body.state().position - exact).norm() / (exact - init.position).norm());
    EXPECT_NEAR(body.state().velocity.z(), init.velocity.z() + accel.z() * t, 1e-12);
  }
  std::printf("constant force, 200 steps: largest relative position error %.2e\n", worst);
  // BDF2 velocities and the trapezoidal position integrate a constant acceleration exactly: only round-off is left
  // (200 steps of additions at |x| ~ 10, about 1e-14 relative).
  EXPECT_LT(worst, 1e-10);
}

TEST(RigidBody, TorqueFreeRotationKeepsInvariantsToSecondOrder) {
  const Eigen::Vector3d inertia(1, 2, 3);
  RigidBodySettings s = free_body(1, inertia);
  RigidBodyState init;
  // Mostly about the intermediate axis, so the body tumbles (the unstable Euler case): a hard
  // test of the invariants. 10 s at |w| dt = 0.01 and 0.005.
  init.angular_velocity = Eigen::Vector3d(0.3, 1.0, 0.4).normalized();
  init.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()));
  auto energy = [&](const RigidBodyState& st) { return 0.5 * st.angular_velocity.dot(inertia.cwiseProduct(st.angular_velocity)); };
  auto momentum = [&](const RigidBodyState& st) { return Eigen::Vector3d(st.attitude * inertia.cwiseProduct(st.angular_velocity)); };
  double drift[2][3];
  for (int level = 0; level < 2; ++level) {
    const double dt = 0.01 / (1 << level);
    RigidBody body(s, init);
    const double e0 = energy(body.state());
    const Eigen::Vector3d l0 = momentum(body.state());
    double worst_e = 0, worst_l = 0, worst_dir = 0;
    for (int n = 0; n < (1000 << level); ++n) {
      step(body, dt, 1, [](const RigidBodyState&, Eigen::Vector3d& f, Eigen::Vector3d& m) {
        f.setZero();
        m.setZero();
      });
      worst_e = std::max(worst_e, std::abs(energy(body.state()) / e0 - 1));
      worst_l = std::max(worst_l, std::abs(momentum(body.state()).norm() / l0.norm() - 1));
      worst_dir = std::max(worst_dir, (momentum(body.state()) - l0).norm() / l0.norm());
    }
    drift[level][0] = worst_e;
    drift[level][1] = worst_l;
    drift[level][2] = worst_dir;
    std::printf("torque-free, 10 s at |w| dt = %g: energy drift %.2e, |L| drift %.2e, inertial L vector drift %.2e\n",
                dt, worst_e, worst_l, worst_dir);
  }
  // BDF2 (the flow's derivative, kept for the coupling) does not conserve the quadratic
  // invariants as the implicit midpoint rule would: it damps the tumbling at O(dt^2) over a fixed
  // time. At |w| dt = 0.01 the drifts are a few 1e-5 (measured 3.7e-5, 1.7e-5 and 3.7e-5), and each
  // must fall at least 3.5-fold when dt halves.
  for (int q = 0; q < 3; ++q) {
    EXPECT_LT(drift[0][q], 1e-4) << "invariant " << q;
    EXPECT_GT(drift[0][q] / drift[1][q], 3.5) << "invariant " << q;
  }
}

TEST(RigidBody, MaskHoldsLockedCoordinatesExactly) {
  RigidBodySettings s = free_body(3, {1, 2, 3});
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  s.free_dofs = DofMask::from_names({"heave"});
  const RigidBodyState init = initial_state(s, {1, 2, 3}, 6.0, {0, 0, -1}, 0.0);
  RigidBody body(s, init);
  const Eigen::Vector3d f(30, -20, 50), m(3, -4, 5);
  body.set_loads(f, m);
  for (int n = 0; n < 100; ++n)
    step(body, 1e-3, 2, [&](const RigidBodyState&, Eigen::Vector3d& ff, Eigen::Vector3d& mm) {
      ff = f;
      mm = m;
    });
  const RigidBodyState& st = body.state();
  // Bit for bit: a locked coordinate is never touched by arithmetic that could round.
  EXPECT_EQ(st.position.x(), init.position.x());
  EXPECT_EQ(st.position.y(), init.position.y());
  EXPECT_EQ(st.velocity.x(), 0.0);
  EXPECT_EQ(st.velocity.y(), 0.0);
  EXPECT_EQ(st.attitude.w(), init.attitude.w());
  EXPECT_EQ(st.attitude.x(), init.attitude.x());
  EXPECT_EQ(st.attitude.y(), init.attitude.y());
  EXPECT_EQ(st.attitude.z(), init.attitude.z());
  EXPECT_EQ(st.angular_velocity.norm(), 0.0);
  // The free coordinate follows the parabola of F_z / M + g.
  const double t = st.time, az = f.z() / s.mass + s.gravity.z();
  EXPECT_NEAR(st.position.z(), init.position.z() - t + 0.5 * az * t * t, 1e-12);
}

TEST(RigidBody, SecondOrderInTime) {
  // Heave on a spring F = -k z and pitch on a torsional spring, both at w = 5 rad/s: the error
  // at t = 1 against the cosine must fall 4x per halving of dt (ratio within [3.7, 4.3] at
  // w dt <= 0.1, where the next term of the error is a few per cent), with one correction per
  // step (a predictor-corrector, as with one SIMPLE iteration) and with the corrections iterated
  // to convergence. w t = 5 is not a turning point of the cosine: there (a whole period) the
  // O(dt^2) phase error would only show at O(dt^4).
  const double w = 5, z0 = 0.1, theta0 = 5.0;
  for (int corrections : {1, 20}) {
    double err_z[3], err_theta[3];
    for (int level = 0; level < 3; ++level) {
      const int steps = 50 << level;
      const double dt = 1.0 / steps;
      RigidBodySettings sz = free_body(1, {1, 1, 1});
      sz.free_dofs = DofMask::from_names({"heave"});
      RigidBodyState iz;
      iz.position.z() = z0;
      RigidBody heave(sz, iz);
      const double k = w * w * sz.mass;
      heave.set_loads({0, 0, -k * z0}, Eigen::Vector3d::Zero());

      RigidBodySettings sp = free_body(1, {1, 2, 1});
      sp.free_dofs = DofMask::from_names({"pitch"});
      RigidBody pitch_body(sp, initial_state(sp, {0, 0, 0}, theta0, {0, 0, 0}, 0));
      const double kt = w * w * sp.inertia.y();
      // Nose-up theta = -(angle about y), so the restoring moment about +y is +k theta.
      auto torsion = [&](const RigidBodyState& st, Eigen::Vector3d& f, Eigen::Vector3d& m) {
        f.setZero();
        m = Eigen::Vector3d(0, kt * pitch_deg(st.attitude) * pi / 180, 0);
      };
      pitch_body.set_loads(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, kt * theta0 * pi / 180, 0));
      for (int n = 0; n < steps; ++n) {
        step(heave, dt, corrections, [&](const RigidBodyState& st, Eigen::Vector3d& f, Eigen::Vector3d& m) {
          f = Eigen::Vector3d(0, 0, -k * st.position.z());
          m.setZero();
        });
        step(pitch_body, dt, corrections, torsion);
      }
      err_z[level] = std::abs(heave.state().position.z() - z0 * std::cos(w * 1.0));
      err_theta[level] = std::abs(pitch_deg(pitch_body.state().attitude) - theta0 * std::cos(w * 1.0));
    }
    for (int level = 0; level < 2; ++level) {
      const double rz = err_z[level] / err_z[level + 1], rt = err_theta[level] / err_theta[level + 1];
      std::printf("corrections %d, dt 1/%d -> 1/%d: heave error ratio %.3f, pitch error ratio %.3f\n",
                  corrections, 50 << level, 100 << level, rz, rt);
      EXPECT_GT(rz, 3.7);
      EXPECT_LT(rz, 4.3);
      EXPECT_GT(rt, 3.7);
      EXPECT_LT(rt, 4.3);
    }
  }
}

TEST(RigidBody, InertiaTriangleInequality) {
  // Table 1 of the paper: Ixx, Iyy, Izz = 1.21, 4.58, 0.46 kg m^2, and Ixx + Izz < Iyy.
  RigidBodySettings s = free_body(25.39, {1.21, 4.58, 0.46});
  try {
    RigidBody body(s, RigidBodyState{});
    FAIL() << "an inertia that violates the triangle inequality was accepted with roll and yaw free";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle inequality"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Ixx + Izz >= Iyy"), std::string::npos) << e.what();
  }
  // The helicopter's three DOFs (surge, heave, pitch): only Iyy enters, a warning.
  s.free_dofs = DofMask::from_names({"surge", "heave", "pitch"});
  RigidBody helicopter(s, RigidBodyState{});
  ASSERT_EQ(helicopter.warnings().size(), 1u);
  EXPECT_NE(helicopter.warnings()[0].find("triangle inequality"), std::string::npos);
  // A physical inertia gives no warning; a free axis with no inertia is an error.
  RigidBody fine(free_body(1, {1, 2, 3}), RigidBodyState{});
  EXPECT_TRUE(fine.warnings().empty());
  RigidBodySettings flat = free_body(1, {1, 0, 1});
  EXPECT_THROW(RigidBody(flat, RigidBodyState{}), std::invalid_argument);
  EXPECT_THROW(RigidBody(free_body(0, {1, 1, 1}), RigidBodyState{}), std::invalid_argument);
  EXPECT_THROW(DofMask::from_names({"heave", "plunge"}), std::invalid_argument);
}

TEST(RigidBody, PrescribedMotionIsExact) {
  RigidBodySettings s = free_body(25.39, {1.21, 4.58, 0.46});
  s.mode = MotionMode::prescribed;
  s.centre_of_mass = Eigen::Vector3d(0.2, 0, -0.1);
  const Eigen::Vector3d v(-5, 0, -0.5);
  const double rate = 0.3, theta0 = 6;  // rad/s nose-up, deg
  RigidBody body(s, initial_state(s, {1, 0, 2}, theta0, v, rate));
  const RigidBodyState init = body.state();
  for (int n = 0; n < 1000; ++n) {
    body.predict(5e-4);
    body.correct({1e4, 0, 3e4}, {0, -500, 0}, 5e-4);  // loads are recorded, not obeyed
    body.commit();
  }
  const RigidBodyState& st = body.state();
  const double t = st.time;
  EXPECT_NEAR(t, 0.5, 1e-14);
  // Sums of 1000 equal steps: round-off only.
  EXPECT_LT((st.position - (init.position + v * t)).norm(), 1e-12);
  EXPECT_NEAR(pitch_deg(st.attitude), theta0 + rate * t * 180 / pi, 1e-9);
  EXPECT_EQ(st.velocity, v);
  EXPECT_DOUBLE_EQ(st.force.z(), 3e4);
  EXPECT_TRUE(body.warnings().size() == 1u);  // Table 1's inertia, unused here
}

TEST(RigidBody, PitchIsPositiveNoseUpAndMatchesTheGeometry) {
  const Eigen::Quaterniond q = pitch_attitude(10);
  EXPECT_GT((q * Eigen::Vector3d::UnitX()).z(), 0);   // the nose rises
  EXPECT_LT((q * -Eigen::Vector3d::UnitX()).z(), 0);  // the tail touches first
  EXPECT_NEAR(pitch_deg(q), 10, 1e-12);
  // The geometry's placement of a pitched body is the same rotation.
  const RigidTransform t = RigidTransform::pitched(10);
  const Eigen::Matrix3d r = q.toRotationMatrix();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(t.rotation[a][b], r(a, b), 1e-15);
  // A nose-down moment (+y) on a pitch-free body lowers the pitch angle.
  RigidBodySettings s = free_body(1, {1, 1, 1});
  s.free_dofs = DofMask::from_names({"pitch"});
  RigidBody body(s, initial_state(s, {0, 0, 0}, 5, {0, 0, 0}, 0));
  body.set_loads(Eigen::Vector3d::Zero(), {0, 2, 0});
  body.predict(0.01);
  body.commit();
  EXPECT_LT(pitch_deg(body.state().attitude), 5);
}

TEST(RigidBody, GridPoseFollowsTheBody) {
  RigidBodySettings s = free_body(2, {1, 2, 3});
  s.centre_of_mass = Eigen::Vector3d(0.3, 0, -0.2);
  s.free_dofs = DofMask::from_names({"surge", "heave", "pitch"});
  RigidBody body(s, initial_state(s, {1, 0, 2}, 6, {5, 0, -0.5}, 0.4));
  body.set_loads({-3, 0, 40}, {0, 1.5, 0});
  // A body point's grid coordinates at t = 0 (grid = inertial then), and the same point later.
  const Eigen::Vector3d b(0.7, 0.1, -0.3);
  auto inertial = [&](const RigidBodyState& st) { return Eigen::Vector3d(body.origin_position(st) + st.attitude * b); };
  const Eigen::Vector3d grid_coords = inertial(body.state());
  for (int n = 0; n < 50; ++n) {
    body.predict(1e-3);
    body.commit();
  }
  const FramePose p = body.grid_pose(body.state());
  EXPECT_LT((p.position + p.rotation * grid_coords - inertial(body.state())).norm(), 1e-13);
}

TEST(RigidBody, AddedMassStabilisesALightBody) {
  // A heave-only body of 1 kg in a fluid whose pressure answers the body's acceleration with an
  // added mass of 10 kg: F1 = -m_true a, a = (v1 - v0) / dt on the first (backward Euler) step.
  // The coupled fixed point: a = M g / (M + m_true). The plain update multiplies the error by
  // -m_true / M = -10 per iteration; the stabilised one by (m_a - m_true) / (M + m_a).
  const double m_true = 10, dt = 1e-3;
  auto run = [&](double added, int iterations) {
    RigidBodySettings s = free_body(1, {1, 1, 1});
    s.gravity = Eigen::Vector3d(0, 0, -9.81);
    s.free_dofs = DofMask::from_names({"heave"});
    s.added_mass[heave] = added;
    RigidBody body(s, RigidBodyState{});
    body.predict(dt);
    for (int it = 0; it < iterations; ++it) {
      const double a = (body.trial().velocity.z() - body.state().velocity.z()) / dt;
      body.correct({0, 0, -m_true * a}, Eigen::Vector3d::Zero(), dt);
    }
    return (body.trial().velocity.z() - body.state().velocity.z()) / dt;
  };
  const double exact = -9.81 / (1 + m_true);
  const double start = std::abs(-9.81 - exact);  // the predictor's error
  EXPECT_GT(std::abs(run(0, 4) - exact), 1e3 * start);              // 10^4: diverges
  EXPECT_LT(std::abs(run(2 * m_true, 40) - exact), 1e-10 * start);  // (10/21)^40 ~ 1e-13
  EXPECT_LT(std::abs(run(m_true, 1) - exact), 1e-12 * start);       // factor 0: one iteration
}

TEST(RigidBody, LightBodyAcceleratesSteadilyWithTheFluidsDerivative) {
  // A heave-only body of 1 kg under a constant net force, in a fluid of added mass 100 kg whose
  // end-of-step pressure answers the body's BDF2 acceleration (as the flow solver's does):
  // F_n = B - m_a (c0 v_n + c1 v_{n-1} + c2 v_{n-2}) / dt. Body and fluid then share one
  // derivative, and the exact constant acceleration (B + M g) / (M + m_a) comes out at every
  // step, from the first. With the trapezoidal rule for the body the same coupled system has a
  // root near -1 (-0.99 at this ratio): the acceleration would alternate between about twice the
  // answer and zero for hundreds of steps.
  const double mass = 1, m_added = 100, buoyancy = 2 * 9.81, dt = 1e-3;
  RigidBodySettings s = free_body(mass, {1, 1, 1});
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  s.free_dofs = DofMask::from_names({"heave"});
  RigidBody body(s, RigidBodyState{});
  Eigen::Matrix<double, 6, 6> k = Eigen::Matrix<double, 6, 6>::Zero();
  k(heave, heave) = m_added;
  body.set_fluid_response(k);
  body.set_loads({0, 0, buoyancy}, Eigen::Vector3d::Zero());  // at rest: hydrostatic only
  const double exact = (buoyancy - mass * 9.81) / (mass + m_added);
  double v_m1 = 0, worst = 0;
  for (int n = 1; n <= 20; ++n) {
    const double c0 = n == 1 ? 1.0 : 1.5, c1 = n == 1 ? -1.0 : -2.0, c2 = n == 1 ? 0.0 : 0.5;
    const double v0 = body.state().velocity.z();
    body.predict(dt);
    for (int it = 0; it < 3; ++it) {
      const double a = (c0 * body.trial().velocity.z() + c1 * v0 + c2 * v_m1) / dt;
      body.correct({0, 0, buoyancy - m_added * a}, Eigen::Vector3d::Zero(), dt);
    }
    const double a = (c0 * body.trial().velocity.z() + c1 * v0 + c2 * v_m1) / dt;
    worst = std::max(worst, std::abs(a / exact - 1));
    v_m1 = v0;
    body.commit();
  }
  std::printf("added mass 100 M, 20 steps: largest relative error of the acceleration %.2e\n", worst);
  EXPECT_LT(worst, 1e-10);  // exact up to round-off
  EXPECT_NEAR(body.state().velocity.z(), exact * 20 * dt, 1e-12);
}

TEST(RigidBody, HalfModelTakesHalfTheMassAndInertia) {
  RigidBodySettings full = free_body(25.39, {1.21, 4.58, 0.46});
  full.free_dofs = DofMask::from_names({"surge", "heave", "pitch"});
  full.added_mass = {0, 0, 8, 0, 2, 0};
  const RigidBodySettings half = half_model(full);
  EXPECT_DOUBLE_EQ(half.mass, 12.695);
  EXPECT_DOUBLE_EQ(half.inertia.y(), 2.29);
  EXPECT_DOUBLE_EQ(half.added_mass[heave], 4);
  full.free_dofs = DofMask::all();
  EXPECT_THROW(half_model(full), std::invalid_argument);
  full.free_dofs = DofMask::from_names({"heave"});
  full.centre_of_mass.y() = 0.1;
  EXPECT_THROW(half_model(full), std::invalid_argument);
}

TEST(RigidBody, FluidResponseCouplesSurgeHeavePitchAtRatio100) {
  // A body of 1 kg and 0.01 kg m^2 free in surge, heave and pitch, in a fluid whose end-of-step
  // loads answer the accelerations a = (dv/dt, dw/dt) (backward Euler on this first step) through
  // a full added-mass matrix K (ratios 60, 100 and 45 to the body's own, with surge-heave,
  // surge-pitch and heave-pitch cross terms): (F1, M1) = -K a. The coupled fixed point solves
  // (M_rigid + K) a = M g. The plain update multiplies the error by about -K / M per iteration
  // and diverges; with the response given (set_fluid_response), the error factor of the linear
  // response is zero: one correction.
  const double dt = 1e-3;
  Eigen::Matrix<double, 6, 6> k = Eigen::Matrix<double, 6, 6>::Zero();
  k(surge, surge) = 60;
  k(heave, heave) = 100;
  k(pitch, pitch) = 0.45;
  k(surge, heave) = k(heave, surge) = 20;
  k(surge, pitch) = k(pitch, surge) = 1.5;
  k(heave, pitch) = k(pitch, heave) = -2.0;
  RigidBodySettings s = free_body(1, {0.01, 0.01, 0.01});
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  s.free_dofs = DofMask::from_names({"surge", "heave", "pitch"});
  auto run = [&](bool coupled, int iterations) {
    RigidBody body(s, RigidBodyState{});
    if (coupled) body.set_fluid_response(k);
    body.predict(dt);
    for (int it = 0; it < iterations; ++it) {
      Eigen::Matrix<double, 6, 1> a;
      a << (body.trial().velocity - body.state().velocity) / dt,
          (body.trial().angular_velocity - body.state().angular_velocity) / dt;
      const Eigen::Matrix<double, 6, 1> load = -k * a;
      body.correct(load.head<3>(), load.tail<3>(), dt);
    }
    Eigen::Vector3d out((body.trial().velocity.x() - body.state().velocity.x()) / dt,
                        (body.trial().velocity.z() - body.state().velocity.z()) / dt,
                        (body.trial().angular_velocity.y() - body.state().angular_velocity.y()) / dt);
    return out;
  };
  // The exact answer on the free DOFs (surge, heave, pitch).
  const int f[3] = {surge, heave, pitch};
  Eigen::Matrix3d a;
  const double rigid[6] = {1, 1, 1, 0.01, 0.01, 0.01};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a(r, c) = k(f[r], f[c]) + (r == c ? rigid[f[r]] : 0.0);
  const Eigen::Vector3d exact = a.partialPivLu().solve(Eigen::Vector3d(0, -9.81, 0));
  const double start = (Eigen::Vector3d(0, -9.81, 0) - exact).norm();  // the predictor's error
  EXPECT_GT((run(false, 4) - exact).norm(), 1e3 * start);              // diverges
  EXPECT_LT((run(true, 1) - exact).norm(), 1e-10 * start);             // one correction
  EXPECT_LT((run(true, 5) - exact).norm(), 1e-10 * start);             // and stays there
  // A zero response is the plain update, bit for bit; an added_mass override wins over it.
  RigidBody plain(s, RigidBodyState{}), zero(s, RigidBodyState{});
  zero.set_fluid_response(Eigen::Matrix<double, 6, 6>::Zero());
  plain.predict(dt);
  zero.predict(dt);
  plain.correct({1, 0, -3}, {0, 0.2, 0}, dt);
  zero.correct({1, 0, -3}, {0, 0.2, 0}, dt);
  EXPECT_EQ(plain.trial().velocity, zero.trial().velocity);
  EXPECT_EQ(plain.trial().angular_velocity, zero.trial().angular_velocity);
}
