#include "solver/vof_transport.hpp"

#include "kernels/plic.hpp"
#include "kernels/vof.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace plunge::solver {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void option_error(const std::string& what) {
  throw std::invalid_argument("VofTransport::Options: " + what);
}

void check_view(const View3& v, long n0, long n1, long n2, const std::string& name) {
  if (static_cast<long>(v.extent(0)) != n0 || static_cast<long>(v.extent(1)) != n1 ||
      static_cast<long>(v.extent(2)) != n2)
    throw std::invalid_argument("VofTransport::advance: " + name + " has extents (" + std::to_string(v.extent(0)) +
                                ", " + std::to_string(v.extent(1)) + ", " + std::to_string(v.extent(2)) +
                                "), the grid needs (" + std::to_string(n0) + ", " + std::to_string(n1) + ", " +
                                std::to_string(n2) + ")");
}

}  // namespace

VofTransport::VofTransport(const Grid& grid, Options opt) : opt_(opt), metric_(grid.metric()) {
  if (!(opt_.max_interface_courant > 0 && opt_.max_interface_courant <= 1))
    option_error("max_interface_courant = " + num(opt_.max_interface_courant) + " is outside (0, 1]");
  if (!(opt_.courant_lower >= 0 && opt_.courant_upper > opt_.courant_lower))
    option_error("courant_lower = " + num(opt_.courant_lower) + ", courant_upper = " + num(opt_.courant_upper) +
                 ": need 0 <= courant_lower < courant_upper");
  if (!(opt_.interface_tolerance >= 0 && opt_.interface_tolerance < 0.5))
    option_error("interface_tolerance = " + num(opt_.interface_tolerance) + " is outside [0, 0.5)");
  if (opt_.max_substeps < 1) option_error("max_substeps = " + std::to_string(opt_.max_substeps) + " must be >= 1");
  hric_.variant = opt_.variant;
  hric_.angle_correction = opt_.interface_angle_correction;
  hric_.courant_lower = opt_.courant_lower;
  hric_.courant_upper = opt_.courant_upper;

  cells_ = grid.range(Range::interior);
  for (int d = 0; d < 3; ++d) faces_[d] = grid.faces(d);
  nodes_ = kernels::make_node_field("vof::nodes", metric_);
  gradient_.x = grid.make_cell_field("vof::grad_alpha_x");
  gradient_.y = grid.make_cell_field("vof::grad_alpha_y");
  gradient_.z = grid.make_cell_field("vof::grad_alpha_z");
  outflow_rate_ = grid.make_cell_field("vof::outflow_rate");
  r_plus_ = grid.make_cell_field("vof::r_plus");
  r_minus_ = grid.make_cell_field("vof::r_minus");
  // The limiter writes interior cells only; a ghost's factors stay 1, so the antidiffusive flux of
  // an outflow boundary face (PLIC) is limited by its interior cell alone.
  Kokkos::deep_copy(r_plus_, 1.0);
  Kokkos::deep_copy(r_minus_, 1.0);
  water_ = grid.make_face_field("vof::water");
}

void VofTransport::check_extents(const CellField& alpha, const FaceField& face_flux,
                                 const CellField& fluid_fraction) const {
  const long n0 = metric_.n[0] + 2 * metric_.ng, n1 = metric_.n[1] + 2 * metric_.ng, n2 = metric_.n[2] + 2 * metric_.ng;
  check_view(alpha, n0, n1, n2, "alpha");
  check_view(fluid_fraction, n0, n1, n2, "fluid_fraction");
  check_view(face_flux.x, n0 + 1, n1, n2, "face_flux.x");
  check_view(face_flux.y, n0, n1 + 1, n2, "face_flux.y");
  check_view(face_flux.z, n0, n1, n2 + 1, "face_flux.z");
}

