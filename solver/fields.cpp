#include "solver/fields.hpp"

namespace plunge::solver {

FlowFields::FlowFields(const Grid& grid, bool turbulent)
    : alpha(grid.make_cell_field("fields::alpha")),
      pressure(grid.make_cell_field("fields::pressure")),
      density(grid.make_cell_field("fields::density")),
      viscosity(grid.make_cell_field("fields::viscosity")),
      fluid_fraction(grid.make_cell_field("fields::fluid_fraction")),
      velocity(grid.make_face_field("fields::velocity")),
      velocity_old(grid.make_face_field("fields::velocity_old")),
      aperture(grid.make_face_field("fields::aperture")) {
  if (turbulent) {
    tke = grid.make_cell_field("fields::tke");
    omega = grid.make_cell_field("fields::omega");
    eddy_viscosity = grid.make_cell_field("fields::eddy_viscosity");
  }
  Kokkos::deep_copy(fluid_fraction, 1.0);
  Kokkos::deep_copy(aperture.x, 1.0);
  Kokkos::deep_copy(aperture.y, 1.0);
  Kokkos::deep_copy(aperture.z, 1.0);
}

std::vector<FlowFields::NamedCell> FlowFields::cell_fields() const {
  std::vector<NamedCell> out{
      {"alpha", alpha, "-"}, {"p", pressure, "Pa"}, {"density", density, "kg/m^3"}, {"viscosity", viscosity, "Pa s"}};
  if (turbulent()) {
    out.push_back({"k", tke, "m^2/s^2"});
    out.push_back({"omega", omega, "1/s"});
    out.push_back({"mu_t", eddy_viscosity, "Pa s"});
  }
  out.push_back({"fluid_fraction", fluid_fraction, "-"});
  return out;
}

std::vector<FlowFields::NamedFace> FlowFields::face_fields() const {
  return {{"velocity", velocity, "m/s"}, {"velocity_old", velocity_old, "m/s"}, {"aperture", aperture, "-"}};
}

void Pose::to_inertial(const double g[3], double out[3]) const {
  const double w = quaternion[0], x = quaternion[1], y = quaternion[2], z = quaternion[3];
  // Rotation matrix of a unit quaternion.
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int a = 0; a < 3; ++a) out[a] = position[a] + r[a][0] * g[0] + r[a][1] * g[1] + r[a][2] * g[2];
}

}  // namespace plunge::solver
