#include "solver/simulation.hpp"

#include "solver/printable.hpp"

#include "kernels/initial_fields.hpp"
#include "kernels/projection.hpp"
#include "kernels/vof.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace plunge::solver {

namespace fs = std::filesystem;

namespace {
// "N cut cells, M solid, K small[, D divided]", for the case check and the run's log.
std::string cut_cell_summary(const bodies::CutCellGeometry& geo) {
  std::string s = std::to_string(geo.cut_cells) + " cut cells, " + std::to_string(geo.solid_cells) + " solid, " +
                  std::to_string(geo.small_cells) + " small";
  if (geo.divided_cells > 0)
    s += ", " + std::to_string(geo.divided_cells) + " divided by a thin part of the body (each keeps its largest fluid part)";
  return s;
}
}  // namespace

Simulation::Simulation(const Case& c)
    : case_(c), grid_(c.axis[0], c.axis[1], c.axis[2]), fields_(grid_, c.turbulence.model == TurbulenceModel::k_omega) {}

CaseCheck Simulation::check(const Case& c) {
  CaseCheck r;
  r.memory = estimate_memory(c);
  const Grid grid(c.axis[0], c.axis[1], c.axis[2]);  // the 1-D metric only
  if (c.body.type == BodyType::none && c.motion.mode == MotionMode::fixed) return r;
  // The body's checks need its cut cells: one cell and one face field (4 doubles a cell of the
  // run's ~75), and an STL body's lattice. When even that would not fit, say so rather than swap.
  const MemoryEstimate& m = r.memory;
  double geometry = 8 * 4 * m.padded_cells;
  if (c.body.type == BodyType::stl) geometry += 8 * 2 * 8 * m.padded_cells;
  const double physical = physical_memory_bytes();
  if (physical > 0 && geometry > physical / 2) {
    r.body = "not checked: its geometry fields alone would take " + format_bytes(geometry);
    return r;
  }
  const CellField fluid_fraction = grid.make_cell_field("check::fluid_fraction");
  const FaceField aperture = grid.make_face_field("check::aperture");
  const BodyMotion body(grid, c, fluid_fraction, aperture);
  r.body_checked = true;
  std::ostringstream s;
  const auto& geo = body.geometry();
  s << to_string(c.body.type) << ": " << cut_cell_summary(geo) << "; volume " << geo.body_volume / body.span()
    << (grid.is_2d() ? " m^2" : " m^3");
  if (!body.probe_names().empty()) s << "; probes on the surface: " << body.probe_names().size();
  r.body = s.str();
  return r;
}

void Simulation::initialise() {
  ProfilingRegion region("plunge::initialise");
  Kokkos::View<kernels::WaterBoxDevice*, MemSpace> boxes("init::water_boxes", case_.water.boxes.size());
  auto host_boxes = Kokkos::create_mirror_view(boxes);
  for (size_t b = 0; b < case_.water.boxes.size(); ++b)
    for (int d = 0; d < 3; ++d) {
      host_boxes(b).lo[d] = case_.water.boxes[b].lo[d];
      host_boxes(b).hi[d] = case_.water.boxes[b].hi[d];
    }
  Kokkos::deep_copy(boxes, host_boxes);
  const bool has_level = case_.water.level.has_value();
  const Real level = has_level ? *case_.water.level : 0.0;
  kernels::initial_water_fraction(grid_.range(Range::interior), grid_.metric(), fields_.alpha, has_level, level, boxes);
  flow_ = std::make_unique<FlowSolver>(grid_, case_, fields_);
  if (case_.body.type != BodyType::none || case_.motion.mode != MotionMode::fixed) {
    body_ = std::make_unique<BodyMotion>(grid_, case_, fields_);
    kernels::remove_water_in_solid(grid_.range(Range::with_ghosts), fields_.alpha, fields_.fluid_fraction);
    const CellField vof_fraction =
        body_->geometry().vof_fraction.data() ? body_->geometry().vof_fraction : fields_.fluid_fraction;
    flow_->set_body(body_->embedded(), vof_fraction, body_.get());
    flow_->set_cut_centroids(body_->geometry().centroids);
    pose_ = body_->grid_pose();
  }
  flow_->initialise();
  time_ = 0;
  step_ = 0;
}

double Simulation::water_volume() const {
  // The VOF's own measure (alpha times the fluid part of each cell), so that the history's
  // volume and the VOF's mass error count the same water.
  return kernels::water_volume(grid_.range(Range::interior), grid_.metric(), fields_.alpha, fields_.fluid_fraction);
}

