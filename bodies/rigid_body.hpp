// Rigid-body motion of the body (docs/architecture.md section 5), on the host, serial, with Eigen.
//
//   translation of the centre of mass, inertial frame:   M dv/dt = F + M g                  eq (11)
//   rotation, body frame (principal axes, L diagonal):    L dw/dt + w x L w = M_b            eq (12)
//   attitude: a unit quaternion q (body -> inertial), dq/dt = q (0, w) / 2.
//
// Scheme (second order in time, one step t -> t + dt), the flow's time derivative (kernels/bdf.hpp):
//   the accelerations a = (dv/dt, dw/dt) at t + dt are the BDF2 derivatives of the velocities,
//   (c0 v1 + c1 v0 + c2 v_-1) / dt (backward Euler on the first step), and satisfy eqs (11) and
//   (12) with the end-of-step loads: M a_v = F1 + M g, L a_w + w1 x L w1 = M1 (w1 by fixed-point
//   iteration on the gyroscopic term); x1 = x0 + dt (v0 + v1) / 2, and q1 = q0 times the rotation by the
//   vector dt (w0 + w1) / 2 (its exact exponential keeps q a unit quaternion). Exact for a constant force
//   (the parabola). The fluid's pressure answers the body's motion through the same derivative (its
//   momentum equation's c0 / dt), so body and fluid advance as one BDF2 system: with any other
//   rule for the body (the trapezoidal rule, say) a body much lighter than its added mass keeps an
//   undamped oscillation of its acceleration from step to step (docs/bodies.md, section 5).
//   The end-of-step loads F1, M1 come from the flow solver, which needs the end-of-step motion to
//   compute them: the SIMPLE outer loop calls predict(dt) (F1 = F0), then correct(F1, M1, dt) with
//   each new estimate (every call restarts from the committed state at t), then commit().
//
// Coupling: a body lighter than the fluid it accelerates makes that fixed-point iteration diverge
// (the force answers the acceleration with -m_a a, and the plain update multiplies the error by
// -m_a / M each outer iteration). With an added-mass matrix S the update solves
// (M_rigid + S) a = F1 + M g + S a|previous iterate, which has the same fixed point and multiplies
// the error by (M_rigid + S)^-1 (S - m_a): zero where S is the fluid's own added mass, whatever the
// ratio to the body's. The flow solver computes S each step from Poisson solves
// (set_fluid_response); the case's `added_mass` (a diagonal) overrides it.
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
  // An override of the fluid's added mass in the coupled update (a diagonal S): [0..2] kg along
  // inertial x, y, z; [3..5] kg m^2 about body x, y, z. All 0 (the default): the matrix of
  // set_fluid_response.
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

// Everything the next step of a RigidBody reads besides its settings: what a checkpoint holds
// to restart a run bit for bit (docs/bodies.md, section 5).
struct RigidBodyMemory {
  RigidBodyState state;  // committed, at time t
  // The BDF2 derivative's level before the committed one: v and w at t - dt, that step's dt, and
  // the steps committed (0: the next step is backward Euler).
  Eigen::Vector3d velocity_before = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_before = Eigen::Vector3d::Zero();
  double dt_before = 0;
  long steps = 0;
  // The fluid's added-mass matrix of the last step (the next predictor solves with it).
  Eigen::Matrix<double, 6, 6> response = Eigen::Matrix<double, 6, 6>::Zero();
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

  // The fluid's added-mass matrix, S in the coupled update (rows: the end-of-step force, inertial,
  // and moment, body axes; columns: the accelerations dv/dt, inertial, and dw/dt, body axes):
  // dF1 = -S da. Only the rows and columns of free degrees of freedom matter; zero (the default)
  // is the plain update. Ignored while the settings' `added_mass` is set.
  void set_fluid_response(const Eigen::Matrix<double, 6, 6>& response);
  const Eigen::Matrix<double, 6, 6>& fluid_response() const { return response_; }
  // The S the update uses: diag(added_mass) when any is set, else fluid_response().
  Eigen::Matrix<double, 6, 6> added_mass_matrix() const;

  // The committed state with the step history and the fluid response (for a checkpoint), and its
  // restoration; restore() drops any trial.
  RigidBodyMemory memory() const;
  void restore(const RigidBodyMemory& m);

  // Fixed-point iterations of the last rotation update.
  int rotation_iterations() const { return rotation_iterations_; }
  // Position of the body origin (the geometry's origin) for a state.
  Eigen::Vector3d origin_position(const RigidBodyState& s) const;
  // Pose of the grid that moves with the body, given that the grid frame is the inertial frame at
  // t = 0 (docs/architecture.md section 3): rotation q(t) q(0)^-1 and the image of the grid origin.
  FramePose grid_pose(const RigidBodyState& s) const;

 private:
  void advance(const Eigen::Vector3d& force1, const Eigen::Vector3d& moment1, double dt);
  Eigen::Vector3d translational_acceleration(const Eigen::Vector3d& force) const;
  Eigen::Vector3d angular_acceleration(const Eigen::Vector3d& angular_velocity, const Eigen::Vector3d& moment) const;

  RigidBodySettings settings_;
  RigidBodyState initial_, state_, trial_;
  bool has_trial_ = false;
  // What the BDF2 derivative needs of the step before the committed one (what a restart must
  // hold besides the committed state and the fluid response).
  struct StepHistory {
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // v at t - dt
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // w at t - dt
    double dt = 0;                                               // the committed step's length
    long steps = 0;                                              // steps committed; 0: backward Euler
  } history_;
  Eigen::Vector3d previous_dvdt_ = Eigen::Vector3d::Zero();  // the last iterate's dv/dt
  Eigen::Vector3d previous_dwdt_ = Eigen::Vector3d::Zero();  // the last iterate's dw/dt
  int rotation_iterations_ = 0;
  Eigen::Matrix<double, 6, 6> response_ = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<std::string> warnings_;
};

}  // namespace plunge::bodies
