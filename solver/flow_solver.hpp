// The two-phase flow time step (docs/architecture.md, "One time step"). One step, in this order,
// each phase a member of FlowSolver:
//   1. predict_body: the body's motion over the step from the last loads, the mesh's with it;
//   2. advance_interface: alpha^{n+1} from alpha^n by VOF sub-steps (HRIC or PLIC) with the
//      previous velocity u^n, relative to the mesh (solver/vof_transport.hpp);
//   3. update_mixture_properties: density and viscosity from alpha^{n+1}, eq (10), and the
//      balanced gravity weights;
//   4. simple_loop, k = 1 .. max_outer, until the outer residuals are below their tolerance:
//      a. predict_momentum: u* (kernels/momentum.hpp) with p^k, BDF2 in time;
//      b. correct_pressure: A p' = -(c0/dt) sum_f F*_f with A = -V div((1/rho) grad) (MG- or
//         Jacobi-PCG), u^{k+1} = u* - (dt/c0)(1/rho_f) grad p' (divergence-free) and
//         p^{k+1} = p^k + relaxation p';
//      c. update_body: loads on the body and its 6-DOF update, the mesh motion with it;
//   5. update_turbulence: k and omega with the step's final velocity, and mu_t for the next
//      step's momentum ([turbulence] model = "k_omega", solver/turbulence.hpp);
//   6. finish_step: u^{n-1}, continuity residual and Courant number; histories and output
//      follow in solver/simulation.cpp.
// With max_outer = 1 a step is a projection method (incremental pressure correction).
#pragma once

#include "kernels/bdf.hpp"
#include "kernels/body_force.hpp"
#include "kernels/momentum.hpp"
#include "solver/boundary.hpp"
#include "solver/case.hpp"
#include "solver/fields.hpp"
#include "solver/multigrid.hpp"
#include "solver/pressure_solver.hpp"
#include "solver/turbulence.hpp"
#include "solver/vof_transport.hpp"

#include <memory>

namespace plunge::solver {

// What the flow solver needs of a body that moves the mesh (implemented by the Simulation over
// bodies::RigidBody). Grid axes throughout; the loads are about the centre of mass.
class BodyCoupling {
 public:
  virtual ~BodyCoupling() = default;
  virtual void predict(double dt) = 0;  // end-of-step motion from the last loads
  // New end-of-step loads; returns the relative change of the body's acceleration.
  virtual double correct(const kernels::BodyLoads& loads, double dt) = 0;
  virtual void commit() = 0;
  virtual Frame frame(bool trial) const = 0;              // mesh motion, committed or end of step
  virtual void gravity(bool trial, Real g[3]) const = 0;  // gravity in grid axes
  virtual void pose(bool trial, double rotation[3][3], double position[3]) const = 0;  // grid -> inertial
  virtual const Real* centre_of_mass() const = 0;         // grid coordinates (fixed)
  // The fluid's response to the body's accelerations (FlowSolver::update_fluid_response), in grid
  // axes about the centre of mass: which unit motions it needs (0..2: translation along grid x, y,
  // z; 3..5: rotation about them), and the response itself, rows (F, M), columns those motions:
  // dF1 = -response da, the end-of-step loads against the body's end-of-step accelerations.
  virtual std::array<bool, 6> response_motions(bool is_2d) const = 0;
  virtual void set_fluid_response(const double response[6][6]) = 0;
};

// The body's embedded surface, for loads and the volume balance of the cut cells.
struct EmbeddedBody {
  int count = 0;
  IndexList3 cells;
  VectorList area_vector, centroid;
};

struct StepStats {
  int vof_substeps = 0;
  double interface_courant = 0;
  double flow_courant = 0;     // at the end of the step, with its dt
  int outer_iterations = 0;
  double outer_residual = 0;
  int pressure_iterations = 0;  // summed over the outer iterations
  double pressure_residual = 0;  // of the last solve
  double pressure_seconds = 0;   // wall time of the pressure solves (and the multigrid set-up)
  double step_seconds = 0;       // wall time of the whole step (set by the Simulation)
  bool pressure_converged = true;
  double continuity_residual = 0;  // max |div u| dt after the step
  double relative_mass_error = 0;  // water volume change minus boundary inflow, / initial volume
  kernels::BodyLoads loads;        // fluid loads on the body at the end of the step (grid axes)
  kernels::BodyLoads viscous_loads;  // their viscous part
  double body_residual = 0;        // relative change of the body's acceleration, last outer iteration
  int response_solves = 0;         // Poisson solves for the fluid response (update_fluid_response)
  int response_iterations = 0;     // their CG iterations
  TurbulenceStats turbulence;      // the k-omega phase's numbers (zeros when laminar)
};

using kernels::BdfCoefficients;  // the time derivative of the step (kernels/bdf.hpp)

// The far field moves with the grid: on the pressure outlets the still water's hydrostatic
// pressure changes with the pose, and the first pressure correction of a step brings the outlet
// faces to it (p' = target - held there).
struct OutletPressures {
  FaceField held;    // the pressure the last solve held on the outlet faces
  FaceField target;  // the still water's for the new pose
  FaceField delta;   // target - held: the Dirichlet values of the next correction
};

// The balanced weights of the gravity term (kernels/gravity_density.hpp) for the current alpha
// and gravity direction; `rho_g` is empty when the weights are the plain face density rho_f.
struct GravityWeights {
  Real gravity[3] = {0, 0, 0};  // in grid axes [m/s^2]
  CellField plane_offset;       // settled-water plane offsets (line-average weights)
  FaceField storage, rho_g;
};

// Fields that live only inside a step.
struct StepWorkspace {
  FaceField u_n;       // u^n, for the BDF history and the next step's u^{n-1}
  FaceField u_iter;    // the outer iterate u^k
  FaceField u_star;    // the momentum predictor's u*, corrected into u^{k+1}
  FaceField flux;      // face volume fluxes
  CellField rhs;       // the pressure equation's right-hand side
  CellField p_corr;    // p'
  CellField surface_outflow;  // the body surface's share of the continuity balance
  CellField density_old;      // rho^n (momentum_transport = "mass"); empty otherwise
};

class FlowSolver {
 public:
  FlowSolver(const Grid& grid, const Case& c, FlowFields& fields);