GuardLimits Simulation::guard_limits() const {
  GuardLimits g;
  g.outer_tolerance = case_.solver.outer_tolerance;
  g.adaptive = case_.time.adaptive;
  g.dt_min = case_.time.dt_min;
  g.gravity = case_.fluids.gravity;
  const bool free_body = body_ && case_.motion.mode == MotionMode::free;
  g.max_acceleration = free_body ? case_.body.max_acceleration : 0;
  g.watch_outer_residual = free_body;
  return g;
}

std::string Simulation::speed_cause(const FlowSolver::SpeedMaxima& m) const {
  const SolverControl& sc = case_.solver;
  // A non-finite field is reported as such (non_finite_field), not here.
  const bool air = sc.max_air_speed > 0 && m.air > sc.max_air_speed && std::isfinite(m.air);
  const bool water = sc.max_water_speed > 0 && m.water > sc.max_water_speed && std::isfinite(m.water);
  if (!air && !water) return "";
  const double speed = air ? m.air : m.water, limit = air ? sc.max_air_speed : sc.max_water_speed;
  const double* at = air ? m.air_position : m.water_position;
  std::ostringstream why;
  why << "Mach number: the " << (air ? "air" : "water") << " moves at " << speed << " m/s in the cell at (" << at[0]
      << ", " << at[1] << ", " << at[2] << ") m of the grid, above [solver] "
      << (air ? "max_air_speed" : "max_water_speed") << " = " << limit
      << " m/s (" << (air ? "Mach 3" : "Mach 0.3") << " with the defaults): most likely a numerical runaway, "
         "most often in cut cells a small fraction of a cell thick or in cells stretched far from square there; "
         "refine or even out the cells around that point, or raise the limit if the speed is real";
  return why.str();
}

void Simulation::warn_air_speed(std::ostream& log, const FlowSolver::SpeedMaxima& m, bool last) {
  const double limit = case_.solver.warn_air_speed;
  if (limit <= 0) return;
  AirSpell& a = air_spell_;
  const bool above = m.air > limit && std::isfinite(m.air);
  if (above) {
    if (!a.above) {
      a = AirSpell();
      a.above = true;
      a.first_step = step_;
      log << "  warning: step " << step_ << ", t = " << time_ << " s: the air moves at " << m.air
          << " m/s at (" << m.air_position[0] << ", " << m.air_position[1] << ", " << m.air_position[2]
          << ") m of the grid, above warn_air_speed = " << limit
          << " m/s (Mach 0.3): an incompressible model is rough there (air squeezed between the body and the water "
             "goes this fast in it; a numerical runaway keeps growing and is stopped at max_air_speed)\n";
    }
    ++a.steps;
    if (m.air > a.peak) {
      a.peak = m.air;
      a.peak_step = step_;
      for (int d = 0; d < 3; ++d) a.position[d] = m.air_position[d];
    }
  }
  if (a.above && (!above || last)) {
    log << "  warning: the air was above warn_air_speed for " << a.steps << " steps from step " << a.first_step
        << (above ? " (to the end)" : "") << ", at most " << a.peak << " m/s at step " << a.peak_step << " at ("
        << a.position[0] << ", " << a.position[1] << ", " << a.position[2] << ") m of the grid\n";
    a.above = false;
  }
}

GuardSample Simulation::guard_sample(const StepStats& st, double dt, double t_new) const {
  GuardSample g;
  g.step = step_ + 1;
  g.time = t_new;
  g.dt = dt;
  g.outer_residual = st.outer_residual;
  g.pressure_converged = st.pressure_converged;
  if (body_ && case_.motion.mode == MotionMode::free) {
    // Translation plus rotation times the radius of gyration of the free rotations: one
    // acceleration scale [m/s^2] (a locked axis's moment of inertia is often a placeholder).
    const bodies::RigidBody& b = body_->rigid_body();
    double inertia = 0;
    for (int d = 0; d < 3; ++d)
      if (b.settings().free_dofs[bodies::roll + d]) inertia = std::max(inertia, b.settings().inertia[d]);
    const double gyration = std::sqrt(inertia / b.settings().mass);
    g.acceleration = b.state().acceleration.norm() + gyration * b.state().angular_acceleration.norm();
  }
  return g;
}

