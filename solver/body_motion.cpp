#include "solver/body_motion.hpp"

#include "bodies/geometry.hpp"
#include "bodies/stl_surface.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

namespace plunge::solver {

namespace {
bodies::MotionMode mode_of(MotionMode m) {
  switch (m) {
    case MotionMode::fixed: return bodies::MotionMode::fixed;
    case MotionMode::prescribed: return bodies::MotionMode::prescribed;
    case MotionMode::free: return bodies::MotionMode::free;
  }
  return bodies::MotionMode::fixed;
}
}  // namespace

BodyMotion::BodyMotion(const Grid& grid, const Case& c, FlowFields& fields)
    : BodyMotion(grid, c, fields.fluid_fraction, fields.aperture) {}

BodyMotion::BodyMotion(const Grid& grid, const Case& c, const CellField& fluid_fraction, const FaceField& aperture)
    : grid_(grid), case_(c) {
  const Body& b = c.body;
  // 2D: the prism spans the grid's y extent; per metre of span means dividing by it.
  span_ = grid.is_2d() ? grid.extent(1) : 1.0;
  const bodies::RigidTransform place =
      bodies::RigidTransform::pitched(b.pitch_deg, b.position[0], b.position[1], b.position[2]);
  bodies::CutCellOptions options;
  // The turbulence model's transport takes the cut cells' centroids (second order at the wall).
  options.centroids = c.turbulence.model == TurbulenceModel::k_omega;
  if (b.type == BodyType::none) {
    // A grid moving without a body (prescribed motion only): nothing is cut.
  } else if (b.type == BodyType::stl) {
    // The STL's own message names the file (and its line); the case's line says which key read it.
    const std::string at = c.source + (b.stl_file_line ? ":" + std::to_string(b.stl_file_line) : "") + ": body.file: ";
    bodies::TriangleMesh mesh;
    try {
      mesh = bodies::transformed(bodies::read_stl(b.stl_file), place);
      geometry_ = bodies::compute_cut_cells(grid.metric(), mesh, fluid_fraction, aperture, options);
    } catch (const bodies::StlError& e) {
      throw bodies::StlError(at + e.what());
    }
    if (geometry_.surface.size == 0 && geometry_.solid_cells == grid.interior_cells()) {
      // Not "outside the grid": every cell is inside the surface (a mesh in millimetres read as
      // metres, or placed around the domain).
      double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
      for (const auto& v : mesh.vertices)
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
      throw std::runtime_error(at + b.stl_file + " encloses the whole domain (every cell is " +
                               "inside it): its placed bounding box is [" + std::to_string(lo[0]) + ", " +
                               std::to_string(hi[0]) + "] x [" + std::to_string(lo[1]) + ", " + std::to_string(hi[1]) +
                               "] x [" + std::to_string(lo[2]) + ", " + std::to_string(hi[2]) +
                               "] m; check its units (metres) and body.position");
    }
  } else {
    bodies::BodyShape shape;
    if (b.type == BodyType::wedge)
      shape.add(bodies::placed(bodies::make_wedge(b.deadrise_deg, b.half_width), place));
    else if (b.type == BodyType::asymmetric_wedge)
      shape.add(bodies::placed(bodies::make_asymmetric_wedge(b.beta_left_deg, b.beta_right_deg, b.height), place));
    else if (b.type == BodyType::cylinder)
      shape.add(bodies::placed(bodies::make_cylinder_y(b.radius), place));
    else
      shape.add(bodies::placed(bodies::make_elliptic_cylinder_y(b.semi_axes[0], b.semi_axes[1]), place));
    geometry_ = bodies::compute_cut_cells(grid.metric(), shape, fluid_fraction, aperture, options);
  }
  if (b.type != BodyType::none && geometry_.surface.size == 0)
    throw std::runtime_error(c.source + ": [body] lies outside the grid (no cut cells): check body.position" +
                             (b.type == BodyType::stl ? " and the units of " + b.stl_file + " (metres)" : std::string()));
  // A body across a periodic pair of sides must repeat with the domain (bodies::periodic_mismatch):
  // 1e-9 of a cell's fraction is far above the cut geometry's round-off.
  for (int d = 0; d < 3 && b.type != BodyType::none; ++d) {
    if (!c.boundaries.periodic(d)) continue;
    const double m = bodies::periodic_mismatch(grid.metric(), d, fluid_fraction, aperture);
    if (m > 1e-9)
      throw std::runtime_error(c.source + ": [body] crosses the periodic " + std::string(1, "xyz"[d]) +
                               " sides but does not repeat with the domain's period along " + std::string(1, "xyz"[d]) +
                               " (its cut cells beyond one side differ from those inside the other by up to " +
                               std::to_string(m) + " of a cell): make the body periodic, or keep it clear of those sides");
  }

  auto centroid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), geometry_.surface.centroid);
  surface_points_.resize(geometry_.surface.size);
  for (int n = 0; n < geometry_.surface.size; ++n)
    surface_points_[n] = {centroid(n, 0), centroid(n, 1), centroid(n, 2)};
  // A wedge's keel is its origin: the exact lowest point (surface centroids lie a little above it).
  if (b.type == BodyType::wedge || b.type == BodyType::asymmetric_wedge)
    surface_points_.push_back({b.position[0], b.position[1], b.position[2]});

  bodies::RigidBodySettings s;
  s.name = c.source + " [body]";
  s.mode = mode_of(c.motion.mode);
  // Per metre of span in 2D: the case's mass and inertia are per metre already.
  s.mass = b.type == BodyType::none ? 1.0 : b.mass;
  for (int a = 0; a < 3; ++a) {
    s.inertia[a] = b.inertia[a] > 0 ? b.inertia[a] : 1.0;
    s.centre_of_mass[a] = b.centre_of_mass[a];
  }
  s.gravity = Eigen::Vector3d(0, 0, -c.fluids.gravity);
  if (c.motion.mode == MotionMode::free) s.free_dofs = bodies::DofMask::from_names(c.motion.free_dofs, c.source + ": motion.free_dofs");
  for (int a = 0; a < 6; ++a) s.added_mass[a] = b.added_mass[a];
  if (b.half_model) s = bodies::half_model(s);
  const Eigen::Vector3d origin(b.position[0], b.position[1], b.position[2]);
  Eigen::Vector3d velocity(c.motion.velocity[0], c.motion.velocity[1], c.motion.velocity[2]);
  if (c.motion.v0) velocity[2] = -start_speed(c);
  body_ = std::make_unique<bodies::RigidBody>(s, bodies::initial_state(s, origin, b.pitch_deg, velocity, c.motion.pitch_rate));
  for (const auto& w : body_->warnings()) std::cerr << "plunge: warning: " << w << "\n";
  attitude0_ = body_->state().attitude;
  for (int a = 0; a < 3; ++a) com_grid_[a] = body_->state().position[a];  // grid = inertial at t = 0

  place_probes(grid, c);
}

