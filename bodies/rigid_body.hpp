// Rigid-body motion of the body (docs/architecture.md section 5), on the host, serial, with Eigen.
//
//   translation of the centre of mass, inertial frame:   M dv/dt = F + M g                  eq (11)
//   rotation, body frame (principal axes, L diagonal):    L dw/dt + w x L w = M_b            eq (12)
//   attitude: a unit quaternion q (body -> inertial), dq/dt = q (0, w) / 2.
//
// Scheme (second order in time, one step t -> t + dt):
//   translation: the trapezoidal rule, v1 = v0 + dt (a0 + a1) / 2, x1 = x0 + dt (v0 + v1) / 2 with
//     a = (F + M g) / M at each end; exact for a constant force (the parabola).
//   rotation: the implicit midpoint rule on eq (12) written for the body-frame angular momentum
//     P = L w, P1 = P0 + dt (P_m x w_m + (M0 + M1) / 2) with P_m = (P0 + P1) / 2, w_m = L^-1 P_m,
//     solved by fixed-point iteration; then q1 = q0 exp(dt w_m / 2). The midpoint rule keeps the
//     quadratic invariants of torque-free motion, |P| and the energy P . L^-1 P / 2, exactly (up
//     to the iteration's tolerance); the exact exponential keeps q a unit quaternion.
//   The end-of-step loads F1, M1 come from the flow solver, which needs the end-of-step motion to
//   compute them: the SIMPLE outer loop calls predict(dt) (F1 = F0), then correct(F1, M1, dt) with
//   each new estimate (every call restarts from the committed state at t), then commit().
//
// Added-mass stabilisation: a body lighter than the fluid it accelerates makes this fixed-point
// iteration diverge (the force answers the acceleration with -m_true a, and the plain update
// multiplies the error by about -m_true / M each outer iteration). With an added mass m_a the
// update solves (M + m_a) dv/dt = F + m_a dv/dt|previous iterate, which has the same fixed point
// and multiplies the error by (m_a - k m_true) / (M + m_a) instead, k in [1/2, 1] depending on how
// the fluid's pressure answers the step's acceleration (1/2 when it answers (v1 - v0) / dt, since
// the trapezoidal rule weighs F1 by 1/2): m_a near the physical added mass converges for any M.
// Here dv/dt is the step's mean acceleration (v1 - v0) / dt, per translational axis (inertial),
// and likewise (w1 - w0) / dt with added moments of inertia per body axis.
//
// Conventions: x forward, y spanwise, z up, gravity along -z (docs/architecture.md section 3). The pitch
// angle theta is positive nose-up, which is a NEGATIVE rotation about +y in this right-handed
// frame: theta = -(rotation angle about y), pitch rate dtheta/dt = -w_y. For a general attitude,
// theta = asin(z component of the body x axis), the nose's elevation.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace plunge::bodies {

enum class MotionMode { fixed, prescribed, free };

// Degrees of freedom: translations along the inertial axes, rotations about the body axes.
enum Dof : int { surge = 0, sway = 1, heave = 2, roll = 3, pitch = 4, yaw = 5 };

struct DofMask {
  std::array<bool, 6> free{};  // indexed by Dof
  bool operator[](int d) const { return free[d]; }
  static DofMask all();
  static DofMask none();
  // From the names "surge", "sway", "heave", "roll", "pitch", "yaw"; throws std::invalid_argument
  // naming `where` and the bad name.
  static DofMask from_names(const std::vector<std::string>& names, const std::string& where = "free_dofs");
  bool any_rotation() const { return free[roll] || free[pitch] || free[yaw]; }
};

struct RigidBodySettings {
  std::string name = "body";      // for messages
  MotionMode mode = MotionMode::free;
  double mass = 1;                // kg (kg/m of span in 2D)
  Eigen::Vector3d inertia{1, 1, 1};        // principal moments about the centre of mass, body axes [kg m^2]
  Eigen::Vector3d centre_of_mass{0, 0, 0};  // in the body frame [m]
  Eigen::Vector3d gravity{0, 0, -9.81};     // inertial [m/s^2]
  DofMask free_dofs = DofMask::all();       // mode free only; locked DOFs keep their initial velocity
  // Added mass for the stabilised coupling: [0..2] kg along inertial x, y, z; [3..5] kg m^2 about
  // body x, y, z. 0: the plain update.
  std::array<double, 6> added_mass{0, 0, 0, 0, 0, 0};
  int max_rotation_iterations = 100;
  double rotation_tolerance = 1e-15;  // relative change of w1 between fixed-point iterations
};

// A half model (symmetry plane y = 0) carries half the mass, inertia and added mass; it cannot
// sway, roll or yaw, and its centre of mass must lie on the plane. Throws std::invalid_argument.
RigidBodySettings half_model(const RigidBodySettings& full);

