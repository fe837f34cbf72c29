// Every kernel of kernels/*.hpp and bodies/ called once on a tiny grid (4 x 3 x 4 cells), so that
// one translation unit instantiates every KOKKOS_LAMBDA and template: the CUDA compile check of
// scripts/build.sh (PLUNGE_BACKEND=cuda: nvcc sees each kernel, no GPU needed to compile), and on
// the host backends a test that runs them all (ctest KernelCheck.AllKernelsRun). It checks that the
// kernels compile and run in bounds, not their values: the unit tests do that.
//
// It also prints the size of the structs kernels capture by value: Kokkos' CUDA backend passes a
// kernel's functor as a launch argument only below 512 bytes and copies larger ones into constant
// memory first (Kokkos_Cuda_KernelLaunch.hpp, CudaTraits::ConstantMemoryUseThreshold).
#include "bodies/cut_cells.hpp"
#include "bodies/geometry.hpp"
#include "bodies/stl_surface.hpp"
#include "kernels/body_force.hpp"
#include "kernels/boundary_fill.hpp"
#include "kernels/divergence.hpp"
#include "kernels/gravity_density.hpp"
#include "kernels/green_gauss.hpp"
#include "kernels/hric.hpp"
#include "kernels/initial_fields.hpp"
#include "kernels/k_omega.hpp"
#include "kernels/mg_coarsen.hpp"
#include "kernels/mg_smooth.hpp"
#include "kernels/mg_transfer.hpp"
#include "kernels/mixture.hpp"
#include "kernels/momentum.hpp"
#include "kernels/multigrid.hpp"
#include "kernels/plane_cut.hpp"
#include "kernels/plic.hpp"
#include "kernels/poisson.hpp"
#include "kernels/pressure_cg.hpp"
#include "kernels/projection.hpp"
#include "kernels/reductions.hpp"
#include "kernels/scalar_transport.hpp"
#include "kernels/stream_triad.hpp"
#include "kernels/vof.hpp"
#include "kernels/wall_function.hpp"
#include "solver/grid.hpp"

#include <cstdio>
#include <string>

namespace plunge::kernel_check {

using namespace plunge::kernels;

solver::AxisSpec uniform_axis(double lo, double hi, int cells) {
  solver::AxisSpec a;
  a.lo = lo;
  a.hi = hi;
  a.cells = cells;
  return a;
}

// The fields of one tiny grid, filled with values that keep every kernel finite.
struct Fields {
  explicit Fields(const solver::Grid& grid)
      : grid(grid),
        alpha(grid.make_cell_field("check::alpha")),
        fluid_fraction(grid.make_cell_field("check::fluid_fraction")),
        rho(grid.make_cell_field("check::rho")),
        mu(grid.make_cell_field("check::mu")),
        p(grid.make_cell_field("check::p")),
        b(grid.make_cell_field("check::b")),
        x(grid.make_cell_field("check::x")),
        r(grid.make_cell_field("check::r")),
        q(grid.make_cell_field("check::q")),
        inv_diag(grid.make_cell_field("check::inv_diag")),
        outflow_rate(grid.make_cell_field("check::outflow_rate")),
        r_plus(grid.make_cell_field("check::r_plus")),
        r_minus(grid.make_cell_field("check::r_minus")),
        u(grid.make_face_field("check::u")),
        u_old(grid.make_face_field("check::u_old")),
        flux(grid.make_face_field("check::flux")),
        water(grid.make_face_field("check::water")),
        antidiffusive(grid.make_face_field("check::antidiffusive")),
        aperture(grid.make_face_field("check::aperture")),
        face_values(grid.make_face_field("check::face_values")) {
    const IndexBox all = grid.range(solver::Range::with_ghosts);
    fill(all, alpha, 0.5);
    fill(all, fluid_fraction, 1.0);
    fill(all, rho, 500.0);
    fill(all, mu, 1e-3);
    fill(all, p, 1.0);
    fill(all, b, 1.0);
    fill(all, inv_diag, 1.0);
    fill(all, r_plus, 1.0);
    fill(all, r_minus, 1.0);
    for (int d = 0; d < 3; ++d) {
      Kokkos::deep_copy(u[d], 0.1);
      Kokkos::deep_copy(u_old[d], 0.1);
      Kokkos::deep_copy(flux[d], 1e-4);
      Kokkos::deep_copy(aperture[d], 1.0);
    }
  }