double BodyMotion::start_speed(const Case& c) const {
  // [motion] v0 is the downward speed at first contact: a free body falls the gap d between its
  // lowest point and the undisturbed level first, gaining v0^2 - v_start^2 = 2 g d (in vacuum:
  // the air under a wedge slows it by a few mm/s more, docs/validation.md's Yettou drop).
  const double v0 = *c.motion.v0;
  if (c.motion.mode != MotionMode::free) return v0;
  double lowest = 1e300;
  for (const auto& r : surface_points_) lowest = std::min(lowest, r[2]);
  const double gap = lowest - c.water.level.value_or(0.0), g = c.fluids.gravity;
  if (gap <= 0) return v0;  // starts in the water
  const double v2 = v0 * v0 - 2 * g * gap;
  if (v2 < 0)
    throw std::runtime_error(c.source + ": motion.v0 = " + std::to_string(v0) + " m/s is less than the speed of a fall from rest over " +
                             "the body's gap to the water (" + std::to_string(gap) + " m: " + std::to_string(std::sqrt(2 * g * gap)) +
                             " m/s): lower the body (body.position) or raise v0");
  return std::sqrt(v2);
}

void BodyMotion::place_probes(const Grid& grid, const Case& c) {
  const std::vector<Probe>& probes = c.body.probes;
  probe_entries_ = Kokkos::View<int*, MemSpace>("body::probe_entries", probes.size());
  probe_values_ = Kokkos::View<Real*, MemSpace>("body::probe_values", probes.size());
  auto entries = Kokkos::create_mirror_view(probe_entries_);
  auto area = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), geometry_.surface.area_vector);
  for (size_t m = 0; m < probes.size(); ++m) {
    const auto& x = probes[m].position;
    double best = 1e300;
    int best_n = -1;
    for (int n = 0; n < geometry_.surface.size; ++n) {
      const auto& r = surface_points_[n];
      // In 2D the prism spans y: only x and z place a probe.
      const double dy = grid.is_2d() ? 0.0 : r[1] - x[1];
      const double d2 = std::pow(r[0] - x[0], 2) + dy * dy + std::pow(r[2] - x[2], 2);
      const bool wetted_side = area(n, 0) != 0 || area(n, 1) != 0 || area(n, 2) != 0;
      if (wetted_side && d2 < best) {
        best = d2;
        best_n = n;
      }
    }
    // Farther than two cells from every surface piece: not on the body.
    double h = 0;
    for (int a = 0; a < 3; ++a)
      if (!(grid.is_2d() && a == 1)) {
        const std::vector<double>& nodes = grid.nodes(a);
        const auto it = std::upper_bound(nodes.begin(), nodes.end(), x[a]);
        const size_t i = std::clamp<size_t>(it - nodes.begin(), 1, nodes.size() - 1);
        h += std::pow(nodes[i] - nodes[i - 1], 2);
      }
    if (best_n < 0 || best > 4 * h)
      throw std::runtime_error(c.source + (probes[m].line ? ":" + std::to_string(probes[m].line) : "") +
                               ": body.probes.position: [[body.probes]] \"" + probes[m].name + "\" at (" +
                               std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) +
                               ") is " + std::to_string(std::sqrt(best)) +
                               " m from the body's surface: give a point on the surface (the case's coordinates at t = 0)");
    entries(m) = best_n;
    probe_names_.push_back(probes[m].name);
  }
  Kokkos::deep_copy(probe_entries_, entries);
}

