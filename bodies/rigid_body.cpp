// The 6-DOF integrator of rigid_body.hpp: eqs (11) and (12) with the flow's BDF2 time derivative,
// the body's own added-mass matrix, the trapezoidal position and the exact quaternion exponential.
#include "bodies/rigid_body.hpp"

#include "kernels/bdf.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace plunge::bodies {

namespace {

constexpr double pi = 3.14159265358979323846;
const char* const dof_names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// exp of the rotation vector theta (body frame) as a unit quaternion: angle |theta| about theta.
Eigen::Quaterniond rotation_exp(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  const double half = 0.5 * a;
  // sin(a/2)/a by its series where a is tiny, so a zero rotation gives (1, 0, 0, 0) exactly.
  const double s = a < 1e-4 ? 0.5 - a * a / 48 : std::sin(half) / a;
  return Eigen::Quaterniond(std::cos(half), s * theta.x(), s * theta.y(), s * theta.z());
}

}  // namespace

DofMask DofMask::all() {
  DofMask m;
  m.free.fill(true);
  return m;
}

DofMask DofMask::none() { return DofMask{}; }

DofMask DofMask::from_names(const std::vector<std::string>& names, const std::string& where) {
  DofMask m;
  for (const auto& n : names) {
    const auto* it = std::find(std::begin(dof_names), std::end(dof_names), n);
    if (it == std::end(dof_names))
      throw std::invalid_argument(where + ": \"" + n + "\" is not one of surge, sway, heave, roll, pitch, yaw");
    m.free[it - std::begin(dof_names)] = true;
  }
  return m;
}

RigidBodySettings half_model(const RigidBodySettings& full) {
  for (int d : {sway, roll, yaw})
    if (full.mode == MotionMode::free && full.free_dofs[d])
      throw std::invalid_argument(full.name + ": a half model (symmetry plane y = 0) cannot have " +
                                  dof_names[d] + " free");
  if (full.centre_of_mass.y() != 0)
    throw std::invalid_argument(full.name + ": a half model needs its centre of mass on the symmetry plane y = 0, "
                                "not at y = " + num(full.centre_of_mass.y()));
  RigidBodySettings half = full;
  half.mass = full.mass / 2;
  half.inertia = full.inertia / 2;
  for (double& m : half.added_mass) m /= 2;
  return half;
}

Eigen::Quaterniond pitch_attitude(double pitch_deg) {
  // Nose-up is a negative rotation about +y (rigid_body.hpp).
  return Eigen::Quaterniond(Eigen::AngleAxisd(-pitch_deg * pi / 180, Eigen::Vector3d::UnitY()));
}

double pitch_deg(const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d nose = attitude * Eigen::Vector3d::UnitX();
  return std::asin(std::clamp(nose.z(), -1.0, 1.0)) * 180 / pi;
}

RigidBodyState initial_state(const RigidBodySettings& settings, const Eigen::Vector3d& origin, double pitch,
                             const Eigen::Vector3d& velocity, double pitch_rate) {
  RigidBodyState s;
  s.attitude = pitch_attitude(pitch);
  s.position = origin + s.attitude * settings.centre_of_mass;
  s.velocity = velocity;
  // A pure pitch keeps the body y axis on the inertial one, so w_y (body) = -dtheta/dt.
  s.angular_velocity = Eigen::Vector3d(0, -pitch_rate, 0);
  return s;
}

