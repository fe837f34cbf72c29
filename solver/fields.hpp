// The flow fields of a run on the MAC grid (docs/architecture.md section 2): velocity components on the
// faces normal to them; volume fraction, pressure, mixture properties and turbulence at centres.
#pragma once

#include "solver/grid.hpp"

#include <string>
#include <utility>
#include <vector>

namespace plunge::solver {

struct FlowFields {
  CellField alpha;           // water volume fraction [-]
  CellField pressure;        // p [Pa]
  CellField density;         // mixture density, eq (10) [kg/m^3]
  CellField viscosity;       // mixture dynamic viscosity, eq (10) [Pa s]
  CellField tke;             // k [m^2/s^2]            } with a turbulence model only
  CellField omega;           // specific dissipation [1/s] } (empty when laminar)
  CellField eddy_viscosity;  // mu_t [Pa s]            }
  CellField fluid_fraction;  // cut-cell fluid volume fraction (1: no body in the cell) [-]
  FaceField velocity;        // absolute velocity, components in grid axes [m/s]
  FaceField velocity_old;    // the velocity one step back (BDF2's u^{n-1}) [m/s]
  FaceField aperture;        // open-area fraction of each face [-]

  // `turbulent`: allocate k, omega and mu_t (a turbulence model computes them).
  explicit FlowFields(const Grid& grid, bool turbulent = false);
  bool turbulent() const { return tke.data() != nullptr; }

  // Named views for output and checkpoints (name, view, unit): k, omega and mu_t only when
  // computed.
  struct NamedCell { std::string name; CellField view; std::string unit; };
  struct NamedFace { std::string name; FaceField view; std::string unit; };
  std::vector<NamedCell> cell_fields() const;
  std::vector<NamedFace> face_fields() const;
};

// Pose of the grid (and of the body fixed in it) in the inertial frame.
struct Pose {
  double position[3] = {0, 0, 0};        // m: inertial position of the grid origin
  double quaternion[4] = {1, 0, 0, 0};   // w, x, y, z: rotation grid axes -> inertial axes
  // Inertial coordinates of a grid-frame point.
  void to_inertial(const double g[3], double out[3]) const;
};

}  // namespace plunge::solver
