#include "solver/simulation.hpp"

#include "kernels/initial_fields.hpp"
#include "kernels/projection.hpp"
#include "kernels/vof.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace plunge::solver {

namespace fs = std::filesystem;

Simulation::Simulation(const Case& c)
    : case_(c), grid_(c.axis[0], c.axis[1], c.axis[2]), fields_(grid_) {}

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
std::string hms(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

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

std::vector<double> Simulation::history_row(const StepStats& st, double dt, double volume) const {
  // Body columns: centre of mass, inertial frame, per metre of span in 2D (zero without a body).
  double body[14] = {time_, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double viscous[3] = {0, 0, 0};
  if (body_) {
    const auto& s = body_->rigid_body().state();
    const Eigen::Vector3d w = s.attitude * s.angular_velocity;                 // inertial
    const Eigen::Vector3d wdot = s.attitude * s.angular_acceleration;
    const double span = body_->span();
    double rotation[3][3], position[3];
    body_->pose(false, rotation, position);
    // Loads in inertial axes (grid axes rotated by the grid's attitude).
    double f[3], m[3];
    for (int a = 0; a < 3; ++a) {
      f[a] = m[a] = viscous[a] = 0;
      for (int b = 0; b < 3; ++b) {
        f[a] += rotation[a][b] * st.loads.force[b] / span;
        m[a] += rotation[a][b] * st.loads.moment[b] / span;
        viscous[a] += rotation[a][b] * st.viscous_loads.force[b] / span;
      }
    }
    const double values[14] = {time_, s.position[0], s.position[2], bodies::pitch_deg(s.attitude), s.velocity[0],
                               s.velocity[2], s.acceleration[0], s.acceleration[2], w[1], wdot[1], f[0], f[2], m[1],
                               body_->lowest_point_height()};
    std::copy(values, values + 14, body);
  }
  std::vector<double> row(body, body + 14);
  const double solver_columns[] = {double(step_), dt, volume, st.relative_mass_error, st.flow_courant, st.interface_courant,
                                   double(st.vof_substeps), double(st.outer_iterations), st.outer_residual,
                                   double(st.pressure_iterations), st.pressure_residual, st.pressure_seconds,
                                   st.step_seconds, st.continuity_residual};
  row.insert(row.end(), std::begin(solver_columns), std::end(solver_columns));
  row.push_back(viscous[0]);
  row.push_back(viscous[2]);
  if (body_) {
    const std::vector<double> probes = body_->probe_pressures(fields_.pressure);
    row.insert(row.end(), probes.begin(), probes.end());
  }
  return row;
}

void Simulation::run(const std::string& run_dir, std::ostream& log, const Observer& observer) {
  const auto start = std::chrono::steady_clock::now();
  const bool write = !run_dir.empty();
  const TimeControl& tc = case_.time;
  log << "plunge: case " << case_.name << " (" << case_.source << ")\n"
      << "  grid " << grid_.cells(0) << " x " << grid_.cells(1) << " x " << grid_.cells(2) << " = "
      << grid_.interior_cells() << " cells" << (grid_.is_2d() ? " (2D: one cell in y, per metre of span)" : "")
      << "\n  domain [" << grid_.nodes(0).front() << ", " << grid_.nodes(0).back() << "] x ["
      << grid_.nodes(1).front() << ", " << grid_.nodes(1).back() << "] x [" << grid_.nodes(2).front() << ", "
      << grid_.nodes(2).back() << "] m, end time " << tc.end << " s\n"
      << "  Kokkos " << ExecSpace::name() << ", concurrency " << ExecSpace().concurrency() << "\n";
  initialise();
  const double volume0 = water_volume();

  if (body_) {
    const auto& geo = body_->geometry();
    log << "  body " << to_string(case_.body.type) << ": " << geo.cut_cells << " cut cells, " << geo.solid_cells
        << " solid, " << geo.small_cells << " small; volume " << geo.body_volume / body_->span()
        << (grid_.is_2d() ? " m^2" : " m^3") << "; motion " << to_string(case_.motion.mode) << "\n";
    const PressureSolveStats& ip = flow_->initial_projection_stats();
    log << "  initial flow around the moving body: one projection, " << ip.iterations << " pressure iterations, residual "
        << ip.relative_residual << (ip.converged ? "" : " (NOT converged)") << "\n";
  }
  std::unique_ptr<History> history;
  std::unique_ptr<SnapshotWriter> snapshots;
  if (write) {
    fs::create_directories(run_dir);
    std::vector<History::Column> columns{{"t", "s"},
                                              {"x", "m"},
                                              {"z", "m"},
                                              {"theta", "deg"},
                                              {"vx", "m/s"},
                                              {"vz", "m/s"},
                                              {"ax", "m/s2"},
                                              {"az", "m/s2"},
                                              {"wy", "rad/s"},
                                              {"wy_dot", "rad/s2"},
                                              {"Fx", "N"},
                                              {"Fz", "N"},
                                              {"My", "N.m"},
                                              {"z_low", "m"},
                                              {"step", "-"},
                                              {"dt", "s"},
                                              {"water_volume", "m^3"},
                                              {"mass_error", "-"},
                                              {"courant", "-"},
                                              {"interface_courant", "-"},
                                              {"vof_substeps", "-"},
                                              {"outer_iterations", "-"},
                                              {"outer_residual", "-"},
                                              {"pressure_iterations", "-"},
                                              {"pressure_residual", "-"},
                                              {"pressure_seconds", "s"},
                                              {"step_seconds", "s"},
                                              {"continuity_residual", "-"},
                                              {"Fx_viscous", "N"},
                                              {"Fz_viscous", "N"}};
    if (body_)
      for (const std::string& name : body_->probe_names()) columns.push_back({"p_" + name, "Pa"});
    history = std::make_unique<History>(run_dir, columns);
    history->append(history_row(StepStats(), 0, volume0));
    history->write_hdf5();
    snapshots = std::make_unique<SnapshotWriter>(run_dir, case_.output.inertial_frame);
    snapshots->write(grid_, fields_, time_, step_, pose_);
  }
  const std::string checkpoint = write ? (fs::path(run_dir) / "checkpoint.h5").string() : "";
  double next_snapshot = case_.output.snapshot_interval > 0 ? case_.output.snapshot_interval : tc.end * 2;
  double next_checkpoint = case_.output.checkpoint_interval > 0 ? case_.output.checkpoint_interval : tc.end * 2;

  double dt = tc.dt, dt_previous = tc.dt;
  auto last_print = std::chrono::steady_clock::now() - std::chrono::hours(1);
  StepStats st;
  const double t_eps = 1e-12 * tc.end;
  while (time_ < tc.end - t_eps && (tc.max_steps == 0 || step_ < tc.max_steps)) {
    if (step_ > 0) dt = next_dt(dt);
    dt = std::min(dt, tc.end - time_);
    const auto step_start = std::chrono::steady_clock::now();
    st = flow_->step(dt, dt_previous, step_ == 0);
    Kokkos::fence();
    st.step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
    const double t_new = time_ + dt;

    // Divergence guard: nothing of a bad step is written.
    std::string bad = non_finite_field(grid_, fields_);
    std::ostringstream why;
    if (!bad.empty())
      why << "field " << bad << " is not finite";
    else if (st.flow_courant > case_.solver.max_courant_abort)
      why << "field velocity: Courant number " << st.flow_courant << " exceeds " << case_.solver.max_courant_abort;
    if (!why.str().empty()) {
      if (history) history->write_hdf5();
      std::ostringstream msg;
      msg << "run diverged at step " << step_ + 1 << ", t = " << t_new << " s (dt = " << dt << " s): " << why.str()
          << "; the output up to step " << step_ << " (t = " << time_ << " s) is kept"
          << (write ? " in " + run_dir : "") << ". Try a smaller dt or max_courant.";
      throw DivergenceError(msg.str());
    }
    time_ = t_new;
    ++step_;
    dt_previous = dt;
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
    const bool last = !(time_ < tc.end - t_eps) || (tc.max_steps > 0 && step_ >= tc.max_steps);
    if (snapshots && (time_ >= next_snapshot - t_eps || last)) {
      snapshots->write(grid_, fields_, time_, step_, pose_);
      history->write_hdf5();
      while (next_snapshot <= time_ + t_eps) next_snapshot += case_.output.snapshot_interval;
    }
    if (write && (time_ >= next_checkpoint - t_eps || last)) {
      write_checkpoint(checkpoint, grid_, fields_, {time_, step_, dt, pose_});
      while (next_checkpoint <= time_ + t_eps) next_checkpoint += case_.output.checkpoint_interval;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print > std::chrono::seconds(2) || last) {
      last_print = now;
      const double wall = std::chrono::duration<double>(now - start).count();
      const double eta = wall / time_ * (tc.end - time_);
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
  log << "  done: " << step_ << " steps to t = " << time_ << " s in " << std::setprecision(3) << wall << " s wall, "
      << std::setprecision(3) << double(grid_.interior_cells()) * step_ / std::max(wall, 1e-9) << " cell updates/s\n";
  if (write) log << "  output in " << run_dir << ": fields.xmf (ParaView), history.csv, history.h5, checkpoint.h5\n";
}

}  // namespace plunge::solver