std::vector<double> BodyMotion::probe_pressures(const CellField& p) const {
  if (probe_names_.empty()) return {};
  kernels::probe_pressures(probe_entries_, geometry_.surface.cell, p, probe_values_);
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), probe_values_);
  return std::vector<double>(host.data(), host.data() + host.extent(0));
}

EmbeddedBody BodyMotion::embedded() const {
  EmbeddedBody e;
  e.count = geometry_.surface.size;
  e.cells = geometry_.surface.cell;
  e.area_vector = geometry_.surface.area_vector;
  e.centroid = geometry_.surface.centroid;
  return e;
}

void BodyMotion::predict(double dt) {
  body_->predict(dt);
  last_acceleration_ = body_->trial().acceleration;
}

double BodyMotion::correct(const kernels::BodyLoads& loads, double dt) {
  // Grid axes -> inertial: the grid's rotation at the end of the step.
  const Eigen::Quaterniond q_grid = body_->grid_pose(body_->trial()).rotation;
  // A 2D body's mass is per metre of span: so are the loads it takes.
  const Eigen::Vector3d f_grid = Eigen::Vector3d(loads.force[0], loads.force[1], loads.force[2]) / span_;
  const Eigen::Vector3d m_grid = Eigen::Vector3d(loads.moment[0], loads.moment[1], loads.moment[2]) / span_;
  // Body axes are the grid axes rotated by the initial attitude: M_body = R0^T M_grid.
  const Eigen::Vector3d f_inertial = q_grid * f_grid;
  const Eigen::Vector3d m_body = attitude0_.conjugate() * m_grid;
  body_->correct(f_inertial, m_body, dt);
  const Eigen::Vector3d a = body_->trial().acceleration;
  const double scale = std::max(a.norm(), case_.fluids.gravity);
  const double change = (a - last_acceleration_).norm() / scale;
  last_acceleration_ = a;
  return change;
}

void BodyMotion::commit() { body_->commit(); }