RigidBody::RigidBody(const RigidBodySettings& settings, const RigidBodyState& initial)
    : settings_(settings), initial_(initial), state_(initial), trial_(initial) {
  const RigidBodySettings& s = settings_;
  const std::string& who = s.name;
  if (!(std::isfinite(s.mass) && s.mass > 0))
    throw std::invalid_argument(who + ": mass = " + num(s.mass) + " must be > 0");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(s.inertia[a]) && s.inertia[a] >= 0))
      throw std::invalid_argument(who + ": inertia[" + std::to_string(a) + "] = " + num(s.inertia[a]) +
                                  " must be >= 0");
  for (int d = 0; d < 6; ++d)
    if (!(std::isfinite(s.added_mass[d]) && s.added_mass[d] >= 0))
      throw std::invalid_argument(who + ": added_mass[" + std::to_string(d) + "] = " + num(s.added_mass[d]) +
                                  " must be >= 0");
  if (!(s.rotation_tolerance > 0) || s.max_rotation_iterations < 1)
    throw std::invalid_argument(who + ": rotation_tolerance must be > 0 and max_rotation_iterations >= 1");
  const bool free_mode = s.mode == MotionMode::free;
  for (int a = 0; a < 3; ++a)
    if (free_mode && s.free_dofs[roll + a] && !(s.inertia[a] > 0))
      throw std::invalid_argument(who + ": " + dof_names[roll + a] + " is free but its moment of inertia is " +
                                  num(s.inertia[a]) + "; it must be > 0");
  // A rigid body's principal moments obey Ixx + Iyy >= Izz and its permutations.
  const char* axes[3] = {"Ixx", "Iyy", "Izz"};
  for (int c = 0; c < 3; ++c) {
    const int a = c == 0 ? 1 : 0, b = c == 2 ? 1 : 2;  // the other two, in order
    const double sum = s.inertia[a] + s.inertia[b];
    if (sum < s.inertia[c] * (1 - 1e-12)) {
      const std::string what = who + ": the inertia (" + num(s.inertia[0]) + ", " + num(s.inertia[1]) + ", " +
                               num(s.inertia[2]) + ") kg m^2 violates the triangle inequality " + axes[a] + " + " +
                               axes[b] + " >= " + axes[c] + " (" + num(sum) + " < " + num(s.inertia[c]) +
                               "): no rigid body has these principal moments";
      const bool others_free = free_mode && (s.free_dofs[roll] || s.free_dofs[yaw]);
      if (others_free) throw std::invalid_argument(what + "; roll or yaw is free, so they matter");
      warnings_.push_back(what + "; accepted because pitch is the only rotation that can be free, and only Iyy "
                                 "enters then");
    }
  }
  if (s.mode == MotionMode::fixed) {
    state_.velocity.setZero();
    state_.angular_velocity.setZero();
  }
  state_.acceleration = translational_acceleration(state_.force);
  state_.angular_acceleration = angular_acceleration(state_.angular_velocity, state_.moment);
  initial_ = state_;
  trial_ = state_;
}

Eigen::Vector3d RigidBody::translational_acceleration(const Eigen::Vector3d& force) const {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  if (settings_.mode != MotionMode::free) return a;
  for (int d = 0; d < 3; ++d)
    if (settings_.free_dofs[surge + d]) a[d] = force[d] / settings_.mass + settings_.gravity[d];
  return a;
}

Eigen::Vector3d RigidBody::angular_acceleration(const Eigen::Vector3d& omega, const Eigen::Vector3d& moment) const {
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();
  if (settings_.mode != MotionMode::free) return alpha;
  const Eigen::Vector3d gyro = omega.cross(settings_.inertia.cwiseProduct(omega));  // w x L w, eq (12)
  for (int d = 0; d < 3; ++d)
    if (settings_.free_dofs[roll + d]) alpha[d] = (moment[d] - gyro[d]) / settings_.inertia[d];
  return alpha;
}

void RigidBody::set_loads(const Eigen::Vector3d& force_inertial, const Eigen::Vector3d& moment_body) {
  state_.force = force_inertial;
  state_.moment = moment_body;
  state_.acceleration = translational_acceleration(force_inertial);
  state_.angular_acceleration = angular_acceleration(state_.angular_velocity, moment_body);
  has_trial_ = false;
}

void RigidBody::predict(double dt) {
  // The previous iterate of the added-mass update: the committed accelerations, so that with
  // F1 = F0 the stabilised and the plain updates agree.
  previous_dvdt_ = state_.acceleration;
  previous_dwdt_ = state_.angular_acceleration;
  advance(state_.force, state_.moment, dt);
}

