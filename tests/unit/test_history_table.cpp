// The time history as one table (solver/output.hpp: HistoryRow, History): a row is its columns
// {name, unit, value}; the header is the first row's names, and a later row with other names is
// refused. A short 3D run of a body free in all six degrees of freedom checks that history.csv
// and history.h5 carry every 6-DOF column, each row as long as the header.
#include "analysis/history.hpp"
#include "solver/simulation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace plunge;
using namespace plunge::solver;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("plunge_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

HistoryRow row_of(const std::vector<std::string>& names) {
  HistoryRow row;
  for (size_t c = 0; c < names.size(); ++c) row.add(names[c], "m", double(c));
  return row;
}

// The message of the std::logic_error that appending `row` after a first row {t, x, z} throws.
std::string refusal(const HistoryRow& row) {
  const fs::path dir = fresh_dir("history_refusal");
  History h(dir.string());
  h.append(row_of({"t", "x", "z"}));
  std::string message = "(no exception)";
  try {
    h.append(row);
  } catch (const std::logic_error& e) {
    message = e.what();
  }
  if (message != "(no exception)") {
    EXPECT_EQ(h.rows(), 1u);  // a refused row is not kept
  }
  fs::remove_all(dir);
  return message;
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A tetrahedron with no symmetry (so every load and moment component is non-zero), its lowest
// vertex at the body origin's z - 0.02 m, written as ASCII STL with the faces counter-clockwise
// seen from outside.
void write_tetrahedron(const fs::path& path) {
  using V = Eigen::Vector3d;
  const std::array<V, 4> v = {V(0.0, 0.0, -0.02), V(0.05, 0.01, 0.04), V(-0.03, 0.04, 0.03), V(-0.02, -0.04, 0.05)};
  const V centre = (v[0] + v[1] + v[2] + v[3]) / 4;
  std::ofstream out(path);
  out.precision(17);
  out << "solid tetrahedron\n";
  const int faces[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  for (const auto& f : faces) {
    V a = v[f[0]], b = v[f[1]], c = v[f[2]];
    if ((b - a).cross(c - a).dot(a - centre) < 0) std::swap(b, c);
    out << "  facet normal 0 0 0\n    outer loop\n";
    for (const V& p : {a, b, c}) out << "      vertex " << p[0] << " " << p[1] << " " << p[2] << "\n";
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid tetrahedron\n";
}

// A 12^3 box of 0.2 m, water below z = 0, the tetrahedron's tip 2 cm in the water, falling and
// pitching, free in all six degrees of freedom; `steps` fixed steps.
std::string free_tetrahedron_case(const fs::path& stl, int steps) {
  std::ostringstream s;
  s << "[case]\nname = \"history_6dof\"\n"
    << "[grid.x]\nlo = -0.1\nhi = 0.1\ncells = 12\n"
    << "[grid.y]\nlo = -0.1\nhi = 0.1\ncells = 12\n"
    << "[grid.z]\nlo = -0.1\nhi = 0.1\ncells = 12\n"
    << "[water]\nlevel = 0.0\n"
    << "[body]\ntype = \"stl\"\nfile = \"" << stl.string() << "\"\nmass = 0.05\n"
    << "inertia = [2e-5, 3e-5, 4e-5]\ncentre_of_mass = [0.004, -0.003, 0.01]\n"
    << "position = [0.0, 0.0, 0.0]\npitch_deg = 5.0\n"
    << "[[body.probes]]\nname = \"tip\"\nposition = [0.0, 0.0, -0.02]\n"
    << "[motion]\nmode = \"free\"\n"
    << "free_dofs = [\"surge\", \"sway\", \"heave\", \"roll\", \"pitch\", \"yaw\"]\n"
    << "velocity = [0.3, -0.2, -1.0]\npitch_rate = 0.5\n"
    << "[boundary]\nx_lo = \"velocity_inlet\"\nx_hi = \"velocity_inlet\"\ny_lo = \"velocity_inlet\"\n"
    << "y_hi = \"velocity_inlet\"\nz_lo = \"velocity_inlet\"\nz_hi = \"pressure_outlet\"\n"
    << "[time]\nend = 1.0\ndt = 1e-4\nmax_steps = " << steps << "\n"
    << "[solver]\nmax_outer = 3\n";
  return s.str();
}
}  // namespace

TEST(HistoryTable, HeaderIsTheFirstRowsColumns) {
  const fs::path dir = fresh_dir("history_header");
  History h(dir.string());
  HistoryRow row;
  row.add("t", "s", 0.5).add("vx", "m/s", -1.25);
  h.append(row);
  h.append(row);
  ASSERT_EQ(h.columns().size(), 2u);
  EXPECT_EQ(h.columns()[1].name, "vx");
  EXPECT_EQ(h.columns()[1].unit, "m/s");
  EXPECT_EQ(h.rows(), 2u);
  std::ifstream csv(dir / "history.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "t[s],vx[m/s]");
  EXPECT_EQ(first, "0.5,-1.25");
  fs::remove_all(dir);
}

TEST(HistoryTable, RowWithAMissingOrReorderedColumnIsRefused) {
  // Each message names the first column that differs from the header {t, x, z}.
  const std::string missing = refusal(row_of({"t", "z"}));
  EXPECT_NE(missing.find("column 2"), std::string::npos) << missing;
  EXPECT_NE(missing.find("'z'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("'x'"), std::string::npos) << missing;
  const std::string short_row = refusal(row_of({"t", "x"}));
  EXPECT_NE(short_row.find("column 3: missing"), std::string::npos) << short_row;
  EXPECT_NE(short_row.find("'z'"), std::string::npos) << short_row;
  const std::string reordered = refusal(row_of({"t", "z", "x"}));
  EXPECT_NE(reordered.find("column 2: 'z' [m] where the header has 'x' [m]"), std::string::npos) << reordered;
  const std::string extra = refusal(row_of({"t", "x", "z", "y"}));
  EXPECT_NE(extra.find("column 4: 'y' [m] is not in the header"), std::string::npos) << extra;
  HistoryRow other_unit;
  other_unit.add("t", "m", 0).add("x", "mm", 1).add("z", "m", 2);
  const std::string unit = refusal(other_unit);
  EXPECT_NE(unit.find("column 2: 'x' [mm] where the header has 'x' [m]"), std::string::npos) << unit;
  EXPECT_EQ(refusal(row_of({"t", "x", "z"})), "(no exception)");
}

TEST(HistoryTable, HeaderWithDuplicateOrUnwritableNamesIsRefused) {
  const fs::path dir = fresh_dir("history_duplicate");
  History h(dir.string());
  EXPECT_THROW(h.append(HistoryRow()), std::logic_error);
  try {
    h.append(row_of({"t", "x", "t"}));
    FAIL() << "a header with a duplicate name was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'t' appears twice"), std::string::npos) << e.what();
  }
  EXPECT_THROW(h.append(row_of({"t", "x,z"})), std::logic_error);  // would split the CSV header
  EXPECT_THROW(h.append(row_of({"t", "p[1]"})), std::logic_error);
  EXPECT_EQ(h.rows(), 0u);
  fs::remove_all(dir);
}

TEST(HistoryTable, FreeBodyIn3DWritesEverySixDofColumn) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = fresh_dir("history_6dof");
  write_tetrahedron(dir / "tetrahedron.stl");
  const int steps = 3;
  const Case c = parse_case(free_tetrahedron_case(dir / "tetrahedron.stl", steps), "history_6dof.toml");
  Simulation sim(c);
  std::ostringstream log;
  const fs::path run = dir / "run";
  sim.run(run.string(), log);
  ASSERT_EQ(sim.step(), steps) << log.str();

  // history.csv: a header of name[unit] fields, then one row per step plus t = 0, each with as
  // many fields as the header, all finite numbers.
  std::ifstream csv(run / "history.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  std::vector<std::string> names;
  for (const std::string& field : split_commas(line)) {
    const auto open = field.find('[');
    ASSERT_NE(open, std::string::npos) << field;
    ASSERT_EQ(field.back(), ']') << field;
    names.push_back(field.substr(0, open));
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    const std::vector<std::string> fields = split_commas(line);
    ASSERT_EQ(fields.size(), names.size()) << "row " << rows.size() + 1 << ": " << line;
    std::vector<double> values;
    for (size_t k = 0; k < fields.size(); ++k) {
      size_t used = 0;
      values.push_back(std::stod(fields[k], &used));
      EXPECT_EQ(used, fields[k].size()) << names[k] << " = " << fields[k];
      EXPECT_TRUE(std::isfinite(values.back())) << names[k] << " in row " << rows.size() + 1;
    }
    rows.push_back(values);
  }
  ASSERT_EQ(rows.size(), size_t(steps + 1));

  const std::vector<std::string> expected = {
      "t", "x", "y", "z", "roll", "theta", "yaw", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz",
      "ax", "ay", "az", "wx_dot", "wy_dot", "wz_dot", "Fx", "Fy", "Fz", "Mx", "My", "Mz",
      "Fx_pressure", "Fy_pressure", "Fz_pressure", "Mx_pressure", "My_pressure", "Mz_pressure",
      "Fx_viscous", "Fy_viscous", "Fz_viscous", "Mx_viscous", "My_viscous", "Mz_viscous", "z_low",
      "step", "dt", "water_volume", "mass_error", "courant", "interface_courant", "vof_substeps",
      "outer_iterations", "outer_residual", "pressure_iterations", "pressure_residual", "continuity_residual",
      "wall_pressure_seconds", "wall_step_seconds", "p_tip"};
  const std::set<std::string> have(names.begin(), names.end());
  EXPECT_EQ(have.size(), names.size()) << "duplicate column names";
  for (const std::string& name : expected) EXPECT_EQ(have.count(name), 1u) << "no column " << name;
  EXPECT_EQ(have.count("pressure_seconds"), 0u);  // renamed wall_pressure_seconds
  EXPECT_EQ(names.front(), "t");

  // history.h5: the same names, each a column as long as the CSV, holding the same values (the CSV
  // prints 12 significant digits).
  const analysis::ColumnTable h5 = analysis::read_columns_h5((run / "history.h5").string());
  EXPECT_EQ(std::set<std::string>(h5.names.begin(), h5.names.end()), have);
  for (size_t k = 0; k < names.size(); ++k) {
    const int col = h5.find(names[k]);
    ASSERT_GE(col, 0) << names[k];
    const std::vector<double>& v = h5.columns[size_t(col)];
    ASSERT_EQ(v.size(), rows.size()) << names[k];
    for (size_t r = 0; r < rows.size(); ++r)
      EXPECT_NEAR(v[r], rows[r][k], 1e-11 * std::abs(v[r]) + 1e-300) << names[k] << " row " << r;
  }

  // The columns mean what they say (from the h5's exact values): the Euler angles rebuild the
  // quaternion, total loads are pressure plus viscous, and the body, pushed by an asymmetric load,
  // starts to sway, roll and yaw.
  auto at = [&](const char* name, size_t r) { return h5.columns[size_t(h5.find(name))][r]; };
  const double deg = M_PI / 180;
  for (size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Quaterniond q(at("qw", r), at("qx", r), at("qy", r), at("qz", r));
    EXPECT_NEAR(q.norm(), 1.0, 1e-12) << "row " << r;
    const Eigen::Matrix3d euler = (Eigen::AngleAxisd(at("yaw", r) * deg, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(-at("theta", r) * deg, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(at("roll", r) * deg, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
    EXPECT_LT((euler - q.toRotationMatrix()).norm(), 1e-12) << "row " << r;
    for (const char* load : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}) {
      const std::string l(load);
      const double total = at(load, r), parts = at((l + "_pressure").c_str(), r) + at((l + "_viscous").c_str(), r);
      EXPECT_NEAR(total, parts, 1e-12 * (std::abs(total) + 1e-12)) << l << " row " << r;
    }
  }
  EXPECT_NEAR(at("theta", 0), 5.0, 1e-12);  // the case's pitch_deg, positive nose-up
  const size_t last = rows.size() - 1;
  for (const char* moving : {"Fy", "Mx", "Mz", "wx", "wz", "wx_dot", "wz_dot", "ay", "roll", "yaw"})
    EXPECT_NE(at(moving, last), 0.0) << moving << " is zero at the last step";
  EXPECT_NEAR(at("vy", 0), -0.2, 1e-15);
  EXPECT_EQ(at("step", last), double(steps));

  // `plunge analyze` reads the run by name.
  const analysis::RunHistory history = analysis::read_history(run.string());
  EXPECT_EQ(history.size(), rows.size());
  fs::remove_all(dir);
  std::cout << "[ history ] " << names.size() << " columns, " << rows.size() << " rows, "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
}
