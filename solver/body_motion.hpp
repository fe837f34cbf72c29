// The body of a case in the grid: its cut-cell geometry (computed once: the body does not move in
// grid coordinates) and its motion (bodies::RigidBody), which moves the whole grid rigidly with it
// (the paper's global dynamic mesh, docs/architecture.md section 3). The grid frame is the inertial frame
// at t = 0, so grid_pose is the identity then.
#pragma once

#include "bodies/cut_cells.hpp"
#include "bodies/rigid_body.hpp"
#include "kernels/body_force.hpp"
#include "solver/case.hpp"
#include "solver/fields.hpp"
#include "solver/flow_solver.hpp"

#include <memory>
#include <vector>

namespace plunge::solver {

class BodyMotion : public BodyCoupling {
 public:
  // Builds the shape from [body], writes fluid_fraction and aperture, sets up the rigid body.
  // Throws std::runtime_error for a body it cannot place: outside the grid, enclosing it, a
  // probe off the surface, a bad STL file (bodies::StlError).
  BodyMotion(const Grid& grid, const Case& c, FlowFields& fields);
  // The same with the two geometry fields alone (a padded cell field and a padded face field):
  // what `plunge run --check` makes, to make every check a run makes without the flow fields.
  BodyMotion(const Grid& grid, const Case& c, const CellField& fluid_fraction, const FaceField& aperture);

  const bodies::CutCellGeometry& geometry() const { return geometry_; }
  EmbeddedBody embedded() const;
  const bodies::RigidBody& rigid_body() const { return *body_; }
  // A checkpoint's body state (bodies::RigidBodyMemory), for a restart.
  void restore(const bodies::RigidBodyMemory& m) { body_->restore(m); }

  // BodyCoupling
  void predict(double dt) override;
  double correct(const kernels::BodyLoads& loads, double dt) override;
  void commit() override;
  Frame frame(bool trial) const override;
  void gravity(bool trial, Real g[3]) const override;
  void pose(bool trial, double rotation[3][3], double position[3]) const override;
  const Real* centre_of_mass() const override { return com_grid_; }
  std::array<bool, 6> response_motions(bool is_2d) const override;
  void set_fluid_response(const double response[6][6]) override;

  // The grid's pose for the output (committed state).
  Pose grid_pose() const;
  // Height of the lowest point of the body's surface above the still-water level [m] (committed).
  double lowest_point_height() const;
  // Per metre of span in 2D: loads are divided by the grid's y extent.
  double span() const { return span_; }
  // The [[body.probes]]: their names, and the pressure of each one's cut cell now [Pa].
  const std::vector<std::string>& probe_names() const { return probe_names_; }
  std::vector<double> probe_pressures(const CellField& p) const;

 private:
  const bodies::RigidBodyState& state(bool trial) const { return trial ? body_->trial() : body_->state(); }
  double start_speed(const Case& c) const;  // [motion] v0 as the initial downward speed
  void place_probes(const Grid& grid, const Case& c);
  const Grid& grid_;
  Case case_;
  bodies::CutCellGeometry geometry_;
  std::unique_ptr<bodies::RigidBody> body_;
  Eigen::Quaterniond attitude0_;  // body attitude at t = 0 (body axes -> grid axes)
  Real com_grid_[3];
  double span_ = 1;
  Eigen::Vector3d last_acceleration_ = Eigen::Vector3d::Zero();
  std::vector<std::array<double, 3>> surface_points_;  // centroids of the surface, grid frame
  std::vector<std::string> probe_names_;
  Kokkos::View<int*, MemSpace> probe_entries_;        // surface entry of each probe
  Kokkos::View<Real*, MemSpace> probe_values_;
};

}  // namespace plunge::solver
