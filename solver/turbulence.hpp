// The k-omega model in the time step (FlowSolver::update_turbulence; docs/turbulence.md): k and
// omega transported by the shared scalar transport (solver/scalar_transport.hpp) with the
// sources of kernels/k_omega.hpp, after the SIMPLE loop, with the step's final velocity; mu_t
// = rho k / omega then enters the next step's momentum through the effective viscosity mu + mu_t
// (the full stress of kernels/momentum.hpp) and the body's viscous loads.
//
// Each step is two Newton iterations on the sources: omega's destruction -beta omega^2 is
// linearised about the latest omega, and k's destruction and production take the latest omega
// and mu_t. The first iteration's linearisation about omega^n makes an O(dt^2) error per step,
// the second an O(dt^4) one, so two keep BDF2's second order (one would drop it to first).
#pragma once

#include <array>

#include "kernels/bdf.hpp"
#include "kernels/k_omega.hpp"
#include "kernels/scalar_transport.hpp"
#include "kernels/wall_function.hpp"
#include "solver/boundary.hpp"
#include "solver/case.hpp"
#include "solver/fields.hpp"
#include "solver/scalar_transport.hpp"

namespace plunge::solver {

struct TurbulenceStats {
  int passes = 0;                 // scalar-transport passes, k and omega, both iterations
  bool converged = true;          // every solve met its tolerance
  long limited_cells = 0;         // cells where the production limiter acted (last iteration)
  long floored_cells = 0;         // cells raised to the positive floor (0 by construction)
  double max_ratio_water = 0;     // largest mu_t / mu in the water (alpha >= 0.5)
  double max_ratio = 0;           // and over all fluid cells
  double y_plus_max = 0;          // first-cell y+ on the body's wetted surface (kernels::wetted_y_plus)
  double y_plus_mean = 0;         // its wetted-area mean
  double seconds = 0;             // wall time of the phase
};

class KOmegaModel {
 public:
  KOmegaModel(const Grid& grid, const Case& c, FlowFields& fields);

  // The cut cells' centroids (the transport's second-order stencils at the body; empty: none).
  void set_centroids(const kernels::CutCentroids& centroids) { centroids_ = centroids; }
  // The body's surface pieces (their cut cells, area vectors S out of the body, centroids): the
  // wall function's samples (docs/turbulence.md, section 3).
  void set_wall(int count, const IndexList3& cells, const VectorList& area_vector, const VectorList& centroid);
  // The wall function at the body for the current velocity and mixture, the body moving as
  // `frame` says: u*, y+ and the wall viscosity of the loads.
  // And on the domain's no-slip sides: omega's wall value, k's production and the wall viscosity
  // in their boundary cells (kernels::domain_wall_values).
  void update_wall(const Frame& frame);
  // k and omega at their ambient values (ghosts included) and their history; then
  // update_viscosity. Needs the mixture properties of the initial alpha.
  void initialise();
  // The ambient omega, mu_t = rho k / omega and the effective viscosity mu + mu_t for the current
  // mixture properties (called after each mixture update: rho changes with alpha).
  void update_viscosity();
  // k^{n+1}, omega^{n+1} from the step's final velocity; `relative_flux` holds its face volume
  // fluxes relative to the mesh (the convection), `bc` the boundary kinds.
  TurbulenceStats advance(double dt, const kernels::BdfCoefficients& bdf, const FaceField& relative_flux,
                          const BoundaryConditions& bc, const Frame& wall_frame);

  const CellField& effective_viscosity() const { return mu_eff_; }
  // rho u*^2 d / |du_t| per surface piece (empty without a body): the viscous loads' wall shear.
  const View1& wall_viscosity() const { return wall_.wall_viscosity; }
  // k^{n-1} and omega^{n-1}, which a checkpoint holds (BDF2's history).
  const CellField& tke_old() const { return k_old_; }
  const CellField& omega_old() const { return omega_old_; }
  // The domain walls' values of the last update_wall() (empty fields without a no-slip side;
  // omega and production also hold the body's wall cells').
  const kernels::DomainWallValues& domain_walls() const { return domain_wall_; }
  // The body's wall friction for the momentum predictor (empty without a body).
  const kernels::WallFriction& wall_friction() const { return wall_cells_.friction; }

 private:
  kernels::ScalarInputs transport_inputs(const CellField& phi_n, const CellField& phi_nm1, const CellField& gamma,
                                         const CellField& su, const CellField& sp, const FaceField& flux) const;

  const Grid& grid_;
  FlowFields& f_;
  BoundaryConditions ghosts_;  // the wall friction's ghosts (wrapped across periodic sides)
  kernels::KOmegaConstants constants_;
  double k_ambient_ = 0;        // m^2/s^2
  double omega_given_ = 0;      // 1/s; 0: from the viscosity ratio per cell
  double viscosity_ratio_ = 10;
  double damping_ = 0;                   // [turbulence] interface_damping (B)
  double phase_rho_[2], phase_mu_[2];    // water, air
  ScalarTransport transport_;
  CellField k_old_, omega_old_;  // phi^{n-1}
  CellField k_n_, omega_n_;      // phi^n during a step
  CellField omega_ambient_;      // the inflow and floor values of omega
  CellField k_ambient_field_;    // uniform k_ambient_ (the inflow ghosts read a field)
  CellField gamma_k_, gamma_omega_, mu_eff_;
  kernels::KOmegaSources sources_;
  kernels::CutCentroids centroids_;
  struct Wall {
    int count = 0;
    IndexList3 cells;
    VectorList area_vector, centroid;
  } surface_;
  kernels::CutWallValues wall_;
  kernels::CutWallCells wall_cells_;  // omega and production shared with domain_wall_
  std::array<bool, 6> no_slip_{};  // the domain sides with the wall function
  kernels::DomainWallValues domain_wall_;
  kernels::WallLaw law_;
  int adiabatic_sides_ = 0;  // the outlets: no diffusion through them (kernels::ScalarInputs)
};

}  // namespace plunge::solver