double Simulation::next_dt(double dt) const {
  const TimeControl& tc = case_.time;
  if (!tc.adaptive) return tc.dt;
  // Aim at the Courant bound, growing by at most 20% a step so BDF2 stays smooth.
  const double co = flow_->max_courant(dt, tc.courant_water_only);
  double target = co > 0 ? dt * tc.max_courant / co : tc.dt_max;
  if (tc.courant_water_only) {
    // The air still bounds the step, more loosely: at an air Courant number of 0.9 the SIMPLE
    // loop of the 0.5 mm wedge (3 outer iterations) diverged 13 steps later (docs/validation.md).
    const double co_all = flow_->max_courant(dt, false);
    if (co_all > 0) target = std::min(target, dt * tc.max_air_courant / co_all);
  }
  target = std::min(target, 1.2 * dt);
  return std::clamp(target, tc.dt_min, tc.dt_max);
}

namespace {
// The first field with a non-finite value, or an empty string.
std::string non_finite_field(const Grid& grid, const FlowFields& f) {
  const IndexBox cells = grid.range(Range::interior);
  if (kernels::count_non_finite(cells, f.alpha)) return "alpha";
  if (kernels::count_non_finite(cells, f.pressure)) return "p";
  const char* names[3] = {"velocity_x", "velocity_y", "velocity_z"};
  for (int c = 0; c < 3; ++c)
    if (kernels::count_non_finite(grid.faces(c), f.velocity[c])) return names[c];
  return "";
}
}  // namespace

namespace {
// The body's history quantities, inertial frame, loads per metre of span in 2D. Without a body
// they are zero and the attitude is the identity.
struct BodyHistory {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of mass [m]
  double roll = 0, theta = 0, yaw = 0;                 // [deg], see history_row
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> inertial
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero(), angular_acceleration = Eigen::Vector3d::Zero();
  double force[3] = {0, 0, 0}, moment[3] = {0, 0, 0};  // pressure plus viscous, about the centre of mass
  double viscous_force[3] = {0, 0, 0}, viscous_moment[3] = {0, 0, 0};
  double z_low = 0;
};

BodyHistory body_history(const BodyMotion& body, const StepStats& st) {
  BodyHistory h;
  const auto& s = body.rigid_body().state();
  h.position = s.position;
  h.attitude = s.attitude;
  // Euler angles of the z-y-x sequence, attitude = Rz(yaw) Ry(-theta) Rx(roll): roll and yaw are
  // right-handed angles about x and z; theta is the nose-up pitch, minus the angle about y
  // (bodies/rigid_body.hpp), asin of the nose's z component as bodies::pitch_deg says.
  const Eigen::Matrix3d r = s.attitude.toRotationMatrix();
  const double deg = 180 / 3.14159265358979323846;
  h.roll = std::atan2(r(2, 1), r(2, 2)) * deg;
  h.theta = bodies::pitch_deg(s.attitude);
  h.yaw = std::atan2(r(1, 0), r(0, 0)) * deg;
  h.velocity = s.velocity;
  h.acceleration = s.acceleration;
  h.angular_velocity = s.attitude * s.angular_velocity;  // body axes -> inertial
  // d/dt (q w_body) = q dw_body/dt, since w x w = 0.
  h.angular_acceleration = s.attitude * s.angular_acceleration;
  const double span = body.span();
  double rotation[3][3], position[3];
  body.pose(false, rotation, position);
  // Loads in inertial axes (grid axes rotated by the grid's attitude).
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      h.force[a] += rotation[a][b] * st.loads.force[b] / span;
      h.moment[a] += rotation[a][b] * st.loads.moment[b] / span;
      h.viscous_force[a] += rotation[a][b] * st.viscous_loads.force[b] / span;
      h.viscous_moment[a] += rotation[a][b] * st.viscous_loads.moment[b] / span;
    }
  h.z_low = body.lowest_point_height();
  return h;
}
}  // namespace

std::string Simulation::peak_dir(const std::string& run_dir) const {
  return (fs::path(run_dir) / ("peak_" + case_.output.snapshot_at_peak)).string();
}

void Simulation::track_peak(const StepStats& st) {
  const std::string& q = case_.output.snapshot_at_peak;
  // From the first water contact: the impact's peak, not a start-up transient in the air.
  if (q.empty() || !body_ || std::isnan(contact_time_)) return;
  const BodyHistory h = body_history(*body_, st);
  const int axis = q[2] - 'x';
  const double value = std::abs(q[0] == 'a' ? h.acceleration[axis] : h.force[axis]);
  if (loop_.peak_step >= 0 && !(value > loop_.peak_value)) return;
  loop_.peak_value = value;
  loop_.peak_time = time_;
  loop_.peak_step = step_;
  if (!peak_fields_) peak_fields_ = std::make_unique<FlowFields>(grid_, fields_.turbulent());
  const auto from_cells = fields_.cell_fields(), to_cells = peak_fields_->cell_fields();
  for (size_t m = 0; m < from_cells.size(); ++m) Kokkos::deep_copy(to_cells[m].view, from_cells[m].view);
  const auto from_faces = fields_.face_fields(), to_faces = peak_fields_->face_fields();
  for (size_t m = 0; m < from_faces.size(); ++m)
    for (int d = 0; d < 3; ++d) Kokkos::deep_copy(to_faces[m].view[d], from_faces[m].view[d]);
  peak_pose_ = pose_;
}