void RigidBody::correct(const Eigen::Vector3d& force_inertial, const Eigen::Vector3d& moment_body, double dt) {
  if (!has_trial_) {
    previous_dvdt_ = state_.acceleration;
    previous_dwdt_ = state_.angular_acceleration;
  }
  advance(force_inertial, moment_body, dt);
}

void RigidBody::commit() {
  if (!has_trial_) throw std::logic_error(settings_.name + ": commit() without predict() or correct()");
  history_.velocity = state_.velocity;
  history_.angular_velocity = state_.angular_velocity;
  history_.dt = trial_.time - state_.time;
  history_.steps += 1;
  state_ = trial_;
  has_trial_ = false;
}

void RigidBody::advance(const Eigen::Vector3d& force1, const Eigen::Vector3d& moment1, double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw std::invalid_argument(settings_.name + ": time step dt = " + num(dt) + " must be > 0");
  if (!force1.allFinite() || !moment1.allFinite())
    throw std::runtime_error(settings_.name + ": non-finite fluid load at t = " + num(state_.time + dt) +
                             " (force " + num(force1.x()) + ", " + num(force1.y()) + ", " + num(force1.z()) +
                             "; moment " + num(moment1.x()) + ", " + num(moment1.y()) + ", " + num(moment1.z()) +
                             ")");
  const RigidBodySettings& s = settings_;
  const RigidBodyState& s0 = state_;
  RigidBodyState s1 = s0;
  s1.time = s0.time + dt;
  s1.force = force1;
  s1.moment = moment1;
  rotation_iterations_ = 0;

  if (s.mode == MotionMode::fixed) {
    trial_ = s1;
    has_trial_ = true;
    return;
  }
  if (s.mode == MotionMode::prescribed) {
    // Constant velocity and a constant body-frame rate: a rotation about a body axis that stays
    // fixed in space, so the exponential is exact.
    s1.position = s0.position + dt * s0.velocity;
    if (!s0.angular_velocity.isZero(0)) s1.attitude = (s0.attitude * rotation_exp(dt * s0.angular_velocity)).normalized();
    trial_ = s1;
    has_trial_ = true;
    return;
  }

  const kernels::BdfCoefficients bdf = kernels::BdfCoefficients::for_step(dt, history_.dt, history_.steps == 0);
  // Unknowns a = (dv/dt inertial, dw/dt body axes) at t + dt, the BDF2 derivatives of the free
  // degrees of freedom: (M_rigid + S) a = F1 + M g | M1 - w1 x L w1, + S a|previous iterate, with
  // S the added-mass matrix (fluid_response, or the `added_mass` override), w1 by fixed-point
  // iteration on the gyroscopic term.
  int free[6], n = 0;
  for (int d = 0; d < 6; ++d)
    if (s.free_dofs[d]) free[n++] = d;
  const Eigen::Matrix<double, 6, 6> added = added_mass_matrix();
  Eigen::Matrix<double, 6, 1> rigid, previous;
  rigid << s.mass, s.mass, s.mass, s.inertia[0], s.inertia[1], s.inertia[2];
  previous << previous_dvdt_, previous_dwdt_;
  const Eigen::Matrix<double, 6, 1> carried = added * previous;
  Eigen::MatrixXd a(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) a(r, c) = added(free[r], free[c]) + (r == c ? rigid[free[r]] : 0.0);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(a);
  const Eigen::Vector3d f1 = force1 + s.mass * s.gravity;
  const Eigen::Vector3d& L = s.inertia;
  // v1 from the derivative a: (c0 v1 + c1 v0 + c2 v_-1) / dt = a.
  auto from_derivative = [&](double deriv, double v0, double vm1) { return (dt * deriv - bdf.c1 * v0 - bdf.c2 * vm1) / bdf.c0; };
  const Eigen::Vector3d w0 = s0.angular_velocity;
  Eigen::Vector3d w1 = w0;
  for (int d = 0; d < 3; ++d)
    if (s.free_dofs[roll + d])
      w1[d] = from_derivative(previous_dwdt_[d], w0[d], history_.angular_velocity[d]);
  Eigen::VectorXd rhs(n), x(n);
  const bool rotates = s.free_dofs.any_rotation();
  for (int it = 1;; ++it) {
    const Eigen::Vector3d gyro = rotates ? Eigen::Vector3d(w1.cross(L.cwiseProduct(w1))) : Eigen::Vector3d::Zero();
    for (int r = 0; r < n; ++r) {
      const int d = free[r];
      rhs[r] = (d < 3 ? f1[d] : moment1[d - 3] - gyro[d - 3]) + carried[d];
    }
    x = lu.solve(rhs);
    if (!rotates) break;
    Eigen::Vector3d next = w0;
    for (int r = 0; r < n; ++r)
      if (free[r] >= 3) next[free[r] - 3] = from_derivative(x[r], w0[free[r] - 3], history_.angular_velocity[free[r] - 3]);
    const double change = (next - w1).lpNorm<Eigen::Infinity>();
    const double scale = std::max({next.lpNorm<Eigen::Infinity>(), w0.lpNorm<Eigen::Infinity>(), 1e-300});
    w1 = next;
    rotation_iterations_ = it;
    if (change <= s.rotation_tolerance * scale) break;
    if (it == s.max_rotation_iterations)
      throw std::runtime_error(s.name + ": the rotation update did not converge in " +
                               std::to_string(s.max_rotation_iterations) + " iterations at t = " + num(s1.time) +
                               " (dt |w| = " + num(dt * w1.norm()) + "; reduce dt)");
  }
  for (int r = 0; r < n; ++r) {
    const int d = free[r];
    if (d < 3) {
      s1.velocity[d] = from_derivative(x[r], s0.velocity[d], history_.velocity[d]);
      previous_dvdt_[d] = x[r];
    } else {
      previous_dwdt_[d - 3] = x[r];
    }
  }
  // Position and attitude by the trapezoidal rule on the velocities; a body that does not turn
  // keeps its attitude bit for bit.
  for (int d = 0; d < 3; ++d) s1.position[d] = s0.position[d] + 0.5 * dt * (s0.velocity[d] + s1.velocity[d]);
  s1.angular_velocity = w1;
  const Eigen::Vector3d theta = 0.5 * dt * (w0 + w1);
  if (!theta.isZero(0)) s1.attitude = (s0.attitude * rotation_exp(theta)).normalized();

  s1.acceleration = translational_acceleration(force1);
  s1.angular_acceleration = angular_acceleration(w1, moment1);
  trial_ = s1;
  has_trial_ = true;
}