  const solver::Grid& grid;
  CellField alpha, fluid_fraction, rho, mu, p, b, x, r, q, inv_diag, outflow_rate, r_plus, r_minus;
  FaceField u, u_old, flux, water, antidiffusive, aperture, face_values;
};

PoissonOperator poisson_operator(const solver::Grid& grid, const Fields& f, const std::string& label) {
  PoissonOperator op;
  op.metric = grid.metric();
  op.beta = grid.make_face_field(label + "beta");
  op.conductance = grid.make_face_field(label + "conductance");
  op.cells = grid.range(solver::Range::interior);
  op.dirichlet[side_z_hi] = 1;
  poisson_face_coefficients(op.cells, f.rho, f.aperture, op.beta);
  poisson_conductances(op);
  return op;
}

void boundary_and_initial_kernels(const solver::Grid& grid, Fields& f) {
  const GridMetric& g = grid.metric();
  const IndexBox cells = grid.range(solver::Range::interior);
  LevelPlane level;
  level.offset = -0.5;
  undisturbed_water_fraction(cells, g, level, f.fluid_fraction, f.alpha);
  for (int side = 0; side < 6; ++side) {
    fill_cell_ghosts(g, f.alpha, side, CellGhost::undisturbed_alpha, level, f.flux[side / 2]);
    fill_cell_ghosts(g, f.x, side, CellGhost::inflow_values, level, f.flux[side / 2], f.r);
    for (int c = 0; c < 3; ++c) fill_velocity_ghosts(g, f.u[c], c, side, VelocityGhost::inlet, 0.1);
    outlet_hydrostatic_pressure(g, f.face_values[side / 2], side, level, 1000.0, 1.0, 9.81);
    extrapolate_outlet_face(g, f.u[side / 2], side);
  }
  Kokkos::View<WaterBoxDevice*, MemSpace> boxes("check::boxes", 1);
  auto boxes_h = Kokkos::create_mirror_view(boxes);
  boxes_h(0) = WaterBoxDevice{{0, 0, 0}, {0.5, 1, 0.75}};
  Kokkos::deep_copy(boxes, boxes_h);
  initial_water_fraction(cells, g, f.alpha, true, 0.5, boxes);
  remove_water_in_solid(cells, f.alpha, f.fluid_fraction);
  hydrostatic_pressure(cells, g, f.p, 0.5, 1000.0, 1.0, 9.81);
  mixture_properties(grid.range(solver::Range::with_ghosts), f.alpha, f.rho, f.mu, PhaseProperties{1000.0, 1.0, 1e-3, 1.8e-5});
}

void vof_kernels(const solver::Grid& grid, Fields& f) {
  const GridMetric& g = grid.metric();
  const IndexBox cells = grid.range(solver::Range::interior);
  const Real dt = 1e-3;
  CellVector grad{grid.make_cell_field("check::grad_x"), grid.make_cell_field("check::grad_y"),
                  grid.make_cell_field("check::grad_z")};
  View3 node = make_node_field("check::node", g);
  green_gauss_gradient(cells, g, f.alpha, node, grad);
  vof_courant_rates(cells, g, f.flux, f.fluid_fraction, f.outflow_rate);
  interface_outflow_rate(cells, f.alpha, f.outflow_rate, 1e-6);
  const HricParams params;
  for (int d = 0; d < 3; ++d) {
    hric_flux(d, grid.faces(d), g, f.alpha, f.flux[d], f.outflow_rate, grad, dt, params, f.antidiffusive[d]);
    plic_flux(d, grid.faces(d), g, f.alpha, f.flux[d], f.outflow_rate, grad, f.fluid_fraction, dt, 1e-6, params,
              f.antidiffusive[d]);
  }
  fct_limiter_factors(cells, g, f.alpha, f.flux, f.antidiffusive, f.fluid_fraction, dt, true, f.r_plus, f.r_minus);
  for (int d = 0; d < 3; ++d)
    limit_flux(d, grid.faces(d), f.alpha, f.flux[d], f.antidiffusive[d], f.r_plus, f.r_minus, dt, f.water[d]);
  vof_update(cells, g, f.alpha, f.flux, f.water, f.fluid_fraction, dt, true);
  boundary_water_inflow(g, f.water);
  water_volume(cells, g, f.alpha, f.fluid_fraction);
  alpha_bounds(cells, f.alpha);
  CellField offset = grid.make_cell_field("check::plane_offset");
  const Real normal[3] = {0, 0, 1};
  settled_plane_offsets(cells, g, f.alpha, normal, offset);
  FaceField rho_g = grid.make_face_field("check::rho_g");
  for (int d = 0; d < 3; ++d) gravity_face_density(d, grid.faces(d), g, offset, normal, 1000.0, 1.0, rho_g[d]);
}

void momentum_kernels(const solver::Grid& grid, Fields& f) {
  MomentumInputs in;
  in.g = grid.metric();
  in.uk = f.u;
  in.un = f.u;
  in.unm1 = f.u_old;
  in.rho = f.rho;
  in.mu = f.mu;
  in.p = f.p;
  in.rho_old = f.rho;
  in.gravity[0] = in.gravity[1] = 0;
  in.gravity[2] = -9.81;
  in.aperture = f.aperture;
  in.c0 = 1.5;
  in.c1 = -2;
  in.c2 = 0.5;
  in.inv_dt = 1e3;
  in.relax = 1;
  in.is_2d = 0;
  View3 out = grid.make_face_field("check::row_residual").x;
  for (int c = 0; c < 3; ++c) {
    IndexBox box = grid.faces(c);
    box.begin[c] += 1;
    box.end[c] -= 1;
    const FaceField iterate = grid.make_face_field("check::momentum_x");
    const View3 x = iterate[c];
    Kokkos::deep_copy(x, f.u[c]);
    momentum_sweep(in, c, box, x, 0);
    momentum_residual(in, c, box, x);
    if (c == 0) momentum_row_residual(in, c, box, x, out);
  }
}

// The scalar transport (k, omega): the sweep, the residual, the cut cells' gradient, the total,
// with every optional input given so that each branch is compiled.
void scalar_kernels(const solver::Grid& grid, Fields& f) {
  const IndexBox cells = grid.range(solver::Range::interior);
  ScalarInputs in;
  in.g = grid.metric();
  in.phi_k = f.r;
  in.phi_n = f.x;
  in.phi_nm1 = f.x;
  in.flux = f.flux;
  in.aperture = f.aperture;
  in.fluid_fraction = f.fluid_fraction;
  in.diffusivity = f.mu;
  in.capacity = f.rho;
  in.source_u = f.b;
  in.source_p = f.inv_diag;
  in.c0 = 1.5, in.c1 = -2, in.c2 = 0.5, in.inv_dt = 1e3;
  for (int b = 0; b < 3; ++b) {
    in.centroids.cell.v[b] = grid.make_cell_field("check::centroid");
    in.grad.v[b] = grid.make_cell_field("check::grad");
    for (int a = 0; a < 3; ++a)
      if (a != b) in.centroids.face[a][b] = grid.make_face_field("check::face_centroid")[a];
  }
  scalar_gradient(in, cells, f.r, in.grad);
  scalar_sweep(in, cells, f.q, 0);
  scalar_residual(in, cells, f.q);
  scalar_total(cells, grid.metric(), f.q, f.fluid_fraction);
  // The k-omega model's kernels on the same fields (k = x, omega = r).
  KOmegaInputs model;
  model.g = grid.metric();
  model.velocity = f.u;
  model.k = f.x, model.omega = f.r, model.rho = f.rho, model.mu_t = f.mu;
  model.fluid_fraction = f.fluid_fraction;
  const KOmegaSources out{f.b, f.q, f.p, f.outflow_rate};
  k_omega_sources(model, cells, out);
  // The domain walls' values, and the sources with them (the held omega, the wall production).
  const DomainWallValues walls{grid.make_cell_field("check::wall_omega"), grid.make_cell_field("check::wall_production"),
                               grid.make_cell_field("check::wall_viscosity")};
  const KOmegaConstants constants;
  domain_wall_values(grid.metric(), 4, f.u, f.rho, f.mu, f.fluid_fraction, constants.beta0, constants.beta_star0,
                     WallLaw(), 0, walls);
  domain_wall_ghost_viscosity(grid.metric(), 4, walls.viscosity, f.r_minus);
  model.wall_omega = walls.omega;
  model.wall_production = walls.production;
  k_omega_sources(model, cells, out);
  eddy_viscosity(cells, f.x, f.r, f.rho, f.fluid_fraction, f.r_plus);
  turbulent_diffusivity(cells, f.mu, f.r_plus, 0.5, f.r_minus);
  ambient_omega(cells, 0.1, 10, 0, f.rho, f.mu, f.r_plus);
  floor_turbulence(cells, f.x, f.r, f.fluid_fraction, 1e-3, f.r_plus, 1e-10);
  max_viscosity_ratios(cells, f.r_plus, f.mu, f.x, f.fluid_fraction);
}

// The wall treatment (its point functions through the kernel that samples them).
void wall_function_kernels() {
  const View1 speed("check::speed", 4), distance("check::distance", 4), nu("check::nu", 4), u_star("check::u_star", 4),
      omega("check::omega", 4);
  Kokkos::deep_copy(speed, 1.0);
  Kokkos::deep_copy(distance, 5e-4);
  Kokkos::deep_copy(nu, 1e-6);
  const KOmegaConstants c;
  wall_values(speed, distance, nu, c.beta0, c.beta_star0, WallLaw(), u_star, omega);
}

void pressure_kernels(const solver::Grid& grid, Fields& f) {
  const GridMetric& g = grid.metric();
  const IndexBox cells = grid.range(solver::Range::interior);
  const PoissonOperator op = poisson_operator(grid, f, "check::fine_");
  poisson_apply(op, f.x, f.q);
  poisson_apply_dot(op, f.x, f.q);
  poisson_inverse_diagonal(op, f.inv_diag);
  add_dirichlet_values(op, f.face_values, f.b);
  // Jacobi-preconditioned CG.
  const Sums<3> rz = cg_residual_jacobi(op, f.b, 0.0, f.x, f.inv_diag, f.r, f.p);
  cg_update_jacobi(cells, 0.1, f.p, f.q, f.inv_diag, f.x, f.r);
  cg_direction_jacobi(cells, 0.5, f.r, f.inv_diag, f.p);
  cg_update(cells, 0.1, f.p, f.q, f.x, f.r);
  cg_direction(cells, 0.5, f.r, f.p);
  unknowns_sum(cells, f.inv_diag, f.b);
  remove_volume_mean(op, f.inv_diag, f.x);
  (void)rz;
  // Multigrid: a "coarse" level of the same size (no axis coarsened) exercises every transfer.
  MgCoarsening same;
  PoissonOperator coarse = poisson_operator(grid, f, "check::coarse_");
  mg_coarse_operator(op, same, mg_face_average, coarse);
  mg_coarse_operator(op, same, mg_series, coarse);
  CellField scratch = grid.make_cell_field("check::scratch");
  mg_smooth_rb(op, f.b, f.x, 1, true, true);
  mg_smooth_rb(op, f.b, f.x, 1, false, false);
  mg_smooth_jacobi(op, f.b, f.x, f.r, 0.8);
  mg_smooth_jacobi_first(op, f.b, f.x, 0.8);
  mg_smooth_line<0>(op, f.b, f.x, scratch, 0);
  mg_smooth_line<1>(op, f.b, f.x, scratch, 1);
  mg_smooth_line<2>(op, f.b, f.x, scratch, 0);
  mg_copy(cells, f.x, f.q);
  mg_residual(op, f.b, f.x, f.r);
  mg_restrict(cells, f.r, same, cells, f.q);
  mg_prolong_add(cells, cells, same, f.q, f.x);
  const int n = static_cast<int>(cells.size());
  MgDense inverse("check::mg_inverse", n, n);
  mg_coarse_solve(cells, inverse, f.b, f.x);
  mg_cg_sums(cells, f.r, f.x, f.inv_diag);
  mg_cg_direction(cells, 0.5, f.x, 0.0, f.inv_diag, f.p);
  (void)g;
}

void projection_kernels(const solver::Grid& grid, Fields& f) {
  const GridMetric& g = grid.metric();
  const IndexBox cells = grid.range(solver::Range::interior);
  const Frame frame;
  for (int c = 0; c < 3; ++c) {
    face_volume_flux(g, grid.faces(c), c, f.u[c], f.aperture[c], frame, f.flux[c]);
    correct_velocity(g, grid.faces(c), c, f.u[c], f.p, f.rho, 1e-3, 0, 1, f.face_values[c]);
    enforce_closed_faces(g, grid.faces(c), c, f.u[c], f.aperture[c], frame);
  }
  pressure_rhs(g, cells, f.flux, 1e3, f.b);
  max_divergence(g, cells, f.flux, f.b);
  max_courant(g, cells, f.u, 1e-3, frame, f.alpha, 0.5);
  max_phase_speeds(cells, f.u, f.alpha, 0);
  count_non_finite(cells, f.p);
  max_abs(cells, f.p);
  max_abs_difference(cells, f.p, f.b);
  add_scaled(cells, f.p, 0.5, f.b);
  discrete_hydrostatic_pressure(g, f.p, f.rho, -9.81, 1, 0.0, f.u.z);
  CellField div = grid.make_cell_field("check::divergence");
  divergence(cells, g, f.u, div);
  // Reductions and BLAS-1.
  dot(cells, f.p, f.b);
  norm2(cells, f.p);
  norm_max(cells, f.p);
  sum(cells, f.p);
  axpy(cells, 0.5, f.b, f.p);
  xpby(cells, f.b, 0.5, f.p);
  fill(cells, f.q, 0.0);
  View1 a("check::triad_a", 16), b("check::triad_b", 16), c("check::triad_c", 16);
  stream_triad(a, b, c, 2.0);
}

// A closed tetrahedron inside the grid (grid coordinates), counter-clockwise seen from outside.
bodies::TriangleMesh tetrahedron() {
  bodies::TriangleMesh mesh;
  mesh.source = "check::tetrahedron";
  mesh.vertices = {{0.3, 0.3, 0.3}, {0.7, 0.3, 0.3}, {0.3, 0.7, 0.3}, {0.3, 0.3, 0.7}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

void body_kernels(const solver::Grid& grid, Fields& f) {
  const GridMetric& g = grid.metric();
  bodies::BodyShape shape;
  shape.add(bodies::make_wedge(30, 0.3));
  shape.add(bodies::make_sphere(0.2));
  shape.placement = bodies::RigidTransform::pitched(5, 0.5, 0.5, 0.6);
  bodies::PointView points("check::points", 2);
  View1 phi("check::phi", 2);
  bodies::evaluate_sdf(shape, points, phi);

  const bodies::CutCellGeometry from_shape = bodies::compute_cut_cells(g, shape, f.fluid_fraction, f.aperture);
  const bodies::TriangleMesh mesh = tetrahedron();
  bodies::compute_cut_cells(g, mesh, f.fluid_fraction, f.aperture);
  const bodies::LatticeSampler sampler = bodies::mesh_lattice_sdf(mesh, g, 2);
  bodies::CutCellOptions options;
  options.subdivisions = 2;
  bodies::compute_cut_cells(g, sampler, f.fluid_fraction, f.aperture, options);

  const bodies::EmbeddedSurface& s = from_shape.surface;
  const Real about[3] = {0.5, 0.5, 0.5};
  pressure_loads(s.size, s.cell, s.area_vector, s.centroid, f.p, about);
  viscous_loads(g, s.size, s.cell, s.area_vector, s.centroid, f.u, f.mu, Frame(), 0, about);
  // The k-omega model's wall function on the same pieces, and its loads.
  const int pieces = s.size > 0 ? s.size : 1;
  const CutWallValues wall{View1("check::u_star", pieces), View1("check::y_plus", pieces),
                           View1("check::mu_w", pieces), View1("check::wetted", pieces)};
  CutWallCells wall_cells;
  wall_cells.omega = grid.make_cell_field("check::wall_omega");
  wall_cells.production = grid.make_cell_field("check::wall_production");
  wall_cells.friction.coefficient = grid.make_cell_field("check::wall_friction");
  for (int a = 0; a < 3; ++a) wall_cells.friction.normal[a] = grid.make_cell_field("check::wall_friction_normal");
  cut_cell_wall_values(g, s.size, s.cell, s.area_vector, s.centroid, f.u, f.aperture, f.rho, f.mu, f.x, Frame(), 0, WallLaw(),
                       Real(0.072), Real(0.09), wall, wall_cells);
  wetted_y_plus(s.size, wall);
  viscous_loads(g, s.size, s.cell, s.area_vector, s.centroid, f.u, f.mu, Frame(), 0, about, wall.wall_viscosity);
  Kokkos::View<int*, MemSpace> entries("check::probe_entries", s.size > 0 ? 1 : 0);
  Kokkos::View<Real*, MemSpace> values("check::probe_values", entries.extent(0));
  probe_pressures(entries, s.cell, f.p, values);
  add_embedded_surface_flux(s.size, s.cell, s.area_vector, s.centroid, Frame(), 1.0, f.b);
}

void print_sizes() {
  std::printf("Sizes of the structs kernels capture by value (bytes; CUDA's launch-argument limit in\n"
              "Kokkos is 512, above it the functor goes through constant memory):\n");
  std::printf("  View1 %zu, View3 %zu, FaceField %zu, IndexBox %zu, Frame %zu\n", sizeof(View1), sizeof(View3),
              sizeof(FaceField), sizeof(IndexBox), sizeof(Frame));
  std::printf("  GridMetric %zu, PoissonOperator %zu, MomentumInputs %zu, MgCoarsening %zu\n", sizeof(GridMetric),
              sizeof(PoissonOperator), sizeof(MomentumInputs), sizeof(MgCoarsening));
  std::printf("  bodies::BodyShape %zu, bodies::Primitive %zu, bodies::ShapeSampler %zu, bodies::LatticeSampler %zu\n",
              sizeof(bodies::BodyShape), sizeof(bodies::Primitive), sizeof(bodies::ShapeSampler),
              sizeof(bodies::LatticeSampler));
  std::printf("  Policy3 %zu (an MDRange kernel's functor holds its policy too)\n", sizeof(Policy3));
}

int run() {
  const solver::Grid grid(uniform_axis(0, 1, 4), uniform_axis(0, 1, 3), uniform_axis(0, 1, 4));
  Fields f(grid);
  boundary_and_initial_kernels(grid, f);
  vof_kernels(grid, f);
  momentum_kernels(grid, f);
  scalar_kernels(grid, f);
  wall_function_kernels();
  pressure_kernels(grid, f);
  projection_kernels(grid, f);
  body_kernels(grid, f);
  Kokkos::fence();
  std::printf("every kernel ran once on a %d x %d x %d grid\n", grid.cells(0), grid.cells(1), grid.cells(2));
  return 0;
}

}  // namespace plunge::kernel_check

// --sizes: print the sizes only (needs no device, so it runs on a machine without a GPU too).
int main(int argc, char** argv) {
  plunge::kernel_check::print_sizes();
  if (argc > 1 && std::string(argv[1]) == "--sizes") return 0;
  Kokkos::initialize(argc, argv);
  int result = 0;
  {
    result = plunge::kernel_check::run();
  }
  Kokkos::finalize();
  return result;
}
