// The memory estimate of a run (memory_estimate.hpp). Host-only: includes no Kokkos header.
//
// Every field below is a Kokkos view of doubles on the padded grid (two ghost layers a side), made
// once and held for the whole run; each count names the code that allocates it. A cell field has
// P = prod (n_d + 4) values, a face field sum_d P (n_d + 5) / (n_d + 4) (one more layer along
// its normal), a node field prod (n_d + 5). Counted in doubles per padded cell, for the
// mg_pcg solver, "line_average" gravity and "mass" transport (the defaults):
//   FlowFields (solver/fields.cpp)                 5 cell + 3 face      = 14
//     k, omega, mu_t ([turbulence] model = "k_omega") 3 cell             =  3
//     and its copy at the peak ([output] snapshot_at_peak)             = 14 (17)
//   k-omega model (solver/turbulence.cpp): histories, ambient values, diffusivities, mu + mu_t,
//     four sources 13 cell; its ScalarTransport's phi_k and gradient 4 cell = 17; with a body,
//     the cut cells' centroids 3 cell + 6 face components (2 face)      =  9, and the wall
//     friction and its normal 4 cell                                      =  4; the wall cells'
//     omega and production 2 cell (with a no-slip side or a body)        =  2; with a no-slip
//     side, the domain walls' viscosity 1 cell                           =  1
//   FlowSolver work (solver/flow_solver.cpp)       4 face + 3 cell      = 15   (u_n, u_iter, u_star, flux; rhs, p_corr, surface_outflow)
//     density_old (momentum_transport = "mass")    1 cell               =  1
//     outlet pressures held, target, delta         3 face               =  9
//     gravity weights (line_average, g > 0)        1 cell + 1 face      =  4
//     Poisson operator beta, conductance           2 face               =  6
//   PressureSolver r, p, q, inv_diag (always)      4 cell               =  4
//   VofTransport (solver/vof_transport.cpp)        6 cell + 1 face + 1 node = 10
//   MultigridPcg r, z, p, q, inv_diag, level-0 tmp 6 cell               =  6
//     coarse levels: beta, conductance, b, x, tmp  2 face + 3 cell per coarse cell, whose count
//                    halves per coarsened axis: 1/7 of the fine grid in 3D, 1/3 in 2D = 9/7 or 3
//   fluid response potentials (a free body with the computed added mass): 1 cell per unit
//     motion, at most 3 translations and 3 rotations (2 and 1 in 2D)
//   body (bodies/cut_cells.cpp): vof_fraction 1 cell and surface_index 1 int, held; node phi
//     1 node, has_surface and the fluid parts' count 2 int while the cut cells are computed, with
//     the fields above held = 3.5; an STL body adds its lattice phi, prod (s (n_d + 4) + 1) with s = 2 sub-cells, twice
//     (the host table and the view), for the start-up too (16 per cell in 3D)
// That is about 73.5 doubles, 588 bytes, per padded cell for an analytic body in 3D, laminar. Left out: the
// body's surface lists (one entry per cut cell), the 1-D metric, the coarsest level's dense
// inverse (at most 64 x 64), the output's copy of one field's interior at a time.
#include "solver/memory_estimate.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace plunge::solver {

namespace {
struct Sizes {
  double cell = 0, face = 0, node = 0;  // values in one cell, face and node field
};

Sizes sizes_of(const long (&n)[3]) {
  Sizes s;
  const int g = grid_ghost_layers;
  s.cell = 1;
  s.node = 1;
  for (int d = 0; d < 3; ++d) {
    s.cell *= double(n[d] + 2 * g);
    s.node *= double(n[d] + 2 * g + 1);
  }
  for (int d = 0; d < 3; ++d) s.face += s.cell / double(n[d] + 2 * g) * double(n[d] + 2 * g + 1);
  return s;
}
}  // namespace