struct RigidBodyState {
  double time = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of mass, inertial [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // centre of mass, inertial [m/s]
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> inertial
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body axes [rad/s]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // fluid force, inertial [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();    // fluid moment about the centre of mass, body axes [N m]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();          // dv/dt, inertial (eq 11, gravity in)
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // dw/dt, body axes (eq 12)
};

// Attitude of a body pitched nose-up by pitch_deg: a rotation by -pitch about +y.
Eigen::Quaterniond pitch_attitude(double pitch_deg);
// Nose-up pitch [deg] of an attitude: asin of the z component of the body x axis.
double pitch_deg(const Eigen::Quaterniond& attitude);

// The initial state from the case's quantities: the inertial position of the body origin, the
// nose-up pitch, the velocity of the centre of mass and the nose-up pitch rate (w_y = -rate).
RigidBodyState initial_state(const RigidBodySettings& settings, const Eigen::Vector3d& origin, double pitch_deg,
                             const Eigen::Vector3d& velocity, double pitch_rate);

// Pose of a frame: x_inertial = position + rotation x_frame.
struct FramePose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

class RigidBody {
 public:
  // Throws std::invalid_argument for a non-positive mass, a free rotation about an axis with a
  // non-positive moment, or an inertia that violates the triangle inequality
  // (Ixx + Iyy >= Izz and its permutations) while a rotation other than pitch alone is free; with
  // pitch the only free rotation (or none) that is a warning (warnings()), since only Iyy enters.
  RigidBody(const RigidBodySettings& settings, const RigidBodyState& initial);

  const RigidBodySettings& settings() const { return settings_; }
  const RigidBodyState& state() const { return state_; }  // committed, at time t
  const RigidBodyState& trial() const { return trial_; }  // the end-of-step iterate, at t + dt
  const RigidBodyState& initial() const { return initial_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Sets the fluid loads at the committed time (for example from a flow solve of the initial
  // field before the first step); the default is zero.
  void set_loads(const Eigen::Vector3d& force_inertial, const Eigen::Vector3d& moment_body);

  // The end-of-step state with the end-of-step loads taken equal to the committed ones.
  void predict(double dt);
  // The end-of-step state for the loads F1 (inertial, fluid only: gravity is added here) and M1
  // (body axes, about the centre of mass), from the committed state; nothing is committed.
  void correct(const Eigen::Vector3d& force_inertial, const Eigen::Vector3d& moment_body, double dt);
  // Accepts the trial: state() becomes it. Throws std::logic_error without a trial.
  void commit();

  // The fluid's response to the step's mean accelerations, for the coupled update (rows: the
  // end-of-step force, inertial, and moment, body axes; columns: dv/dt, inertial, and dw/dt, body
  // axes): dF1 = -response d(dv/dt, dw/dt). With it, and no `added_mass` set, the update solves
  // (M_rigid + S) a = F + M g + S a|previous iterate with S = response / 2 (the trapezoidal and
  // midpoint rules weigh F1 by 1/2): the same fixed point, and an error factor that vanishes for
  // the linear part of the response, whatever the ratio of added to rigid mass (docs/bodies.md).
  // Only the rows and columns of free degrees of freedom matter. A zero matrix is the plain update.
  void set_fluid_response(const Eigen::Matrix<double, 6, 6>& response);
  const Eigen::Matrix<double, 6, 6>& fluid_response() const { return response_; }

  // Fixed-point iterations of the last rotation update.
  int rotation_iterations() const { return rotation_iterations_; }
  // Position of the body origin (the geometry's origin) for a state.
  Eigen::Vector3d origin_position(const RigidBodyState& s) const;
  // Pose of the grid that moves with the body, given that the grid frame is the inertial frame at
  // t = 0 (docs/architecture.md section 3): rotation q(t) q(0)^-1 and the image of the grid origin.
  FramePose grid_pose(const RigidBodyState& s) const;

 private:
  void advance(const Eigen::Vector3d& force1, const Eigen::Vector3d& moment1, double dt);
  // The plain update (with the per-axis `added_mass` relaxation): v1, x1 and w1 of `s1`.
  void advance_diagonal(const RigidBodyState& s0, const Eigen::Vector3d& force1, const Eigen::Vector3d& moment1,
                        double dt, RigidBodyState& s1);
  // The coupled update of set_fluid_response: v1 and w1 of `s1` from the mean loads.
  void advance_coupled(const RigidBodyState& s0, const Eigen::Vector3d& force1, const Eigen::Vector3d& moment1,
                       double dt, RigidBodyState& s1);
  Eigen::Vector3d translational_acceleration(const Eigen::Vector3d& force) const;
  Eigen::Vector3d angular_acceleration(const Eigen::Vector3d& angular_velocity, const Eigen::Vector3d& moment) const;

  RigidBodySettings settings_;
  RigidBodyState initial_, state_, trial_;
  bool has_trial_ = false;
  Eigen::Vector3d previous_dvdt_ = Eigen::Vector3d::Zero();  // the last iterate's (v1 - v0) / dt
  Eigen::Vector3d previous_dwdt_ = Eigen::Vector3d::Zero();  // the last iterate's (w1 - w0) / dt
  int rotation_iterations_ = 0;
  Eigen::Matrix<double, 6, 6> response_ = Eigen::Matrix<double, 6, 6>::Zero();
  bool coupled_ = false;  // a non-zero response over the free DOFs, and no added_mass override
  std::vector<std::string> warnings_;
};

}  // namespace plunge::bodies