RigidBodyMemory RigidBody::memory() const {
  RigidBodyMemory m;
  m.state = state_;
  m.velocity_before = history_.velocity;
  m.angular_velocity_before = history_.angular_velocity;
  m.dt_before = history_.dt;
  m.steps = history_.steps;
  m.response = response_;
  return m;
}

void RigidBody::restore(const RigidBodyMemory& m) {
  state_ = m.state;
  history_.velocity = m.velocity_before;
  history_.angular_velocity = m.angular_velocity_before;
  history_.dt = m.dt_before;
  history_.steps = m.steps;
  response_ = m.response;
  has_trial_ = false;
}

Eigen::Matrix<double, 6, 6> RigidBody::added_mass_matrix() const {
  bool override = false;
  for (double m : settings_.added_mass) override = override || m > 0;
  if (!override) return response_;
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  for (int d = 0; d < 6; ++d) m(d, d) = settings_.added_mass[d];
  return m;
}

void RigidBody::set_fluid_response(const Eigen::Matrix<double, 6, 6>& response) {
  if (!response.allFinite()) throw std::runtime_error(settings_.name + ": non-finite fluid response matrix");
  response_ = response;
}

Eigen::Vector3d RigidBody::origin_position(const RigidBodyState& s) const {
  return s.position - s.attitude * settings_.centre_of_mass;
}

FramePose RigidBody::grid_pose(const RigidBodyState& s) const {
  FramePose p;
  p.rotation = (s.attitude * initial_.attitude.conjugate()).normalized();
  p.position = origin_position(s) - p.rotation * origin_position(initial_);
  return p;
}

}  // namespace plunge::bodies
