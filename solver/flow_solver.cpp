#include "solver/flow_solver.hpp"

#include "kernels/gravity_density.hpp"
#include "kernels/mixture.hpp"
#include "kernels/momentum.hpp"
#include "kernels/projection.hpp"

#include <algorithm>
#include <cmath>

namespace plunge::solver {

namespace {
// Faces of component c that the momentum predictor solves: all but the domain's boundary faces
// along c (those are set by the boundary conditions); along a periodic axis the low boundary
// face is interior (the high one is the same face: BoundaryConditions::fill_velocity copies it).
IndexBox solved_faces(const Grid& grid, int c, bool periodic) {
  IndexBox b = grid.faces(c);
  if (!periodic) b.begin[c] += 1;
  b.end[c] -= 1;
  return b;
}
VofTransport::Options vof_options(const Case& c) {
  VofTransport::Options o;
  o.max_interface_courant = c.time.max_interface_courant;
  o.variant = c.solver.hric_variant == HricVariant::modified ? kernels::HricVariant::modified
                                                             : kernels::HricVariant::standard;
  o.scheme = c.solver.vof_scheme == VofScheme::plic ? VofTransport::Scheme::plic
                                                    : VofTransport::Scheme::hric;
  return o;
}
}  // namespace

FlowSolver::FlowSolver(const Grid& grid, const Case& c, FlowFields& fields)
    : grid_(grid), case_(c), f_(fields), bc_(grid, c), vof_(grid, vof_options(c)), pressure_(grid),
      vof_fraction_(fields.fluid_fraction) {
  work_.u_n = grid.make_face_field("flow::u_n");
  work_.u_iter = grid.make_face_field("flow::u_iter");
  work_.u_star = grid.make_face_field("flow::u_star");
  work_.flux = grid.make_face_field("flow::flux");
  work_.rhs = grid.make_cell_field("flow::rhs");
  work_.p_corr = grid.make_cell_field("flow::p_corr");
  work_.surface_outflow = grid.make_cell_field("flow::surface_outflow");
  if (c.solver.momentum_transport == MomentumTransport::mass)
    work_.density_old = grid.make_cell_field("flow::density_old");
  outlets_.held = grid.make_face_field("flow::outlet_p");
  outlets_.target = grid.make_face_field("flow::outlet_target");
  outlets_.delta = grid.make_face_field("flow::outlet_delta");
  gravity_.gravity[2] = -c.fluids.gravity;
  if (c.solver.pressure_solver == PressureSolverKind::mg_pcg) {
    MultigridOptions options;
    options.setup_every_solve = false;  // the coarse operators are rebuilt once a step (beta changes with rho)
    options.periodic = bc_.periodic_axes();
    multigrid_ = std::make_unique<MultigridPcg>(grid, options);
  }
  if (c.turbulence.model == TurbulenceModel::k_omega) {
    if (!fields.turbulent())
      throw std::invalid_argument("FlowSolver: [turbulence] model = \"k_omega\" needs FlowFields with k, omega and mu_t");
    turbulence_ = std::make_unique<KOmegaModel>(grid, c, fields);
  }
}

void FlowSolver::set_cut_centroids(const kernels::CutCentroids& centroids) {
  if (turbulence_) turbulence_->set_centroids(centroids);
}

// The state that follows from the fields alone: after the initial fields, and after a restart.
void FlowSolver::restored() {
  if (!turbulence_) return;
  turbulence_->update_wall(coupling_ ? coupling_->frame(false) : Frame());
  turbulence_->update_viscosity();  // the domain walls' viscosity in mu_eff's ghosts
}

void FlowSolver::set_body(const EmbeddedBody& body, const CellField& vof_fraction, BodyCoupling* coupling) {
  body_ = body;
  vof_fraction_ = vof_fraction;
  coupling_ = coupling;
}

kernels::BodyLoads FlowSolver::loads(const Frame& frame, kernels::BodyLoads* viscous) const {
  if (!coupling_) return {};
  kernels::BodyLoads total = kernels::pressure_loads(body_.count, body_.cells, body_.area_vector, body_.centroid,
                                                     f_.pressure, coupling_->centre_of_mass());
  const kernels::BodyLoads v =
      kernels::viscous_loads(grid_.metric(), body_.count, body_.cells, body_.area_vector, body_.centroid, f_.velocity,
                             turbulence_ ? turbulence_->effective_viscosity() : f_.viscosity, frame,
                             grid_.is_2d() ? 1 : 0, coupling_->centre_of_mass(),
                             turbulence_ ? turbulence_->wall_viscosity() : View1(),
                             turbulence_ ? f_.aperture : FaceField());
  for (int a = 0; a < 3; ++a) {
    total.force[a] += v.force[a];
    total.moment[a] += v.moment[a];
  }
  if (viscous) *viscous = v;
  return total;
}

void FlowSolver::enforce_body(const FaceField& u, const Frame& frame) {
  if (body_.count == 0) return;
  for (int c = 0; c < 3; ++c) kernels::enforce_closed_faces(grid_.metric(), grid_.faces(c), c, u[c], f_.aperture[c], frame);
}

void FlowSolver::update_mixture_properties() {
  const Fluids& fl = case_.fluids;
  kernels::mixture_properties(grid_.range(Range::with_ghosts), f_.alpha, f_.density, f_.viscosity,
                              {fl.water_density, fl.air_density, fl.water_viscosity, fl.air_viscosity});
  update_gravity_density();
}

void FlowSolver::update_gravity_density() {
  GravityWeights& gw = gravity_;
  const Real* gv = gw.gravity;
  const Real g = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
  if (case_.solver.gravity_density != GravityDensity::line_average || !(g > 0)) {
    gw.rho_g = FaceField();
    return;
  }
  if (!gw.plane_offset.data()) {
    gw.plane_offset = grid_.make_cell_field("flow::gravity_offset");
    gw.storage = grid_.make_face_field("flow::rho_g");
  }
  gw.rho_g = gw.storage;
  const Real normal[3] = {-gv[0] / g, -gv[1] / g, -gv[2] / g};
  kernels::settled_plane_offsets(grid_.range(Range::with_ghosts), grid_.metric(), f_.alpha, normal, gw.plane_offset);
  const Fluids& fl = case_.fluids;
  for (int c = 0; c < 3; ++c)
    kernels::gravity_face_density(c, grid_.faces(c), grid_.metric(), gw.plane_offset, normal, fl.water_density,
                                  fl.air_density, gw.rho_g[c]);
}

void FlowSolver::initialise() {
  bc_.fill_alpha(f_.alpha);
  update_mixture_properties();
  if (turbulence_) {
    turbulence_->set_wall(body_.count, body_.cells, body_.area_vector, body_.centroid);
    turbulence_->initialise();
  }
  kernels::discrete_hydrostatic_pressure(grid_.metric(), f_.pressure, f_.density, gravity_.gravity[2],
                                         bc_.is_outlet(5) ? 1 : 0, bc_.outlet_pressure(5), gravity_.rho_g.z);
  bc_.fill_velocity(f_.velocity);
  for (int c = 0; c < 3; ++c) Kokkos::deep_copy(f_.velocity_old[c], f_.velocity[c]);
  bc_.outlet_pressures(outlets_.held);
  if (coupling_) initial_projection();
  restored();  // the wall functions for the initial velocity, and their viscosity in mu_eff
  Kokkos::fence();
}

void FlowSolver::initial_projection() {
  // The case starts with the fluid at rest around a body that already moves. Left as it is, the
  // first step would take the whole pressure impulse that sets the flow around the body going
  // (p ~ rho V L / dt: 1e6 Pa in the air gap under a falling wedge at dt = 2e-6 s), and the outer
  // iterations amplify its errors in the small cut cells. The body has been moving before t = 0,
  // so its flow is the potential flow that one projection gives: A phi = -sum_f F_f + the body's
  // surface flux, u -= (1/rho_f) grad phi, phi = 0 on outlets. The body keeps its velocity; the
  // pressure stays hydrostatic.
  StepWorkspace& w = work_;
  const Frame frame = coupling_->frame(false);
  const Frame absolute;
  continuity_frame_ = frame;
  enforce_body(f_.velocity, frame);
  const std::array<bool, 6> dirichlet = bc_.dirichlet_sides();
  const kernels::PoissonOperator op =
      make_poisson_operator(grid_, f_.density, f_.aperture, dirichlet, poisson_storage_, bc_.periodic_axes());
  if (multigrid_) multigrid_->update(op);
  compute_fluxes(f_.velocity, w.flux, absolute);
  kernels::pressure_rhs(grid_.metric(), grid_.range(Range::interior), w.flux, 1.0, w.rhs);
  kernels::add_embedded_surface_flux(body_.count, body_.cells, body_.area_vector, body_.centroid, frame, 1.0, w.rhs);
  initial_projection_ = solve_pressure_correction(op);
  for (int c = 0; c < 3; ++c) {
    if (grid_.is_2d() && c == 1) continue;
    kernels::correct_velocity(grid_.metric(), grid_.faces(c), c, f_.velocity[c], w.p_corr, f_.density, 1.0,
                              dirichlet[2 * c] ? 1 : 0, dirichlet[2 * c + 1] ? 1 : 0, View3(), op.periodic[c]);
  }
  enforce_body(f_.velocity, frame);
  bc_.fill_velocity(f_.velocity);
  for (int c = 0; c < 3; ++c) Kokkos::deep_copy(f_.velocity_old[c], f_.velocity[c]);
}

PressureSolveStats FlowSolver::solve_pressure_correction(const kernels::PoissonOperator& op) {
  const SolverControl& sc = case_.solver;
  Kokkos::deep_copy(work_.p_corr, 0.0);
  return multigrid_ ? multigrid_->solve(op, work_.rhs, work_.p_corr, sc.pressure_tolerance, sc.pressure_max_iterations)
                    : pressure_.solve(op, work_.rhs, work_.p_corr, sc.pressure_tolerance, sc.pressure_max_iterations);
}

void FlowSolver::compute_fluxes(const FaceField& u, const FaceField& flux, const Frame& frame) {
  for (int c = 0; c < 3; ++c)
    kernels::face_volume_flux(grid_.metric(), grid_.faces(c), c, u[c], f_.aperture[c], frame, flux[c]);
}

double FlowSolver::max_courant(double dt, bool water_only) const {
  const Frame frame = coupling_ ? coupling_->frame(false) : Frame();
  return kernels::max_courant(grid_.metric(), grid_.range(Range::interior), f_.velocity, dt, frame,
                              water_only ? f_.alpha : CellField(), 0.5);
}

FlowSolver::SpeedMaxima FlowSolver::max_speeds() const {
  const kernels::PhaseSpeeds k =
      kernels::max_phase_speeds(grid_.range(Range::interior), f_.velocity, f_.alpha, grid_.is_2d() ? 1 : 0);
  SpeedMaxima m;
  m.air = k.air;
  m.water = k.water;
  auto centre = [&](double speed, const int* cell, double* position) {
    if (!(speed > 0)) return;  // no cell of that fluid: no position
    for (int d = 0; d < 3; ++d) {
      const int n = cell[d] - Grid::ghosts;
      position[d] = 0.5 * (grid_.nodes(d)[n] + grid_.nodes(d)[n + 1]);
    }
  };
  centre(m.air, k.air_cell, m.air_position);
  centre(m.water, k.water_cell, m.water_position);
  return m;
}

StepStats FlowSolver::step(double dt, double dt_previous, bool first) {
  ProfilingRegion region("plunge::step");
  StepStats st;
  for (int c = 0; c < 3; ++c) Kokkos::deep_copy(work_.u_n[c], f_.velocity[c]);
  Frame frame = predict_body(dt);
  advance_interface(dt, st);
  update_mixture_properties();
  if (turbulence_) turbulence_->update_viscosity();  // mu_t with the new rho
  const kernels::PoissonOperator op = assemble_pressure_operator(st);
  if (coupling_) update_fluid_response(op, st);
  const BdfCoefficients bdf = BdfCoefficients::for_step(dt, dt_previous, first);
  simple_loop(dt, bdf, op, frame, st);
  update_turbulence(dt, bdf, frame, st);
  finish_step(dt, frame, st);
  return st;
}

Frame FlowSolver::predict_body(double dt) {
  if (!coupling_) return Frame();
  ProfilingRegion region("plunge::predict_body");
  coupling_->predict(dt);
  double rotation[3][3], position[3];
  coupling_->pose(true, rotation, position);
  bc_.set_pose(rotation, position);
  coupling_->gravity(true, gravity_.gravity);
  return coupling_->frame(true);
}

void FlowSolver::advance_interface(double dt, StepStats& st) {
  ProfilingRegion region("plunge::advance_interface");
  StepWorkspace& w = work_;
  // The mesh velocity is the one u^n was made divergence-free with (the last pressure
  // correction's), not the step's mean: in a cut cell the relative flux then closes exactly, and
  // no water is made or lost at the body's surface (with the mean, a body decelerating at
  // 1000 m/s^2 gained 3e-6 of the water volume in 600 steps). The cost is an interface shift of
  // (v_mid - v_used) dt, about 2 um over a whole drop.
  compute_fluxes(f_.velocity, w.flux, continuity_frame_);
  if (w.density_old.data()) Kokkos::deep_copy(w.density_old, f_.density);
  if (case_.solver.vof == VofMode::undisturbed) {
    kernels::undisturbed_water_fraction(grid_.range(Range::interior), grid_.metric(), bc_.level_plane(),
                                        f_.fluid_fraction, f_.alpha);
  } else {
    const VofStats vs = vof_.advance(f_.alpha, w.flux, vof_fraction_, dt,
                                     [this](const CellField& a) { bc_.fill_alpha(a, work_.flux); });
    st.vof_substeps = vs.substeps;
    st.interface_courant = vs.max_interface_courant;
    st.relative_mass_error = vs.relative_mass_error;
  }
  bc_.fill_alpha(f_.alpha, w.flux);
}

kernels::PoissonOperator FlowSolver::assemble_pressure_operator(StepStats& st) {
  const kernels::PoissonOperator op =
      make_poisson_operator(grid_, f_.density, f_.aperture, bc_.dirichlet_sides(), poisson_storage_,
                            bc_.periodic_axes());
  if (multigrid_) {
    multigrid_->update(op);
    st.pressure_seconds += multigrid_->last_setup_seconds();
  }
  return op;
}

void FlowSolver::update_fluid_response(const kernels::PoissonOperator& op, StepStats& st) {
  const std::array<bool, 6> motions = coupling_->response_motions(grid_.is_2d());
  double response[6][6] = {};
  bool any = false;
  for (bool m : motions) any = any || m;
  if (!any) return;
  ProfilingRegion region("plunge::fluid_response");
  const SolverControl& sc = case_.solver;
  const Real* com = coupling_->centre_of_mass();
  for (int j = 0; j < 6; ++j) {
    if (!motions[j]) continue;
    // Unit velocity along grid axis j, or unit rate about axis j - 3 through the centre of mass
    // (v(r) = e x (r - r_c): the frame velocity -e x r_c).
    Frame unit;
    if (j < 3) {
      unit.velocity[j] = 1;
    } else {
      const int a = j - 3, b = (a + 1) % 3, c = (a + 2) % 3;
      unit.angular_velocity[a] = 1;
      unit.velocity[b] = com[c];   // -(e_a x r_c)_b = r_c[c]
      unit.velocity[c] = -com[b];  // -(e_a x r_c)_c = -r_c[b]
    }
    const CellField& phi = response_potential_storage(j);
    Kokkos::deep_copy(work_.rhs, 0.0);
    kernels::add_embedded_surface_flux(body_.count, body_.cells, body_.area_vector, body_.centroid, unit, 1.0,
                                       work_.rhs);
    const PressureSolveStats ps =
        multigrid_ ? multigrid_->solve(op, work_.rhs, phi, sc.pressure_tolerance, sc.pressure_max_iterations)
                   : pressure_.solve(op, work_.rhs, phi, sc.pressure_tolerance, sc.pressure_max_iterations);
    st.response_solves += 1;
    st.response_iterations += ps.iterations;
    st.pressure_seconds += ps.seconds;
    // A unit change of the body's velocity changes the end-of-step pressure by (c0 / dt) phi
    // (the pressure correction's right-hand side is (c0 / dt) times the surface flux), and the
    // body's BDF2 acceleration by c0 / dt: the loads answer that acceleration with loads(phi),
    // so the added mass's column j is -loads(phi), whatever the step and its coefficients.
    const kernels::BodyLoads l =
        kernels::pressure_loads(body_.count, body_.cells, body_.area_vector, body_.centroid, phi, com);
    for (int a = 0; a < 3; ++a) {
      response[a][j] = -l.force[a];
      response[3 + a][j] = -l.moment[a];
    }
  }
  coupling_->set_fluid_response(response);
}

const CellField& FlowSolver::response_potential_storage(int j) {
  CellField& phi = response_potential_[j];
  if (!phi.data()) phi = grid_.make_cell_field("flow::response_potential");
  return phi;
}

bool FlowSolver::prepare_outlets() {
  if (!coupling_ || !bc_.has_outlet()) return false;
  bc_.outlet_pressures(outlets_.target);
  for (int c = 0; c < 3; ++c) {
    Kokkos::deep_copy(outlets_.delta[c], outlets_.target[c]);
    kernels::add_scaled(grid_.faces(c), outlets_.delta[c], -1.0, outlets_.held[c]);
  }
  return true;
}

void FlowSolver::simple_loop(double dt, const BdfCoefficients& bdf, const kernels::PoissonOperator& op, Frame& frame,
                             StepStats& st) {
  ProfilingRegion region("plunge::simple_loop");
  const SolverControl& sc = case_.solver;
  StepWorkspace& w = work_;
  bool outlet_moved = prepare_outlets();
  for (int k = 1; k <= sc.max_outer; ++k) {
    predict_momentum(dt, bdf, frame);
    const PressureSolveStats ps = correct_pressure(dt, bdf, op, frame, outlet_moved);
    st.pressure_iterations += ps.iterations;
    st.pressure_seconds += ps.seconds;
    st.pressure_residual = ps.relative_residual;
    st.pressure_converged = st.pressure_converged && ps.converged;

    // The outer residual: the largest velocity change of the iteration, relative to the largest
    // velocity (at least velocity_scale).
    Real change = 0, scale = sc.velocity_scale;
    for (int c = 0; c < 3; ++c) {
      change = std::max(change, kernels::max_abs_difference(grid_.faces(c), w.u_star[c], w.u_iter[c]));
      scale = std::max(scale, kernels::max_abs(grid_.faces(c), w.u_star[c]));
    }
    for (int c = 0; c < 3; ++c) Kokkos::deep_copy(f_.velocity[c], w.u_star[c]);
    st.outer_iterations = k;
    st.outer_residual = change / scale;

    const bool body_converged = update_body(dt, frame, st);
    if (st.outer_residual < sc.outer_tolerance && body_converged) break;
  }
  bc_.fill_mirror(f_.pressure);
  if (coupling_) coupling_->commit();
}

kernels::MomentumInputs FlowSolver::momentum_inputs(double dt, const BdfCoefficients& bdf, const Frame& frame) const {
  const StepWorkspace& w = work_;
  kernels::MomentumInputs in;
  in.g = grid_.metric();
  in.uk = w.u_iter;
  in.un = w.u_n;
  in.unm1 = f_.velocity_old;
  in.rho = f_.density;
  in.mu = turbulence_ ? turbulence_->effective_viscosity() : f_.viscosity;  // mu + mu_t: the full stress
  in.p = f_.pressure;
  in.rho_old = w.density_old;
  for (int a = 0; a < 3; ++a) in.gravity[a] = gravity_.gravity[a];
  for (int a = 0; a < 3; ++a) in.mean_pressure_gradient[a] = case_.boundaries.mean_pressure_gradient[a];
  in.rho_g = gravity_.rho_g;
  in.aperture = f_.aperture;
  if (turbulence_) in.wall_friction = turbulence_->wall_friction();
  in.flux_convection = in.wall_friction.coefficient.data() ? 1 : 0;
  in.frame = frame;
  in.c0 = bdf.c0;
  in.c1 = bdf.c1;
  in.c2 = bdf.c2;
  in.inv_dt = 1 / dt;
  in.relax = case_.solver.velocity_relaxation;
  in.is_2d = grid_.is_2d() ? 1 : 0;
  return in;
}

void FlowSolver::predict_momentum(double dt, const BdfCoefficients& bdf, const Frame& frame) {
  ProfilingRegion region("plunge::momentum_predictor");
  StepWorkspace& w = work_;
  for (int c = 0; c < 3; ++c) {
    Kokkos::deep_copy(w.u_iter[c], f_.velocity[c]);
    Kokkos::deep_copy(w.u_star[c], f_.velocity[c]);
  }
  const kernels::MomentumInputs in = momentum_inputs(dt, bdf, frame);
  for (int sweep = 0; sweep < case_.solver.momentum_sweeps; ++sweep) {
    for (int c = 0; c < 3; ++c) {
      if (grid_.is_2d() && c == 1) continue;
      const IndexBox box = solved_faces(grid_, c, bc_.is_periodic(c));
      kernels::momentum_sweep(in, c, box, w.u_star[c], 0);
      kernels::momentum_sweep(in, c, box, w.u_star[c], 1);
    }
    bc_.extrapolate_outlets(w.u_star);
  }
  enforce_body(w.u_star, frame);
}

PressureSolveStats FlowSolver::correct_pressure(double dt, const BdfCoefficients& bdf,
                                                const kernels::PoissonOperator& op, const Frame& frame,
                                                bool& outlet_moved) {
  ProfilingRegion region("plunge::pressure_correction");
  StepWorkspace& w = work_;
  const Frame absolute;  // zero: absolute-velocity fluxes for continuity
  // The absolute-velocity outflow, plus that of the body's surface.
  compute_fluxes(w.u_star, w.flux, absolute);
  kernels::pressure_rhs(grid_.metric(), grid_.range(Range::interior), w.flux, bdf.c0 / dt, w.rhs);
  kernels::add_embedded_surface_flux(body_.count, body_.cells, body_.area_vector, body_.centroid, frame,
                                     bdf.c0 / dt, w.rhs);
  continuity_frame_ = frame;
  if (outlet_moved) kernels::add_dirichlet_values(op, outlets_.delta, w.rhs);
  const PressureSolveStats ps = solve_pressure_correction(op);

  // Velocity and pressure update.
  for (int c = 0; c < 3; ++c) {
    if (grid_.is_2d() && c == 1) continue;
    kernels::correct_velocity(grid_.metric(), grid_.faces(c), c, w.u_star[c], w.p_corr, f_.density, dt / bdf.c0,
                              op.dirichlet[2 * c], op.dirichlet[2 * c + 1], outlet_moved ? outlets_.delta[c] : View3(),
                              op.periodic[c]);
  }
  if (outlet_moved) {
    for (int c = 0; c < 3; ++c) Kokkos::deep_copy(outlets_.held[c], outlets_.target[c]);
    outlet_moved = false;
  }
  enforce_body(w.u_star, frame);
  bc_.fill_velocity(w.u_star);
  kernels::add_scaled(grid_.range(Range::interior), f_.pressure, case_.solver.pressure_relaxation, w.p_corr);
  // The next predictor's seam faces read the pressure across a periodic side from the ghosts.
  if (bc_.is_periodic(0) || bc_.is_periodic(1) || bc_.is_periodic(2)) bc_.fill_mirror(f_.pressure);
  return ps;
}

bool FlowSolver::update_body(double dt, Frame& frame, StepStats& st) {
  if (!coupling_) return true;
  st.loads = loads(frame, &st.viscous_loads);
  st.body_residual = coupling_->correct(st.loads, dt);
  frame = coupling_->frame(true);
  coupling_->gravity(true, gravity_.gravity);
  return st.body_residual < case_.solver.outer_tolerance;
}

void FlowSolver::update_turbulence(double dt, const BdfCoefficients& bdf, const Frame& frame, StepStats& st) {
  if (!turbulence_) return;
  // k and omega ride the flow relative to the mesh, as alpha does (the end-of-step frame: the
  // velocity is the end-of-step one).
  compute_fluxes(f_.velocity, work_.flux, frame);
  // The wall function sees the body as committed (the restart recomputes it so: restored()).
  st.turbulence = turbulence_->advance(dt, bdf, work_.flux, bc_, coupling_ ? coupling_->frame(false) : Frame());
}

void FlowSolver::finish_step(double dt, const Frame& frame, StepStats& st) {
  StepWorkspace& w = work_;
  const Frame absolute;
  for (int c = 0; c < 3; ++c) Kokkos::deep_copy(f_.velocity_old[c], w.u_n[c]);
  compute_fluxes(f_.velocity, w.flux, absolute);
  Kokkos::deep_copy(w.surface_outflow, 0.0);
  kernels::add_embedded_surface_flux(body_.count, body_.cells, body_.area_vector, body_.centroid, frame, -1.0,
                                     w.surface_outflow);
  st.continuity_residual =
      kernels::max_divergence(grid_.metric(), grid_.range(Range::interior), w.flux, w.surface_outflow) * dt;
  st.flow_courant = max_courant(dt);
}

}  // namespace plunge::solver
