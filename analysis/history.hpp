// Reading a run's body history: the time series `plunge run` writes and `plunge analyze` reads.
//
// A run is a directory RUN/ holding history.h5 or history.csv (history.h5 is read when both
// are there), or a path straight to a .csv or .h5 file.
//
// CSV: one header line, comma-separated, each column `name[unit]`, then one line per sample.
// Lines starting with '#' are comments. Columns are matched by the name before '[', never by
// position; the others (`plunge run` writes the 6-DOF motion, loads, probes and solver
// statistics: docs/case_schema.md, "The time history") are ignored. All quantities are in the
// inertial frame, z up, 2D cases per metre of span; the columns it knows:
//   t[s]  x[m]  z[m]  theta[deg]  vx[m/s]  vz[m/s]  ax[m/s2]  az[m/s2]  wy[rad/s]
//   wy_dot[rad/s2]  Fx[N]  Fz[N]  My[N.m]  z_low[m]
// (x, z: body reference point / centre of mass; theta: pitch, positive nose-up; az: upward
// deceleration positive; z_low: height of the lowest body point above the undisturbed free
// surface). Required for analysis: t, z, vz, az. Optional: x, theta, vx, ax, wy_dot, z_low.
// theta in [rad] is converted to degrees.
//
// HDF5: group /history with one 1-D double dataset per column named by its base name (t, az,
// ...), each with a string attribute `unit`.
#pragma once

#include <string>
#include <vector>

namespace plunge::analysis {

struct RunHistory {
  std::string source;  // the file read
  // Columns; an optional column that was absent is an empty vector.
  std::vector<double> t, x, z, theta, vx, vz, ax, az, wy_dot, z_low;
  std::size_t size() const { return t.size(); }
};

// A table of named columns as read, before the analysis columns are picked out.
struct ColumnTable {
  std::string source;
  std::vector<std::string> names;  // base names (before '[')
  std::vector<std::string> units;  // inside the brackets, "" when none
  std::vector<std::vector<double>> columns;
  std::vector<std::size_t> row_lines;  // CSV: the file's line of each row (empty for HDF5)
  // Index of a column by base name, or -1.
  int find(const std::string& name) const;
};

ColumnTable read_columns_csv(const std::string& path);
ColumnTable read_columns_h5(const std::string& path);

// Picks out the analysis columns, checks that t, z, vz and az are there, that all columns have
// the same length (at least 2 samples), that the analysis columns hold finite numbers and that t
// increases strictly. Throws std::runtime_error naming the file (the line, for CSV), the column
// and what is wrong.
RunHistory history_from_columns(const ColumnTable& table);

// RUN/ (history.h5, else history.csv), or a .csv or .h5 file. A case file (.toml), a binary
// file that is no HDF5 and a folder without a history are refused saying so.
RunHistory read_history(const std::string& path);

// Writes the standard columns of h as CSV (used by tests and by tools that make histories).
void write_history_csv(const RunHistory& h, const std::string& path);

}  // namespace plunge::analysis