void Simulation::flush_peak(const std::string& run_dir) {
  if (run_dir.empty() || !peak_fields_ || loop_.peak_step <= peak_written_) return;
  const std::string dir = peak_dir(run_dir);
  fs::remove_all(dir);
  SnapshotWriter(dir, case_.output.inertial_frame).write(grid_, *peak_fields_, loop_.peak_time, loop_.peak_step, peak_pose_);
  peak_written_ = loop_.peak_step;
}

HistoryRow Simulation::history_row(const StepStats& st, double dt, double volume) const {
  // Every column's name, unit and value together: the header is the first row's names
  // (docs/case_schema.md lists them). Names of the quantities plunge wrote before stay as they
  // were; the wall-time columns start with wall_ so that comparisons can leave them out.
  const BodyHistory b = body_ ? body_history(*body_, st) : BodyHistory();
  const char* axis[3] = {"x", "y", "z"};
  HistoryRow row;
  row.add("t", "s", time_);
  for (int a = 0; a < 3; ++a) row.add(axis[a], "m", b.position[a]);
  row.add("roll", "deg", b.roll).add("theta", "deg", b.theta).add("yaw", "deg", b.yaw);
  row.add("qw", "-", b.attitude.w()).add("qx", "-", b.attitude.x()).add("qy", "-", b.attitude.y());
  row.add("qz", "-", b.attitude.z());
  for (int a = 0; a < 3; ++a) row.add(std::string("v") + axis[a], "m/s", b.velocity[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("w") + axis[a], "rad/s", b.angular_velocity[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("a") + axis[a], "m/s2", b.acceleration[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("w") + axis[a] + "_dot", "rad/s2", b.angular_acceleration[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("F") + axis[a], "N", b.force[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("M") + axis[a], "N.m", b.moment[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("F") + axis[a] + "_pressure", "N", b.force[a] - b.viscous_force[a]);
  for (int a = 0; a < 3; ++a)
    row.add(std::string("M") + axis[a] + "_pressure", "N.m", b.moment[a] - b.viscous_moment[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("F") + axis[a] + "_viscous", "N", b.viscous_force[a]);
  for (int a = 0; a < 3; ++a) row.add(std::string("M") + axis[a] + "_viscous", "N.m", b.viscous_moment[a]);
  row.add("z_low", "m", b.z_low);
  row.add("step", "-", double(step_))
      .add("dt", "s", dt)
      .add("water_volume", "m^3", volume)
      .add("mass_error", "-", st.relative_mass_error)
      .add("courant", "-", st.flow_courant)
      .add("interface_courant", "-", st.interface_courant)
      .add("vof_substeps", "-", double(st.vof_substeps))
      .add("outer_iterations", "-", double(st.outer_iterations))
      .add("outer_residual", "-", st.outer_residual)
      .add("body_residual", "-", st.body_residual)
      .add("pressure_iterations", "-", double(st.pressure_iterations))
      .add("pressure_residual", "-", st.pressure_residual)
      .add("response_solves", "-", double(st.response_solves))
      .add("response_iterations", "-", double(st.response_iterations))
      .add("continuity_residual", "-", st.continuity_residual)
      .add("wall_pressure_seconds", "s", st.pressure_seconds)
      .add("wall_step_seconds", "s", st.step_seconds);
  if (fields_.turbulent()) {
    // The k-omega phase (solver/turbulence.hpp): the columns are there from the first row on.
    const TurbulenceStats& t = st.turbulence;
    row.add("mu_t_ratio_water_max", "-", t.max_ratio_water)
        .add("mu_t_ratio_max", "-", t.max_ratio)
        .add("turbulence_passes", "-", double(t.passes))
        .add("turbulence_limited_cells", "-", double(t.limited_cells))
        .add("turbulence_floored_cells", "-", double(t.floored_cells))
        .add("y_plus_max", "-", t.y_plus_max)
        .add("y_plus_mean", "-", t.y_plus_mean)
        .add("wall_turbulence_seconds", "s", t.seconds);
  }
  if (body_) {
    const std::vector<double> probes = body_->probe_pressures(fields_.pressure);
    for (size_t n = 0; n < probes.size(); ++n) row.add("p_" + body_->probe_names()[n], "Pa", probes[n]);
  }
  return row;
}

namespace {
// Test hooks of the restart tests (tests/unit/test_restart.cpp), which need a kill at a known
// point: the process kills itself with SIGKILL once step PLUNGE_TEST_KILL_AFTER_STEP has written
// its output, or inside the checkpoint write of step PLUNGE_TEST_KILL_IN_CHECKPOINT (its
// temporary file complete, not yet renamed). Unset: never.
long test_kill_step(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::atol(v) : -1;
}
void kill_self() { std::raise(SIGKILL); }

std::string joined(const std::vector<std::string>& keys) {
  std::string out;
  for (size_t n = 0; n < keys.size(); ++n) out += (n ? ", " : "") + keys[n];
  return out;
}

const char* outlet_held_name = "outlet_pressure_held";
const char* tke_old_name = "tke_old";      // k^{n-1}, BDF2's history of k
const char* omega_old_name = "omega_old";  // omega^{n-1}
std::string response_name(int j) { return "response_potential_" + std::to_string(j); }
}  // namespace

CheckpointMeta Simulation::checkpoint_meta(const History* history, const SnapshotWriter* snapshots) const {
  CheckpointMeta m;
  m.time = time_;
  m.step = step_;
  m.dt = loop_.dt;
  m.pose = pose_;
  m.loop = loop_;
  m.contact_time = contact_time_;
  m.case_text = case_.text;
  m.continuity_frame = flow_->continuity_frame();
  m.extra_faces.push_back({outlet_held_name, flow_->outlet_pressure_held(), "Pa"});
  for (int j = 0; j < 6; ++j)
    if (flow_->response_potential(j).data()) m.extra_cells.push_back({response_name(j), flow_->response_potential(j), "-"});
  if (const KOmegaModel* t = flow_->turbulence()) {
    m.extra_cells.push_back({tke_old_name, t->tke_old(), "m^2/s^2"});
    m.extra_cells.push_back({omega_old_name, t->omega_old(), "1/s"});
  }
  if (body_) {
    m.has_body = true;
    m.body = body_->rigid_body().memory();
  }
  if (history) {
    m.history_columns = history->columns();
    m.history_rows = history->row_values();
  }
  if (snapshots) m.snapshots = snapshots->entries();
  return m;
}

void Simulation::write_checkpoint_file(const std::string& run_dir, const History* history,
                                       const SnapshotWriter* snapshots) const {
  // The history's files first: after a crash the checkpoint never holds rows the CSV lacks.
  if (history) {
    history->sync();
    history->write_hdf5();
  }
  const bool kill = step_ == test_kill_step("PLUNGE_TEST_KILL_IN_CHECKPOINT");
  write_checkpoint((fs::path(run_dir) / "checkpoint.h5").string(), grid_, fields_, checkpoint_meta(history, snapshots),
                   kill ? &kill_self : nullptr);
}

CheckpointMeta Simulation::restore(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / "checkpoint.h5").string();
  if (!fs::exists(path))
    throw std::runtime_error(path + ": no checkpoint to restart from (a run writes one every checkpoint_interval)");
  std::vector<FlowFields::NamedCell> cells;
  if (body_) {
    const std::array<bool, 6> motions = body_->response_motions(grid_.is_2d());
    for (int j = 0; j < 6; ++j)
      if (motions[j]) cells.push_back({response_name(j), flow_->response_potential_storage(j), "-"});
  }
  if (const KOmegaModel* t = flow_->turbulence()) {
    cells.push_back({tke_old_name, t->tke_old(), "m^2/s^2"});
    cells.push_back({omega_old_name, t->omega_old(), "1/s"});
  }
  const std::vector<FlowFields::NamedFace> faces{{outlet_held_name, flow_->outlet_pressure_held(), "Pa"}};
  // The case first: a changed grid would otherwise be reported as a mismatched field.
  const std::vector<std::string> changed = changed_case_keys(checkpoint_case_text(path), case_.text, case_.source);
  if (!changed.empty())
    throw std::runtime_error(case_.source + ": cannot restart from " + path + ": the case differs from the one it was "
                             "written with in " + joined(changed) +
                             " (a restart may change only [time] end and max_steps, and [output])");
  CheckpointMeta m = read_checkpoint(path, grid_, fields_, cells, faces);
  if (m.has_body != bool(body_)) throw std::runtime_error(path + ": the checkpoint's body does not match the case's");
  time_ = m.time;
  step_ = m.step;
  pose_ = m.pose;
  loop_ = m.loop;
  contact_time_ = m.contact_time;
  flow_->set_continuity_frame(m.continuity_frame);
  if (body_) body_->restore(m.body);
  flow_->restored();
  peak_written_ = loop_.peak_step;  // flushed with that checkpoint
  // Output keys or the end time may have changed: an output schedule that the old case set
  // goes on; one that the new case sets starts at the next multiple of its interval.
  const std::vector<std::string> all = changed_case_keys(m.case_text, case_.text, case_.source, true);
  if (std::find_if(all.begin(), all.end(), [](const std::string& k) { return k.rfind("output.", 0) == 0 || k == "time.end"; }) !=
      all.end()) {
    const auto next = [&](double interval) {
      return interval > 0 ? (std::floor(time_ / interval * (1 + 1e-12)) + 1) * interval : case_.time.end * 2;
    };
    loop_.next_snapshot = next(case_.output.snapshot_interval);
    loop_.next_checkpoint = next(checkpoint_interval(case_.output, case_.time.end));
  }
  return m;
}

void Simulation::run(const std::string& run_dir, std::ostream& log, const Observer& observer, bool restart) {
  const auto start = std::chrono::steady_clock::now();
  const bool write = !run_dir.empty();
  if (restart && !write) throw std::logic_error("Simulation::run: a restart needs the run folder");
  const TimeControl& tc = case_.time;
  log << "plunge: case " << case_.name << " (" << case_.source << ")\n"
      << "  grid " << grid_.cells(0) << " x " << grid_.cells(1) << " x " << grid_.cells(2) << " = "
      << grid_.interior_cells() << " cells" << (grid_.is_2d() ? " (2D: one cell in y, per metre of span)" : "")
      << "\n  domain [" << grid_.nodes(0).front() << ", " << grid_.nodes(0).back() << "] x ["
      << grid_.nodes(1).front() << ", " << grid_.nodes(1).back() << "] x [" << grid_.nodes(2).front() << ", "
      << grid_.nodes(2).back() << "] m, end time " << tc.end << " s\n"
      << "  Kokkos " << ExecSpace::name() << ", concurrency " << ExecSpace().concurrency() << "\n";
  if (restart && !fs::exists(fs::path(run_dir) / "checkpoint.h5"))
    throw std::runtime_error((fs::path(run_dir) / "checkpoint.h5").string() +
                             ": no checkpoint to restart from (a run writes one every checkpoint_interval)");
  // The body's checks (inside the grid, the probes on it, the STL file) come before the run
  // folder exists: a case refused there leaves nothing behind.
  initialise();
  std::unique_ptr<RunLock> lock;
  if (write) {
    fs::create_directories(run_dir);
    lock = std::make_unique<RunLock>(run_dir);
    // The case beside its results: `plunge analyze` reads the body's geometry and mass from it.
    const fs::path copy = fs::path(run_dir) / "case.toml", tmp = fs::path(run_dir) / "case.toml.tmp";
    {
      std::ofstream out(tmp);
      out << case_.text;
      if (!out) throw std::runtime_error(tmp.string() + ": cannot write the case's copy");
    }
    fs::rename(tmp, copy);
  }
  const double volume0 = water_volume();

  if (body_) {
    const auto& geo = body_->geometry();
    log << "  body " << to_string(case_.body.type) << ": " << cut_cell_summary(geo) << "; volume "
        << geo.body_volume / body_->span()
        << (grid_.is_2d() ? " m^2" : " m^3") << "; motion " << to_string(case_.motion.mode) << "\n";
    const PressureSolveStats& ip = flow_->initial_projection_stats();
    if (!restart)
      log << "  initial flow around the moving body: one projection, " << ip.iterations
          << " pressure iterations, residual " << ip.relative_residual << (ip.converged ? "" : " (NOT converged)") << "\n";
  }
  const double checkpoint_every = checkpoint_interval(case_.output, tc.end);
  std::unique_ptr<History> history;
  std::unique_ptr<SnapshotWriter> snapshots;
  if (restart) {
    const CheckpointMeta m = restore(run_dir);
    const int removed = remove_output_after(run_dir, step_);
    history = std::make_unique<History>(run_dir, m.history_columns, m.history_rows);
    history->write_hdf5();
    snapshots = std::make_unique<SnapshotWriter>(run_dir, case_.output.inertial_frame);
    snapshots->restore(grid_, fields_, m.snapshots);
    log << "  restarted from " << (fs::path(run_dir) / "checkpoint.h5").string() << " at step " << step_ << ", t = "
        << time_ << " s (" << history->rows() << " history rows, " << m.snapshots.size() << " snapshots"
        << (removed ? ", " + std::to_string(removed) + " files written after it removed" : "") << ")\n";
  } else {
    loop_ = LoopState();
    loop_.dt = loop_.dt_previous = tc.dt;
    loop_.next_snapshot = case_.output.snapshot_interval > 0 ? case_.output.snapshot_interval : tc.end * 2;
    loop_.next_checkpoint = checkpoint_every > 0 ? checkpoint_every : tc.end * 2;
    if (write) {
      if (!case_.output.snapshot_at_peak.empty()) fs::remove_all(peak_dir(run_dir));
      const int removed = remove_earlier_output(run_dir);
      if (removed) log << "  removed " << removed << " files of an earlier run in " << run_dir << "\n";
      history = std::make_unique<History>(run_dir);
      history->append(history_row(StepStats(), 0, volume0));
      history->write_hdf5();
      snapshots = std::make_unique<SnapshotWriter>(run_dir, case_.output.inertial_frame);
      snapshots->write(grid_, fields_, time_, step_, pose_);
    }
  }
  const long kill_after = test_kill_step("PLUNGE_TEST_KILL_AFTER_STEP");

  DivergenceGuard guard(guard_limits());
  guard.restore(loop_.guard);
  double& dt = loop_.dt;
  auto last_print = std::chrono::steady_clock::now() - std::chrono::hours(1);
  const double time_at_start = time_;
  const long step_at_start = step_;
  StepStats st;
  const double t_eps = 1e-12 * tc.end;
  // [time] end_at_depth: the body's lowest point that far below the water ends the run.
  const auto deep_enough = [&] { return tc.end_at_depth && body_ && body_->lowest_point_height() <= -*tc.end_at_depth; };
  const SolverControl& limits = case_.solver;
  const bool watch_speeds = limits.max_air_speed > 0 || limits.max_water_speed > 0 || limits.warn_air_speed > 0;
  while (time_ < tc.end - t_eps && (tc.max_steps == 0 || step_ < tc.max_steps) && !deep_enough()) {
    if (step_ > 0) dt = next_dt(dt);
    dt = std::min(dt, tc.end - time_);
    const auto step_start = std::chrono::steady_clock::now();
    st = flow_->step(dt, loop_.dt_previous, step_ == 0);
    Kokkos::fence();
    st.step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
    const double t_new = time_ + dt;

    // Divergence guard. The coupling's symptoms come first (a diverging body drives the fields to
    // a Courant number or a NaN a few steps later, which would hide the cause). Nothing of a step
    // with non-finite fields or a runaway Courant number is written; a finite step that ends a
    // symptom's streak is kept, written, and then stops the run.
    std::string cause = guard.check(guard_sample(st, dt, t_new));
    loop_.guard = guard.state();
    const FlowSolver::SpeedMaxima speeds = watch_speeds ? flow_->max_speeds() : FlowSolver::SpeedMaxima();
    if (cause.empty()) cause = speed_cause(speeds);
    const std::string bad = non_finite_field(grid_, fields_);
    std::ostringstream state;
    if (!bad.empty())
      state << "field " << bad << " is not finite";
    else if (st.flow_courant > case_.solver.max_courant_abort)
      state << "Courant number: field velocity reaches " << st.flow_courant << ", above max_courant_abort = "
            << case_.solver.max_courant_abort;
    const bool keep = state.str().empty();
    if (cause.empty()) cause = state.str();
    if (!cause.empty() && !keep) {
      if (history) history->write_hdf5();
      std::ostringstream msg;
      msg << "run diverged at step " << step_ + 1 << ", t = " << t_new << " s (dt = " << dt << " s): " << cause;
      if (cause != state.str()) msg << " (and then " << state.str() << ")";
      msg << "; the output up to step " << step_ << " (t = " << time_ << " s) is kept"
          << (write ? " in " + run_dir : "") << "."
          << (cause == state.str() ? " Try a smaller dt or max_courant." : "");
      throw DivergenceError(msg.str());
    }
    time_ = t_new;
    ++step_;
    loop_.dt_previous = dt;
    if (body_) pose_ = body_->grid_pose();
    if (body_ && std::isnan(contact_time_) && body_->lowest_point_height() <= 0) {  // NaN without a body: never
      contact_time_ = time_;
      log << "  first water contact at step " << step_ << ", t = " << time_ << " s\n";
    }
    const double volume = water_volume();
    if (observer) observer(*this, st);

    if (history && step_ % case_.output.history_interval == 0) {
      history->append(history_row(st, dt, volume));
    }
    track_peak(st);
    warn_air_speed(log, speeds, !(time_ < tc.end - t_eps) || (tc.max_steps > 0 && step_ >= tc.max_steps) || deep_enough());
    if (!cause.empty()) {
      // The step is finite: its fields are the last good ones, written (with a checkpoint of
      // them) before the stop.
      if (history) {
        if (step_ % case_.output.history_interval != 0) history->append(history_row(st, dt, volume));
        history->write_hdf5();
      }
      if (snapshots) snapshots->write(grid_, fields_, time_, step_, pose_);
      if (write) {
        flush_peak(run_dir);
        write_checkpoint_file(run_dir, history.get(), snapshots.get());
      }
      std::ostringstream msg;
      msg << "run stopped at step " << step_ << ", t = " << time_ << " s (dt = " << dt << " s): " << cause
          << (write ? "; the history, the fields and a checkpoint of this step are in " + run_dir : "");
      throw DivergenceError(msg.str());
    }
    const bool last = !(time_ < tc.end - t_eps) || (tc.max_steps > 0 && step_ >= tc.max_steps) || deep_enough();
    if (snapshots && (time_ >= loop_.next_snapshot - t_eps || last)) {
      snapshots->write(grid_, fields_, time_, step_, pose_);
      history->write_hdf5();
      while (loop_.next_snapshot <= time_ + t_eps) loop_.next_snapshot += case_.output.snapshot_interval;
    }
    if (write && (time_ >= loop_.next_checkpoint - t_eps || last)) {
      while (loop_.next_checkpoint <= time_ + t_eps) loop_.next_checkpoint += checkpoint_every;
      flush_peak(run_dir);
      write_checkpoint_file(run_dir, history.get(), snapshots.get());
    }
    if (step_ == kill_after) kill_self();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print > std::chrono::seconds(2) || last) {
      last_print = now;
      const double wall = std::chrono::duration<double>(now - start).count();
      double remaining = tc.end - time_;
      if (tc.end_at_depth && body_) {
        // The run ends at a depth: the time left at the body's present downward speed.
        const double down = -body_->rigid_body().state().velocity[2];
        const double to_go = *tc.end_at_depth + body_->lowest_point_height();
        if (down > 0) remaining = std::min(remaining, std::max(to_go, 0.0) / down);
      }
      const double eta = wall / (time_ - time_at_start) * remaining;
      char line[320];
      std::snprintf(line, sizeof line,
                    "  step %6ld  t %.5e s  dt %.3e s  Co %.3f  Co_if %.3f (%d sub)  outer %d (%.1e)  p_iter %d  "
                    "mass_err %.1e  ETA %s\n",
                    step_, time_, dt, st.flow_courant, st.interface_courant, st.vof_substeps, st.outer_iterations,
                    st.outer_residual, st.pressure_iterations, st.relative_mass_error, hms(eta).c_str());
      log << line << std::flush;
    }
    if (!st.pressure_converged)
      log << "  warning: step " << step_ << ": pressure solve stopped at relative residual " << st.pressure_residual
          << " (pressure_max_iterations reached)\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (history) history->write_hdf5();
  if (deep_enough())
    log << "  the body's lowest point is " << -body_->lowest_point_height() << " m below the water: end_at_depth = "
        << *tc.end_at_depth << " m reached\n";
  log << "  done: " << step_ << " steps to t = " << time_ << " s in " << std::setprecision(3) << wall << " s wall, "
      << std::setprecision(3) << double(grid_.interior_cells()) * (step_ - step_at_start) / std::max(wall, 1e-9)
      << " cell updates/s\n";
  if (write) log << "  output in " << run_dir << ": fields.xmf (ParaView), history.csv, history.h5, checkpoint.h5\n";
  if (write && loop_.peak_step >= 0)
    log << "  peak of " << case_.output.snapshot_at_peak << ": " << loop_.peak_value << " at step " << loop_.peak_step
        << ", t = " << loop_.peak_time << " s, its fields in " << peak_dir(run_dir) << "/fields.xmf\n";
}

}  // namespace plunge::solver
