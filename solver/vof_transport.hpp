// Transport of the water volume fraction alpha, eq (9) of the paper,
//   d alpha/dt + u.grad alpha = 0,
// by explicit finite volumes with the HRIC face value (Muzaferija and Peric; kernels/hric.hpp,
// docs/hric.md) in the form d alpha/dt + div(alpha u) - alpha div(u) = 0 with the face volume
// flux relative to the moving mesh. Why this scheme: it is the paper's, it keeps the interface
// within two or three cells without geometric reconstruction, and it is local, so it runs as a
// few stencil kernels on a GPU.
//
// One call of advance() covers a flow time step dt in sub-steps, each short enough that the
// interface Courant number stays below Options::max_interface_courant and the cell inflow
// Courant number below 1 (stability of the upwind part). The default 0.3 is HRIC's Co_l: the
// donor cells near the interface then never enter the Courant blend towards upwind, which
// otherwise smears an interface moving diagonally to the grid (docs/hric.md: shape error 0.20
// against 0.06 at 0.5 and 0.3); explicit HRIC itself is bounded in 1D up to 0.5.
// Boundedness in multi-D comes from a flux-corrected-transport limiter on the HRIC part of each
// face flux (kernels/vof.hpp), which keeps alpha in [0, 1] without clipping, so water is
// conserved to round-off apart from boundary fluxes and the alpha div(u) term.
#pragma once

#include "kernels/hric.hpp"
#include "kernels/green_gauss.hpp"
#include "solver/grid.hpp"

#include <functional>

namespace plunge::solver {

struct VofStats {
  int substeps = 0;
  double max_interface_courant = 0;  // largest interface Courant number of any sub-step
  // Water volume change minus the net boundary inflow of water [m^3]: round-off plus the
  // divergence_volume below (zero for a solenoidal flux).
  double mass_error = 0;
  double relative_mass_error = 0;  // mass_error / initial water volume (0 if there is no water)
  double min_alpha = 0, max_alpha = 0;  // over interior cells after the step
  double boundary_inflow = 0;     // net water volume that entered through the boundary [m^3]
  double divergence_volume = 0;   // water volume added by the alpha div(F) dt correction [m^3]
  double initial_volume = 0;      // water volume before the step [m^3]
};

class VofTransport {
 public:
  // The face value: HRIC (the paper's), or the geometric PLIC slab of kernels/plic.hpp.
  enum class Scheme { hric, plic };

  struct Options {
    Scheme scheme = Scheme::hric;
    double max_interface_courant = 0.3;
    bool interface_angle_correction = true;
    kernels::HricVariant variant = kernels::HricVariant::standard;
    double courant_lower = 0.3;  // HRIC Courant blend: full HRIC below, upwind above courant_upper
    double courant_upper = 0.7;
    // d alpha/dt + div(alpha u) - alpha div(u) = 0 (true) or the bare conservative form (false,
    // bounded only for a solenoidal flux).
    bool divergence_correction = true;
    // The FCT limiter on the HRIC part of the fluxes; off only to show what it prevents.
    bool flux_limiter = true;
    double interface_tolerance = 1e-6;  // interface cells: tolerance < alpha < 1 - tolerance
    int max_substeps = 100000;
  };

  VofTransport(const Grid& grid, Options opt);

  // alpha: cell field with ghosts (in/out); face_flux: volume flux per face [m^3/s] relative to
  // the mesh and weighted by apertures (boundary faces set by the caller: zero at walls);
  // fluid_fraction: cell fluid volume fraction (the cell's volume is V * fluid_fraction);
  // fill_ghosts: fills alpha's ghost layers, called before each sub-step.
  // Throws std::invalid_argument for bad arguments and std::runtime_error for a non-finite flux or
  // more than max_substeps sub-steps.
  VofStats advance(const CellField& alpha, const FaceField& face_flux, const CellField& fluid_fraction, double dt,
                   const std::function<void(const CellField&)>& fill_ghosts);

  const Options& options() const { return opt_; }

 private:
  void check_extents(const CellField& alpha, const FaceField& face_flux, const CellField& fluid_fraction) const;

  Options opt_;
  GridMetric metric_;
  IndexBox cells_;
  IndexBox faces_[3];
  kernels::HricParams hric_;
  // Workspace, allocated once.
  View3 nodes_;
  kernels::CellVector gradient_;
  CellField outflow_rate_, r_plus_, r_minus_;
  FaceField water_;  // antidiffusive part, then the limited water volume per face [m^3]
};

}  // namespace plunge::solver