  // A body moving the mesh (optional; set before initialise()). The coupling outlives the solver.
  void set_body(const EmbeddedBody& body, const CellField& vof_fraction, BodyCoupling* coupling);
  // The cut cells' centroids, for the turbulence model's transport (empty: whole cells).
  void set_cut_centroids(const kernels::CutCentroids& centroids);
  // Discrete hydrostatic pressure for the initial alpha, boundary ghosts, mixture properties.
  void initialise();
  // Advances the fields from t to t + dt; `first` selects BDF1 (no u^{n-1} yet). The phases, in
  // this order, are the members below.
  StepStats step(double dt, double dt_previous, bool first);
  double max_courant(double dt, bool water_only = false) const;  // water_only: cells with alpha >= 0.5
  // The fastest cell of each fluid (air where alpha < 0.5), its speed and its centre in grid
  // coordinates: the Mach-number guard (docs/bodies.md, section 5), one reduction per step.
  struct SpeedMaxima {
    double air = 0, water = 0;
    double air_position[3] = {0, 0, 0}, water_position[3] = {0, 0, 0};
  };
  SpeedMaxima max_speeds() const;
  // Pressure plus viscous loads on the body, with the body moving as `frame` says; the viscous
  // part alone into *viscous when given.
  kernels::BodyLoads loads(const Frame& frame, kernels::BodyLoads* viscous = nullptr) const;
  const BoundaryConditions& boundaries() const { return bc_; }
  // The solve that set up the flow around a moving body at t = 0 (iterations 0 without a body).
  const PressureSolveStats& initial_projection_stats() const { return initial_projection_; }

  // What one step hands the next besides the FlowFields, which a checkpoint holds so that a
  // restart goes on bit for bit: the pressure the outlets held, the mesh motion of the last
  // pressure correction (the next VOF step fluxes with it), and the fluid-response potentials
  // (the next step's first guesses; empty where unused). The views share the solver's storage.
  const FaceField& outlet_pressure_held() const { return outlets_.held; }
  const Frame& continuity_frame() const { return continuity_frame_; }
  void set_continuity_frame(const Frame& frame) { continuity_frame_ = frame; }
  const CellField& response_potential(int j) const { return response_potential_[j]; }
  // The potential of unit motion j, allocated (zero) where absent.
  const CellField& response_potential_storage(int j);

