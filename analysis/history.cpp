// Run history readers (see history.hpp for the formats).
#include "analysis/history.hpp"
#include "analysis/h5_read.hpp"
#include "solver/printable.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace plunge::analysis {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// "az[m/s2]" -> ("az", "m/s2").
void split_header(const std::string& field, std::string& name, std::string& unit) {
  const auto open = field.find('[');
  if (open == std::string::npos) {
    name = trim(field);
    unit.clear();
    return;
  }
  name = trim(field.substr(0, open));
  const auto close = field.find(']', open);
  unit = trim(field.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1));
}

// A name or a field from a file, safe to print: plunge::printable (solver/printable.hpp, a
// header of the standard library alone, so analysis/ still links nothing of the solver).
std::string shown(const std::string& s) { return plunge::printable(s); }

// The first byte no text file holds (a NUL, a control character other than white space), or npos.
std::size_t first_binary_byte(const std::string& bytes) {
  for (std::size_t m = 0; m < bytes.size(); ++m) {
    const unsigned char c = static_cast<unsigned char>(bytes[m]);
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') || c == 0x7f) return m;
  }
  return std::string::npos;
}

bool has_extension(const std::string& path, const char* ext) {
  return fs::path(path).extension().string() == ext;
}

struct LinkVisit {
  std::vector<std::string> names;
};

herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<LinkVisit*>(data)->names.emplace_back(name);
  return 0;
}

std::string read_unit_attribute(hid_t dset) {
  if (H5Aexists(dset, "unit") <= 0) return {};
  H5Handle attr{H5Aopen(dset, "unit", H5P_DEFAULT), H5Aclose};
  if (attr.id < 0) return {};
  H5Handle type{H5Aget_type(attr.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) return {};
  if (H5Tis_variable_str(type.id) > 0) {
    H5Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(mem.id, H5T_VARIABLE);
    char* value = nullptr;
    if (H5Aread(attr.id, mem.id, &value) < 0 || !value) return {};
    std::string unit(value);
    H5free_memory(value);
    return unit;
  }
  const std::size_t size = H5Tget_size(type.id);
  std::string buf(size + 1, '\0');
  H5Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(mem.id, size + 1);
  if (H5Aread(attr.id, mem.id, buf.data()) < 0) return {};
  return std::string(buf.c_str());
}

const std::vector<double>* pick(const ColumnTable& table, const char* name) {
  const int i = table.find(name);
  return i < 0 ? nullptr : &table.columns[static_cast<std::size_t>(i)];
}

}  // namespace

int ColumnTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

ColumnTable read_columns_csv(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open the history file");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // A binary file read as CSV made a header of raw bytes, printed back as column names.
  if (bytes.rfind("\x89HDF\r\n\x1a\n", 0) == 0)
    throw std::runtime_error(path + ": is an HDF5 file, not a CSV history (give it a .h5 name)");
  const std::size_t binary = first_binary_byte(bytes);
  if (binary != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(bytes[binary]));
    throw std::runtime_error(path + ": not a CSV history: binary data (byte " + byte + " at offset " +
                             std::to_string(binary) + "); give a run folder, its history.csv or its history.h5");
  }
  std::istringstream in(bytes);
  ColumnTable table;
  table.source = path;
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = split_commas(t);
    if (!have_header) {
      for (const auto& f : fields) {
        std::string name, unit;
        split_header(f, name, unit);
        if (name.empty()) {
          throw std::runtime_error(path + ":" + std::to_string(line_no) +
                                   ": empty column name in the header");
        }
        table.names.push_back(name);
        table.units.push_back(unit);
      }
      table.columns.resize(table.names.size());
      have_header = true;
      continue;
    }
    if (fields.size() != table.names.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " +
                               std::to_string(fields.size()) + " fields, the header has " +
                               std::to_string(table.names.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const char* s = fields[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (fields[c].empty() || end == s || *end != '\0') {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": column " +
                                 shown(table.names[c]) + " holds '" + shown(fields[c]) + "', not a number");
      }
      table.columns[c].push_back(v);
    }
    table.row_lines.push_back(line_no);
  }
  if (!have_header) throw std::runtime_error(path + ": no header line (an empty file?)");
  return table;
}

ColumnTable read_columns_h5(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error(path + ": cannot open the history file");
  QuietHdf5 quiet;  // the messages below say what went wrong

  H5Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw std::runtime_error(path + ": not a readable HDF5 file");
  if (H5Lexists(file.id, "/history", H5P_DEFAULT) <= 0) {
    throw std::runtime_error(path + ": no group /history");
  }
  H5Handle group{H5Gopen2(file.id, "/history", H5P_DEFAULT), H5Gclose};
  if (group.id < 0) throw std::runtime_error(path + ": /history is not a group");

  LinkVisit visit;
  H5Literate(group.id, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, collect_link, &visit);
  if (visit.names.empty()) {
    // Files written without creation-order tracking only iterate by name.
    H5Literate(group.id, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_link, &visit);
  }

  ColumnTable table;
  table.source = path;
  for (const auto& name : visit.names) {
    // Sub-groups and other objects are not columns; skip them.
    H5Handle dset{H5Oopen(group.id, name.c_str(), H5P_DEFAULT), H5Oclose};
    if (dset.id < 0 || H5Iget_type(dset.id) != H5I_DATASET) continue;
    H5Handle space{H5Dget_space(dset.id), H5Sclose};
    if (H5Sget_simple_extent_ndims(space.id) != 1) {
      throw std::runtime_error(path + ": /history/" + name + " is not one-dimensional");
    }
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.id, &n, nullptr);
    std::vector<double> values(static_cast<std::size_t>(n));
    if (n > 0 && H5Dread(dset.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
      throw std::runtime_error(path + ": cannot read /history/" + name + " as doubles");
    }
    table.names.push_back(name);
    table.units.push_back(read_unit_attribute(dset.id));
    table.columns.push_back(std::move(values));
  }
  return table;
}

