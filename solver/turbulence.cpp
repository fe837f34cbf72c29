#include "solver/turbulence.hpp"

#include "kernels/compat.hpp"

#include <Kokkos_Timer.hpp>

#include <cmath>

namespace plunge::solver {

namespace {
// k and omega never fall below this fraction of their ambient values: far below any value the
// transport reaches (decay from the ambient takes omega t ~ 1e9 to get there), so the floor only
// catches a defect, and counts it.
constexpr Real floor_factor = 1e-10;
// Newton iterations on the sources per step (solver/turbulence.hpp: two keep second order).
constexpr int source_iterations = 2;
// Each solve stops once a further sweep would change phi by less than this fraction of its
// largest value: far below the model's own error. In the 1 mm wedge drop, 3.5 passes a solve
// instead of 5.6 at 1e-8, with a_zmax the same to 6 digits.
// The change is measured in each cell against its own value: omega spans decades from a wall
// cell (6 nu / (beta_0 y^2): 3e5 1/s at y+ = 0.5 in the Re_tau = 1000 channel) to the core (1 1/s),
// and against the largest value the core was left unconverged (omega there fell to the floor).
ScalarTransport::Options transport_options() {
  ScalarTransport::Options o;
  o.tolerance = 1e-6;
  o.cell_relative = true;
  return o;
}
}  // namespace

KOmegaModel::KOmegaModel(const Grid& grid, const Case& c, FlowFields& fields)
    : grid_(grid), f_(fields), ghosts_(grid, c), k_ambient_(ambient_tke(c)), omega_given_(c.turbulence.omega.value_or(0)),
      viscosity_ratio_(c.turbulence.viscosity_ratio), transport_(grid, "k_omega", transport_options()) {
  constants_.low_re = c.turbulence.low_re ? 1 : 0;
  damping_ = c.turbulence.interface_damping;
  phase_rho_[0] = c.fluids.water_density, phase_rho_[1] = c.fluids.air_density;
  phase_mu_[0] = c.fluids.water_viscosity, phase_mu_[1] = c.fluids.air_viscosity;
  auto cell = [&](const char* name) { return grid.make_cell_field(name); };
  k_old_ = cell("k_omega::k_old");
  omega_old_ = cell("k_omega::omega_old");
  k_n_ = cell("k_omega::k_n");
  omega_n_ = cell("k_omega::omega_n");
  omega_ambient_ = cell("k_omega::omega_ambient");
  k_ambient_field_ = cell("k_omega::k_ambient");
  gamma_k_ = cell("k_omega::gamma_k");
  gamma_omega_ = cell("k_omega::gamma_omega");
  mu_eff_ = cell("k_omega::mu_eff");
  sources_ = {cell("k_omega::k_u"), cell("k_omega::k_p"), cell("k_omega::omega_u"), cell("k_omega::omega_p")};
  Kokkos::deep_copy(k_ambient_field_, k_ambient_);
  bool any_wall = false;
  for (int side = 0; side < 6; ++side) {
    no_slip_[side] = c.boundaries.side[side] == BoundaryKind::wall_no_slip;
    any_wall = any_wall || no_slip_[side];
    if (c.boundaries.side[side] == BoundaryKind::pressure_outlet) adiabatic_sides_ |= 1 << side;
  }
  if (any_wall)
    domain_wall_ = {cell("k_omega::wall_omega"), cell("k_omega::wall_production"), cell("k_omega::wall_viscosity")};
}

void KOmegaModel::set_wall(int count, const IndexList3& cells, const VectorList& area_vector,
                           const VectorList& centroid) {
  surface_ = {count, cells, area_vector, centroid};
  if (count == 0) return;
  wall_.u_star = View1("k_omega::u_star", count);
  wall_.y_plus = View1("k_omega::y_plus", count);
  wall_.wall_viscosity = View1("k_omega::wall_viscosity", count);
  wall_.wetted_area = View1("k_omega::wetted_area", count);
  auto cell = [&](const char* name) { return grid_.make_cell_field(name); };
  if (!domain_wall_.omega.data()) {
    domain_wall_.omega = cell("k_omega::wall_omega");
    domain_wall_.production = cell("k_omega::wall_production");
  }
  wall_cells_.omega = domain_wall_.omega;
  wall_cells_.production = domain_wall_.production;
  wall_cells_.friction.coefficient = cell("k_omega::wall_friction");
  for (int a = 0; a < 3; ++a) wall_cells_.friction.normal[a] = cell("k_omega::wall_friction_normal");
}

void KOmegaModel::update_wall(const Frame& frame) {
  if (domain_wall_.omega.data()) {
    Kokkos::deep_copy(domain_wall_.omega, 0.0);
    Kokkos::deep_copy(domain_wall_.production, 0.0);
  }
  if (domain_wall_.viscosity.data()) {
    for (int side = 0; side < 6; ++side)
      if (no_slip_[side])
        kernels::domain_wall_values(grid_.metric(), side, f_.velocity, f_.density, f_.viscosity, f_.fluid_fraction,
                                    constants_.beta0, constants_.beta_star0, law_, grid_.is_2d() ? 1 : 0,
                                    domain_wall_);
  }
  if (surface_.count == 0) return;
  Kokkos::deep_copy(wall_cells_.friction.coefficient, 0.0);
  for (int a = 0; a < 3; ++a) Kokkos::deep_copy(wall_cells_.friction.normal[a], 0.0);
  kernels::cut_cell_wall_values(grid_.metric(), surface_.count, surface_.cells, surface_.area_vector,
                                surface_.centroid, f_.velocity, f_.aperture, f_.density, f_.viscosity, f_.alpha,
                                frame, grid_.is_2d() ? 1 : 0, law_, constants_.beta0, constants_.beta_star0, wall_,
                                wall_cells_);
  // The momentum's face on a periodic side reads the cell beyond it (kernels::add_wall_friction).
  ghosts_.fill_mirror(wall_cells_.friction.coefficient);
  for (int a = 0; a < 3; ++a) ghosts_.fill_mirror(wall_cells_.friction.normal[a]);
}

void KOmegaModel::initialise() {
  const IndexBox all = grid_.range(Range::with_ghosts);
  kernels::ambient_omega(all, k_ambient_, viscosity_ratio_, omega_given_, f_.density, f_.viscosity, omega_ambient_);
  Kokkos::deep_copy(f_.tke, k_ambient_);
  Kokkos::deep_copy(f_.omega, omega_ambient_);
  Kokkos::deep_copy(k_old_, f_.tke);
  Kokkos::deep_copy(omega_old_, f_.omega);
  update_viscosity();
}

void KOmegaModel::update_viscosity() {
  const IndexBox all = grid_.range(Range::with_ghosts);
  kernels::ambient_omega(all, k_ambient_, viscosity_ratio_, omega_given_, f_.density, f_.viscosity, omega_ambient_);
  kernels::eddy_viscosity(all, f_.tke, f_.omega, f_.density, f_.fluid_fraction, f_.eddy_viscosity, f_.viscosity,
                          constants_);
  kernels::turbulent_diffusivity(all, f_.viscosity, f_.eddy_viscosity, 1, mu_eff_);
  // The wall function's shear on the no-slip sides, through the momentum's wall edges.
  if (domain_wall_.viscosity.data())
    for (int side = 0; side < 6; ++side)
      if (no_slip_[side]) kernels::domain_wall_ghost_viscosity(grid_.metric(), side, domain_wall_.viscosity, mu_eff_);
}

kernels::ScalarInputs KOmegaModel::transport_inputs(const CellField& phi_n, const CellField& phi_nm1,
                                                    const CellField& gamma, const CellField& su, const CellField& sp,
                                                    const FaceField& flux) const {
  kernels::ScalarInputs in;
  in.g = grid_.metric();
  in.phi_n = phi_n;
  in.phi_nm1 = phi_nm1;
  in.flux = flux;
  in.aperture = f_.aperture;
  in.fluid_fraction = f_.fluid_fraction;
  in.diffusivity = gamma;
  in.capacity = f_.density;
  in.source_u = su;
  in.source_p = sp;
  in.is_2d = grid_.is_2d() ? 1 : 0;
  in.centroids = centroids_;
  in.adiabatic_sides = adiabatic_sides_;
  in.positive = 1;
  in.bounded = 2;  // TVD: no local extremum starved of its upstream supply
  return in;
}

TurbulenceStats KOmegaModel::advance(double dt, const kernels::BdfCoefficients& bdf, const FaceField& relative_flux,
                                     const BoundaryConditions& bc, const Frame& wall_frame) {
  ProfilingRegion region("plunge::turbulence");
  Kokkos::Timer timer;
  TurbulenceStats st;
  const IndexBox cells = grid_.range(Range::interior), all = grid_.range(Range::with_ghosts);
  Kokkos::deep_copy(k_n_, f_.tke);
  Kokkos::deep_copy(omega_n_, f_.omega);
  auto fill_k = [&](const CellField& k) { bc.fill_turbulence(k, k_ambient_field_, relative_flux); };
  auto fill_omega = [&](const CellField& w) { bc.fill_turbulence(w, omega_ambient_, relative_flux); };

  // The wall function with the step's final velocity: y+ and the next step's wall shear.
  update_wall(wall_frame);
  kernels::KOmegaInputs model;
  model.g = grid_.metric();
  model.velocity = f_.velocity;
  model.k = f_.tke;
  model.omega = f_.omega;
  model.rho = f_.density;
  model.mu_t = f_.eddy_viscosity;
  model.mu = f_.viscosity;
  model.fluid_fraction = f_.fluid_fraction;
  model.wall_omega = domain_wall_.omega;
  model.wall_production = domain_wall_.production;
  if (damping_ > 0) {
    model.alpha = f_.alpha;
    model.damping = damping_;
    model.rho_phase[0] = phase_rho_[0], model.rho_phase[1] = phase_rho_[1];
    model.mu_phase[0] = phase_mu_[0], model.mu_phase[1] = phase_mu_[1];
  }
  model.c = constants_;
  model.is_2d = grid_.is_2d() ? 1 : 0;
  for (int it = 0; it < source_iterations; ++it) {
    fill_k(f_.tke);
    fill_omega(f_.omega);
    kernels::eddy_viscosity(all, f_.tke, f_.omega, f_.density, f_.fluid_fraction, f_.eddy_viscosity, f_.viscosity,
                            constants_);
    kernels::turbulent_diffusivity(all, f_.viscosity, f_.eddy_viscosity, constants_.sigma, gamma_omega_);
    kernels::turbulent_diffusivity(all, f_.viscosity, f_.eddy_viscosity, constants_.sigma_star, gamma_k_);
    kernels::k_omega_sources(model, cells, sources_);
    kernels::ScalarInputs in_w =
        transport_inputs(omega_n_, omega_old_, gamma_omega_, sources_.omega_u, sources_.omega_p, relative_flux);
    kernels::set_time_step(in_w, bdf, dt);
    const ScalarSolveStats sw = transport_.solve(in_w, f_.omega, fill_omega);
    // k's destruction with the new omega (and the production limiter with it).
    st.limited_cells = kernels::k_omega_sources(model, cells, sources_);
    kernels::ScalarInputs in_k = transport_inputs(k_n_, k_old_, gamma_k_, sources_.k_u, sources_.k_p, relative_flux);
    kernels::set_time_step(in_k, bdf, dt);
    const ScalarSolveStats sk = transport_.solve(in_k, f_.tke, fill_k);
    st.passes += sw.passes + sk.passes;
    st.converged = st.converged && sw.converged && sk.converged;
  }
  st.floored_cells = kernels::floor_turbulence(cells, f_.tke, f_.omega, f_.fluid_fraction, k_ambient_,
                                               omega_ambient_, floor_factor);
  fill_k(f_.tke);
  fill_omega(f_.omega);
  Kokkos::deep_copy(k_old_, k_n_);
  Kokkos::deep_copy(omega_old_, omega_n_);
  update_viscosity();
  const kernels::ViscosityRatios r =
      kernels::max_viscosity_ratios(cells, f_.eddy_viscosity, f_.viscosity, f_.alpha, f_.fluid_fraction);
  st.max_ratio_water = r.water;
  st.max_ratio = r.all;
  const kernels::YPlus y = kernels::wetted_y_plus(surface_.count, wall_);
  st.y_plus_max = y.max;
  st.y_plus_mean = y.mean;
  Kokkos::fence();
  st.seconds = timer.seconds();
  return st;
}

}  // namespace plunge::solver
