// Run output (docs/architecture.md section 6): field snapshots in HDF5 with XDMF sidecars for ParaView,
// checkpoints that restart a run bit for bit, and time histories in CSV and HDF5.
//
// Every file is written under a temporary name and renamed into place, so an interrupted run
// never leaves a corrupt snapshot, XDMF file or checkpoint. history.csv is appended and flushed
// at each output step; history.h5 is rewritten (atomically) from the rows held in memory.
#pragma once

#include "solver/fields.hpp"
#include "solver/grid.hpp"

#include <fstream>
#include <string>
#include <vector>

namespace plunge::solver {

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
  SnapshotWriter(const std::string& run_dir, bool inertial_frame);
  // Writes one snapshot and rewrites the XDMF series; returns the snapshot's path.
  std::string write(const Grid& grid, const FlowFields& fields, double time, long step, const Pose& pose);

 private:
  struct Entry { std::string file; double time; long step; Pose pose; };
  void write_xdmf(const Grid& grid, bool inertial) const;
  std::string run_dir_;
  bool inertial_frame_;
  std::vector<Entry> entries_;
  std::vector<std::string> cell_names_;
};

struct CheckpointMeta {
  double time = 0;
  long step = 0;
  double dt = 0;
  Pose pose;
};

// Every cell and face field with its ghosts, raw, plus the metadata: reading it back restores the
// state bit for bit. read_checkpoint checks that the grid matches.
void write_checkpoint(const std::string& path, const Grid& grid, const FlowFields& fields, const CheckpointMeta& meta);
CheckpointMeta read_checkpoint(const std::string& path, const Grid& grid, FlowFields& fields);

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

// A time history: one table whose header is the columns of its first row; every later row must
// carry the same names and units in the same order (std::logic_error naming the first column
// that differs otherwise). history.csv's header reads name[unit]; history.h5 holds
// /history/<name> with a `unit` attribute.
class History {
 public:
  using Column = HistoryRow::Column;
  explicit History(const std::string& run_dir);  // creates (truncates) history.csv
  const std::vector<Column>& columns() const { return columns_; }
  void append(const HistoryRow& row);  // appends to history.csv (the header with the first row) and flushes it
  void write_hdf5() const;             // rewrites history.h5 atomically
  size_t rows() const { return columns_.empty() ? 0 : rows_.size() / columns_.size(); }

 private:
  void check_columns(const HistoryRow& row) const;
  std::string run_dir_;
  std::vector<Column> columns_;
  std::vector<double> rows_;  // row-major
  std::ofstream csv_;
};

}  // namespace plunge::solver