RunHistory history_from_columns(const ColumnTable& table) {
  RunHistory h;
  h.source = table.source;
  for (const char* required : {"t", "z", "vz", "az"}) {
    if (table.find(required) < 0) {
      std::string have;
      for (const auto& n : table.names) have += (have.empty() ? "" : ", ") + n;
      throw std::runtime_error(table.source + ": missing column '" + required +
                               "' (needs t, z, vz, az; has " + (have.empty() ? "none" : shown(have)) + ")");
    }
  }
  const std::size_t n = pick(table, "t")->size();
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c].size() != n) {
      throw std::runtime_error(table.source + ": column " + shown(table.names[c]) + " has " +
                               std::to_string(table.columns[c].size()) + " values, t has " +
                               std::to_string(n));
    }
  }
  if (n < 2) {
    throw std::runtime_error(table.source + ": " + std::to_string(n) +
                             " samples; a history needs at least 2");
  }
  auto get = [&](const char* name, std::vector<double>& dst) {
    if (const auto* col = pick(table, name)) dst = *col;
  };
  get("t", h.t);
  get("x", h.x);
  get("z", h.z);
  get("theta", h.theta);
  get("vx", h.vx);
  get("vz", h.vz);
  get("ax", h.ax);
  get("az", h.az);
  get("wy_dot", h.wy_dot);
  get("z_low", h.z_low);
  const int theta_col = table.find("theta");
  if (theta_col >= 0 && table.units[static_cast<std::size_t>(theta_col)] == "rad") {
    for (auto& v : h.theta) v *= 180.0 / 3.14159265358979323846;
  }
  // A NaN would reach the smoothing as "lowess: point 110 is not finite": say where it is.
  for (const char* name : {"t", "x", "z", "theta", "vx", "vz", "ax", "az", "wy_dot", "z_low"}) {
    const auto* col = pick(table, name);
    if (!col) continue;
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite((*col)[i])) {
        const std::string where = table.row_lines.size() == n ? ":" + std::to_string(table.row_lines[i]) : "";
        throw std::runtime_error(table.source + where + ": column " + name + " holds " + std::to_string((*col)[i]) +
                                 " in row " + std::to_string(i + 1) + " (the run's sample " + std::to_string(i) +
                                 "); the analysis needs finite numbers (a diverged run? cut the history before it)");
      }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(h.t[i]) || (i > 0 && !(h.t[i] > h.t[i - 1]))) {
      throw std::runtime_error(table.source + ": t must increase strictly; sample " +
                               std::to_string(i) + " has t = " + std::to_string(h.t[i]));
    }
  }
  return h;
}

RunHistory read_history(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const fs::path h5 = fs::path(path) / "history.h5";
    const fs::path csv = fs::path(path) / "history.csv";
    // history.csv is flushed at every row, history.h5 rewritten at snapshots and checkpoints: a
    // killed run's CSV is ahead. The HDF5 file (full precision) wins unless the CSV has more rows.
    if (fs::exists(h5) && fs::exists(csv)) {
      RunHistory from_h5 = history_from_columns(read_columns_h5(h5.string()));
      try {
        RunHistory from_csv = history_from_columns(read_columns_csv(csv.string()));
        if (from_csv.t.size() > from_h5.t.size()) return from_csv;
      } catch (const std::exception&) {
        // A CSV that does not read is not the one to prefer: the HDF5 file did.
      }
      return from_h5;
    }
    if (fs::exists(h5)) return history_from_columns(read_columns_h5(h5.string()));
    if (fs::exists(csv)) return history_from_columns(read_columns_csv(csv.string()));
    std::string cases;
    for (const auto& e : fs::directory_iterator(path, ec))
      if (e.path().extension() == ".toml" && cases.empty()) cases = e.path().filename().string();
    throw std::runtime_error(path + ": run directory without history.h5 or history.csv" +
                             (cases.empty() ? std::string() : " (it holds " + cases + ": a folder of cases, not a run?)"));
  }
  if (!fs::exists(path, ec)) {
    throw std::runtime_error(path + ": no such run (expected a run directory, a .csv or a .h5 file)");
  }
  if (has_extension(path, ".toml")) {
    throw std::runtime_error(path + ": is a case file, not a run: run it (plunge run " + path +
                             ") and analyze the folder it writes (runs/<name>)");
  }
  if (has_extension(path, ".h5") || has_extension(path, ".hdf5")) {
    return history_from_columns(read_columns_h5(path));
  }
  return history_from_columns(read_columns_csv(path));
}

void write_history_csv(const RunHistory& h, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  struct Col {
    const char* header;
    const std::vector<double>* v;
  };
  const Col all[] = {{"t[s]", &h.t},           {"x[m]", &h.x},         {"z[m]", &h.z},
                     {"theta[deg]", &h.theta}, {"vx[m/s]", &h.vx},     {"vz[m/s]", &h.vz},
                     {"ax[m/s2]", &h.ax},      {"az[m/s2]", &h.az},    {"wy_dot[rad/s2]", &h.wy_dot},
                     {"z_low[m]", &h.z_low}};
  std::vector<Col> cols;
  for (const auto& c : all) {
    if (!c.v->empty()) cols.push_back(c);
  }
  for (std::size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c].header;
  out << "\n";
  char buf[32];
  for (std::size_t i = 0; i < h.t.size(); ++i) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", (*cols[c].v)[i]);
      out << (c ? "," : "") << buf;
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace plunge::analysis