  // The phases of step(), public so that each can be read (and tested) on its own.
  // 1. The body's motion over the step from the last loads, and the mesh's with it: the
  //    end-of-step frame, pose and gravity direction.
  Frame predict_body(double dt);
  // 2. alpha^{n+1} by VOF sub-steps with u^n, relative to the mesh.
  void advance_interface(double dt, StepStats& st);
  // 3. Mixture density and viscosity, eq (10), and the gravity weights.
  void update_mixture_properties();
  // The pressure operator for this step's density, and the multigrid hierarchy's update.
  kernels::PoissonOperator assemble_pressure_operator(StepStats& st);
  // The fluid's added-mass matrix, for a coupling that needs no tuning (docs/bodies.md, section
  // 5): for each unit motion of the body (coupling_->response_motions) the potential phi of
  // A phi = its surface flux, with this step's operator (density, outlets), and the loads of phi,
  // a column of -(added mass) about the centre of mass. Warm-started from the last step's phi.
  void update_fluid_response(const kernels::PoissonOperator& op, StepStats& st);
  // 4. The SIMPLE outer loop: each iteration a momentum predictor, a pressure correction and the
  //    body's update, until the outer residuals fall below outer_tolerance. `frame` is the
  //    end-of-step mesh motion, updated with the body's.
  void simple_loop(double dt, const BdfCoefficients& bdf, const kernels::PoissonOperator& op, Frame& frame,
                   StepStats& st);
  // 4a. u* from the momentum equation with p^k (kernels/momentum.hpp), into the workspace's u_star.
  void predict_momentum(double dt, const BdfCoefficients& bdf, const Frame& frame);
  // 4b. p' from A p' = -(c0/dt) sum_f F*_f, then u^{k+1} = u* - (dt/c0)(1/rho_f) grad p' and
  //     p^{k+1} = p^k + relaxation p'. Returns the solve's statistics.
  PressureSolveStats correct_pressure(double dt, const BdfCoefficients& bdf, const kernels::PoissonOperator& op,
                                      const Frame& frame, bool& outlet_moved);
  // 4c. Loads on the body and its end-of-step motion for the next outer iteration; returns
  //     whether the body's acceleration has converged (true without a body).
  bool update_body(double dt, Frame& frame, StepStats& st);
  // 5. Turbulence after the outer loop: k and omega with the step's final velocity relative to
  //    the end-of-step mesh, and mu_t for the next step (nothing when laminar).
  void update_turbulence(double dt, const BdfCoefficients& bdf, const Frame& frame, StepStats& st);
  // After a restart has restored the fields and the body: what the solver derives from them
  // (the k-omega model's wall function).
  void restored();
  // The k-omega model (null when laminar): its history levels go into a checkpoint.
  const KOmegaModel* turbulence() const { return turbulence_.get(); }
  // 6. Bookkeeping: u^{n-1}, the continuity residual and the Courant number of the new field.
  void finish_step(double dt, const Frame& frame, StepStats& st);

 private:
  // The momentum predictor's inputs for the current iterate, built in this one place.
  kernels::MomentumInputs momentum_inputs(double dt, const BdfCoefficients& bdf, const Frame& frame) const;
  void update_gravity_density();  // rho_g,f for the current alpha and gravity direction
  void compute_fluxes(const FaceField& u, const FaceField& flux, const Frame& frame);
  // Whether the outlets' still-water pressure moved with the pose (then outlets_.delta holds it).
  bool prepare_outlets();
  // p' from A p' = rhs with the case's solver (multigrid- or Jacobi-preconditioned CG), from zero.
  PressureSolveStats solve_pressure_correction(const kernels::PoissonOperator& op);
  void enforce_body(const FaceField& u, const Frame& frame);
  void initial_projection();

  const Grid& grid_;
  Case case_;
  FlowFields& f_;
  BoundaryConditions bc_;
  VofTransport vof_;
  PressureSolver pressure_;
  std::unique_ptr<MultigridPcg> multigrid_;  // when [solver] pressure_solver = "mg_pcg"
  std::unique_ptr<KOmegaModel> turbulence_;  // when [turbulence] model = "k_omega"
  PoissonOperatorStorage poisson_storage_;
  StepWorkspace work_;
  OutletPressures outlets_;
  GravityWeights gravity_;
  EmbeddedBody body_;
  CellField vof_fraction_;  // the cells' fluid fraction as the VOF step sees it
  BodyCoupling* coupling_ = nullptr;
  PressureSolveStats initial_projection_;
  std::array<CellField, 6> response_potential_;  // phi per unit motion, the next step's first guess
  Frame continuity_frame_;  // the mesh motion of the last pressure correction's body-surface flux
};

}  // namespace plunge::solver