VofStats VofTransport::advance(const CellField& alpha, const FaceField& face_flux, const CellField& fluid_fraction,
                               double dt, const std::function<void(const CellField&)>& fill_ghosts) {
  ProfilingRegion region("vof::advance");
  if (!(std::isfinite(dt) && dt > 0)) throw std::invalid_argument("VofTransport::advance: dt = " + num(dt) + " must be positive");
  if (!fill_ghosts) throw std::invalid_argument("VofTransport::advance: fill_ghosts is empty");
  check_extents(alpha, face_flux, fluid_fraction);

  VofStats stats;
  // Rates depend only on the fluxes, fixed over dt.
  const double max_rate = kernels::vof_courant_rates(cells_, metric_, face_flux, fluid_fraction, outflow_rate_);
  if (!(max_rate < kernels::non_finite_rate))
    throw std::runtime_error("VofTransport::advance: face_flux is NaN or infinite in at least one interior face");
  stats.initial_volume = kernels::water_volume(cells_, metric_, alpha, fluid_fraction);

  double elapsed = 0;
  for (bool last = false; !last;) {
    fill_ghosts(alpha);
    // Sub-step from the interface band now, so a band that moves into faster flow is caught.
    const double remaining = dt - elapsed;
    const double iface_rate = kernels::interface_outflow_rate(cells_, alpha, outflow_rate_, opt_.interface_tolerance);
    double sub = remaining;
    if (iface_rate > 0) sub = std::fmin(sub, opt_.max_interface_courant / iface_rate);
    if (max_rate > 0) sub = std::fmin(sub, 1.0 / max_rate);
    // Equal sub-steps over what is left; the last one ends exactly at dt.
    const double left = std::ceil(remaining / sub * (1 - 1e-12));
    if (stats.substeps + left > opt_.max_substeps)
      throw std::runtime_error("VofTransport::advance: dt = " + num(dt) + " needs " +
                               num(stats.substeps + left) + " sub-steps (interface Courant number " +
                               num(iface_rate * dt) + ", cell Courant number " + num(max_rate * dt) +
                               " over dt), more than max_substeps = " + std::to_string(opt_.max_substeps) +
                               "; reduce dt");
    last = left <= 1;
    const double h = last ? remaining : remaining / left;
    stats.max_interface_courant = std::fmax(stats.max_interface_courant, iface_rate * h);

    const bool plic = opt_.scheme == Scheme::plic;
    if (opt_.interface_angle_correction || plic)
      kernels::green_gauss_gradient(cells_, metric_, alpha, nodes_, gradient_);
    for (int d = 0; d < 3; ++d) {
      if (plic)
        kernels::plic_flux(d, faces_[d], metric_, alpha, face_flux[d], outflow_rate_, gradient_, fluid_fraction, h,
                           opt_.interface_tolerance, hric_, water_[d]);
      else
        kernels::hric_flux(d, faces_[d], metric_, alpha, face_flux[d], outflow_rate_, gradient_, h, hric_, water_[d]);
    }
    if (opt_.flux_limiter) {
      kernels::fct_limiter_factors(cells_, metric_, alpha, face_flux, water_, fluid_fraction, h,
                                   opt_.divergence_correction, r_plus_, r_minus_);
    } else {
      Kokkos::deep_copy(r_plus_, 1.0);
      Kokkos::deep_copy(r_minus_, 1.0);
    }
    for (int d = 0; d < 3; ++d)
      kernels::limit_flux(d, faces_[d], alpha, face_flux[d], water_[d], r_plus_, r_minus_, h, water_[d]);
    stats.boundary_inflow += kernels::boundary_water_inflow(metric_, water_);
    stats.divergence_volume +=
        kernels::vof_update(cells_, metric_, alpha, face_flux, water_, fluid_fraction, h, opt_.divergence_correction);
    elapsed += h;
    ++stats.substeps;
  }

  const double final_volume = kernels::water_volume(cells_, metric_, alpha, fluid_fraction);
  stats.mass_error = final_volume - stats.initial_volume - stats.boundary_inflow;
  stats.relative_mass_error = stats.initial_volume > 0 ? stats.mass_error / stats.initial_volume : 0.0;
  const auto bounds = kernels::alpha_bounds(cells_, alpha);
  stats.min_alpha = bounds.min_val;
  stats.max_alpha = bounds.max_val;
  return stats;
}

}  // namespace plunge::solver
