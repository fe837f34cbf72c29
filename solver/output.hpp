// Run output (docs/architecture.md section 6): field snapshots in HDF5 with XDMF sidecars for ParaView,
// checkpoints that restart a run bit for bit, and time histories in CSV and HDF5.
//
// Every file is written under a temporary name and renamed into place, so an interrupted run
// never leaves a corrupt snapshot, XDMF file or checkpoint. history.csv is appended and flushed
// at each output step; history.h5 is rewritten (atomically) from the rows held in memory.
#pragma once

#include "bodies/rigid_body.hpp"
#include "solver/divergence_guard.hpp"
#include "solver/fields.hpp"
#include "solver/grid.hpp"

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace plunge::solver {

// One row of a time history: its columns {name, unit, value} in order, made in one place
// (Simulation::history_row) so that a column's name, unit and value cannot drift apart.
class HistoryRow {
 public:
  struct Column { std::string name, unit; };
  // Appends a column; returns *this for chaining.
  HistoryRow& add(const std::string& name, const std::string& unit, double value);
  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<double>& values() const { return values_; }
  size_t size() const { return values_.size(); }

 private:
  std::vector<Column> columns_;
  std::vector<double> values_;
};

// Snapshot layout (one file per output time, fields/snap_NNNNNN.h5):
//   /grid/x, /grid/y, /grid/z     interior node coordinates in grid axes [m]
//   /cells/<name>                 cell fields, shape (nz, ny, nx) (x fastest, as XDMF wants)
//   /cells/velocity               face velocity averaged to centres, shape (nz, ny, nx, 3)
//   /faces/<name>_x|_y|_z         raw face fields, shape (nz, ny, nx+1) etc.
//   /inertial/xyz                 node coordinates in the inertial frame, (nz+1, ny+1, nx+1, 3)
//   root attributes: time [s], step, position [m], quaternion (w, x, y, z: grid -> inertial)
// Two XDMF series point into them: fields.xmf (grid frame, rectilinear) and
// fields_inertial.xmf (the same cells at their inertial positions, as a structured mesh).
class SnapshotWriter {
 public:
  struct Entry { std::string file; double time; long step; Pose pose; };  // file relative to the run folder
  SnapshotWriter(const std::string& run_dir, bool inertial_frame);
  // Writes one snapshot and rewrites the XDMF series; returns the snapshot's path.
  std::string write(const Grid& grid, const FlowFields& fields, double time, long step, const Pose& pose);
  const std::vector<Entry>& entries() const { return entries_; }
  // A restart: the series as a checkpoint recorded it (snapshots written after it are deleted
  // by the caller), rewritten into the XDMF files.
  void restore(const Grid& grid, const FlowFields& fields, const std::vector<Entry>& entries);

 private:
  void write_xdmf(const Grid& grid, bool inertial) const;
  std::string run_dir_;
  bool inertial_frame_;
  std::vector<Entry> entries_;
  std::vector<std::string> cell_names_;
};

// The time loop's state between two steps (solver/simulation.cpp).
struct LoopState {
  double dt = 0;           // the last step's
  double dt_previous = 0;  // the step before it (BDF2's second level)
  double next_snapshot = 0, next_checkpoint = 0;  // output times [s]
  GuardState guard;        // the divergence guard's streaks
  // [output] snapshot_at_peak: the largest magnitude so far, its time and step (-1: none yet).
  double peak_value = 0, peak_time = 0;
  long peak_step = -1;
};

// Everything a run reads at its next step besides the flow fields, and its output's position:
// a restart from it goes on bit for bit at the same thread count (docs/architecture.md,
// section 6).
struct CheckpointMeta {
  double time = 0;
  long step = 0;
  double dt = 0;  // = loop.dt, kept as the root attribute of format 1
  Pose pose;
  LoopState loop;
  double contact_time = std::nan("");  // the first water contact (NaN before it)
  std::string case_text;               // the case file's text, to refuse a changed case
  // The flow solver's carried state (FlowSolver::outlet_pressure_held and the others).
  Frame continuity_frame;
  std::vector<FlowFields::NamedCell> extra_cells;  // written / filled by name
  std::vector<FlowFields::NamedFace> extra_faces;
  bool has_body = false;
  bodies::RigidBodyMemory body;
  // The history's rows so far and the snapshot series, so the output goes on without a
  // duplicate or a missing row.
  std::vector<HistoryRow::Column> history_columns;
  std::vector<double> history_rows;  // row-major
  std::vector<SnapshotWriter::Entry> snapshots;
};

// Every cell and face field with its ghosts, raw, plus the metadata: reading it back restores the
// state bit for bit. read_checkpoint checks the format and that the grid matches; it fills the
// views of meta.extra_cells / extra_faces that the file holds (a name missing from the file
// leaves its view as it is: a response potential the run had not needed yet).
// `before_rename`: the test hook of h5::write_atomically.
void write_checkpoint(const std::string& path, const Grid& grid, const FlowFields& fields, const CheckpointMeta& meta,
                      void (*before_rename)() = nullptr);
CheckpointMeta read_checkpoint(const std::string& path, const Grid& grid, FlowFields& fields,
                               const std::vector<FlowFields::NamedCell>& extra_cells = {},
                               const std::vector<FlowFields::NamedFace>& extra_faces = {});

// The case text a checkpoint was written with (for `plunge resume`); throws naming the file.
std::string checkpoint_case_text(const std::string& path);

// Holds an advisory lock (flock) on <run_dir>/.lock while a run writes there: a second run
// into the same folder is refused while the first lives; a killed run's lock goes with it.
class RunLock {
 public:
  explicit RunLock(const std::string& run_dir);  // throws std::runtime_error when held
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// The files of an earlier run in `run_dir` that a new run would leave beside its own (snapshots,
// XDMF series, histories, checkpoint, temporaries): removed, with their count returned. Only
// plunge's own names are touched.
int remove_earlier_output(const std::string& run_dir);
// A restart's clean-up: the temporaries of the killed run and the snapshots written after the
// checkpoint (step > `step`); returns how many were removed.
int remove_output_after(const std::string& run_dir, long step);

// A time history: one table whose header is the columns of its first row; every later row must
// carry the same names and units in the same order (std::logic_error naming the first column
// that differs otherwise). history.csv's header reads name[unit]; history.h5 holds
// /history/<name> with a `unit` attribute.
class History {
 public:
  using Column = HistoryRow::Column;
  explicit History(const std::string& run_dir);  // creates (truncates) history.csv
  // A restart: history.csv rewritten from the checkpoint's rows (a killed run may have
  // appended rows after its checkpoint).
  History(const std::string& run_dir, const std::vector<Column>& columns, const std::vector<double>& rows);
  const std::vector<double>& row_values() const { return rows_; }
  void sync() const;  // history.csv to disk (at a checkpoint)
  const std::vector<Column>& columns() const { return columns_; }
  void append(const HistoryRow& row);  // appends to history.csv (the header with the first row) and flushes it
  void write_hdf5() const;             // rewrites history.h5 atomically
  size_t rows() const { return columns_.empty() ? 0 : rows_.size() / columns_.size(); }

 private:
  void check_columns(const HistoryRow& row) const;
  void open_csv();
  void write_csv_header();
  void write_csv_row(const double* values);
  std::string run_dir_;
  std::vector<Column> columns_;
  std::vector<double> rows_;  // row-major
  std::ofstream csv_;
};

}  // namespace plunge::solver