MemoryEstimate estimate_memory(const Case& c) {
  MemoryEstimate e;
  const char* names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) e.cells[d] = static_cast<long>(build_axis_nodes(c.axis[d], names[d]).size()) - 1;
  const Sizes s = sizes_of(e.cells);
  e.padded_cells = s.cell;
  const bool is_2d = e.cells[1] == 1;

  struct Part {
    const char* name;
    double values;
  };
  std::vector<Part> parts;
  const bool k_omega = c.turbulence.model == TurbulenceModel::k_omega;
  const double fields = (k_omega ? 8 : 5) * s.cell + 3 * s.face;
  parts.push_back({"FlowFields", fields});
  if (!c.output.snapshot_at_peak.empty()) parts.push_back({"fields at the peak", fields});
  bool no_slip = false;  // the domain walls' treatment (kernels::DomainWallValues)
  for (BoundaryKind k : c.boundaries.side) no_slip = no_slip || k == BoundaryKind::wall_no_slip;
  const bool body = c.body.type != BodyType::none;
  if (k_omega)
    parts.push_back({"k-omega", (17 + (no_slip ? 1 : 0) + (no_slip || body ? 2 : 0)) * s.cell +
                                    (body ? 7 * s.cell + 2 * s.face : 0)});
  double flow = 4 * s.face + 3 * s.cell + 3 * s.face + 2 * s.face;
  if (c.solver.momentum_transport == MomentumTransport::mass) flow += s.cell;
  if (c.solver.gravity_density == GravityDensity::line_average && c.fluids.gravity > 0) flow += s.cell + s.face;
  parts.push_back({"flow solver", flow});
  parts.push_back({"pressure CG", 4 * s.cell});
  parts.push_back({"VOF", 6 * s.cell + s.face + s.node});
  if (c.solver.pressure_solver == PressureSolverKind::mg_pcg) {
    double mg = 6 * s.cell;
    long n[3] = {e.cells[0], e.cells[1], e.cells[2]};
    // The hierarchy's coarsening (solver/multigrid.cpp): every axis with more than one cell
    // halves, down to at most 64 cells.
    while (double(n[0]) * n[1] * n[2] > 64) {
      bool any = false;
      for (int d = 0; d < 3; ++d)
        if (n[d] > 1) n[d] = (n[d] + 1) / 2, any = true;
      if (!any) break;
      const Sizes l = sizes_of(n);
      mg += 2 * l.face + 3 * l.cell;
    }
    parts.push_back({"multigrid", mg});
  }
  bool computed_added_mass = c.motion.mode == MotionMode::free && c.body.type != BodyType::none;
  for (double m : c.body.added_mass) computed_added_mass = computed_added_mass && !(m > 0);
  if (computed_added_mass) {
    bool translation = false, rotation = false;
    for (const auto& dof : c.motion.free_dofs) {
      if (dof == "surge" || dof == "sway" || dof == "heave") translation = true;
      if (dof == "roll" || dof == "pitch" || dof == "yaw") rotation = true;
    }
    const int motions = (translation ? (is_2d ? 2 : 3) : 0) + (rotation ? (is_2d ? 1 : 3) : 0);
    if (motions) parts.push_back({"added-mass potentials", motions * s.cell});
  }
  if (c.body.type != BodyType::none) {
    double body = 3 * 0.5 * s.cell + s.cell + s.node;  // three int fields, vof_fraction, node phi
    if (c.body.type == BodyType::stl) {
      const int sub = 2;  // bodies::CutCellOptions::subdivisions
      double lattice = 1;
      for (int d = 0; d < 3; ++d) lattice *= double(sub * (e.cells[d] + 2 * grid_ghost_layers) + 1);
      body += 2 * lattice;
    }
    parts.push_back({"body", body});
  }
  double total = 0;
  std::ostringstream b;
  b.precision(3);
  for (const Part& p : parts) {
    total += p.values;
    b << (total == p.values ? "" : ", ") << p.name << " " << p.values / s.cell;
  }
  e.bytes = 8 * total;
  e.doubles_per_cell = total / s.cell;
  e.breakdown = b.str();
  return e;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  return double(pages) * double(page);
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000 && u < 5) bytes /= 1000, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

}  // namespace plunge::solver