std::array<bool, 6> BodyMotion::response_motions(bool is_2d) const {
  std::array<bool, 6> motions{};
  const bodies::RigidBodySettings& s = body_->settings();
  if (s.mode != bodies::MotionMode::free) return motions;
  for (double m : s.added_mass)
    if (m > 0) return motions;  // the case's added_mass overrides the computed response
  // Free translations are along inertial axes, free rotations about body axes: a grid axis is
  // needed when one of them has a component along it.
  const Eigen::Matrix3d q = body_->grid_pose(body_->trial()).rotation.toRotationMatrix();  // grid -> inertial
  const Eigen::Matrix3d r0 = attitude0_.toRotationMatrix();                              // body -> grid
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) {
      if (s.free_dofs[bodies::surge + d] && std::abs(q(d, a)) > 1e-12) motions[a] = true;
      if (s.free_dofs[bodies::roll + d] && std::abs(r0(a, d)) > 1e-12) motions[3 + a] = true;
    }
  // A 2D grid has one cell in y: no motion along y, no rotation about x or z.
  if (is_2d) motions[1] = motions[3] = motions[5] = false;
  return motions;
}

void BodyMotion::set_fluid_response(const double response[6][6]) {
  // Grid axes -> the integrator's: forces and translations inertial (the grid's end-of-step
  // rotation), moments and rotations in body axes (R0^T); K_int = T K_grid T^T, per metre of span in 2D.
  Eigen::Matrix<double, 6, 6> t = Eigen::Matrix<double, 6, 6>::Zero(), k;
  t.topLeftCorner<3, 3>() = body_->grid_pose(body_->trial()).rotation.toRotationMatrix();
  t.bottomRightCorner<3, 3>() = attitude0_.toRotationMatrix().transpose();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) k(r, c) = response[r][c] / span_;
  body_->set_fluid_response(t * k * t.transpose());
}

Frame BodyMotion::frame(bool trial) const {
  const bodies::RigidBodyState& s = state(trial);
  const bodies::FramePose p = body_->grid_pose(s);
  // Angular velocity in inertial axes, then in grid axes.
  const Eigen::Vector3d omega_inertial = s.attitude * s.angular_velocity;
  const Eigen::Vector3d omega_grid = p.rotation.conjugate() * omega_inertial;
  // Velocity of the grid origin: v_cm + omega x (origin - x_cm), in grid axes.
  const Eigen::Vector3d v_origin = s.velocity + omega_inertial.cross(p.position - s.position);
  const Eigen::Vector3d v_grid = p.rotation.conjugate() * v_origin;
  Frame f;
  for (int a = 0; a < 3; ++a) {
    f.velocity[a] = v_grid[a];
    f.angular_velocity[a] = omega_grid[a];
  }
  return f;
}

void BodyMotion::gravity(bool trial, Real g[3]) const {
  const Eigen::Quaterniond q = body_->grid_pose(state(trial)).rotation;
  const Eigen::Vector3d gg = q.conjugate() * Eigen::Vector3d(0, 0, -case_.fluids.gravity);
  for (int a = 0; a < 3; ++a) g[a] = gg[a];
}

void BodyMotion::pose(bool trial, double rotation[3][3], double position[3]) const {
  const bodies::FramePose p = body_->grid_pose(state(trial));
  const Eigen::Matrix3d r = p.rotation.toRotationMatrix();
  for (int a = 0; a < 3; ++a) {
    position[a] = p.position[a];
    for (int b = 0; b < 3; ++b) rotation[a][b] = r(a, b);
  }
}

Pose BodyMotion::grid_pose() const {
  const bodies::FramePose p = body_->grid_pose(body_->state());
  Pose out;
  for (int a = 0; a < 3; ++a) out.position[a] = p.position[a];
  out.quaternion[0] = p.rotation.w();
  out.quaternion[1] = p.rotation.x();
  out.quaternion[2] = p.rotation.y();
  out.quaternion[3] = p.rotation.z();
  return out;
}

double BodyMotion::lowest_point_height() const {
  if (surface_points_.empty()) return std::nan("");
  const bodies::FramePose p = body_->grid_pose(body_->state());
  double lowest = 1e300;
  for (const auto& r : surface_points_) {
    const Eigen::Vector3d x = p.position + p.rotation * Eigen::Vector3d(r[0], r[1], r[2]);
    lowest = std::min(lowest, x[2]);
  }
  return lowest - case_.water.level.value_or(0.0);
}

}  // namespace plunge::solver
