#include "solver/output.hpp"

#include "solver/hdf5_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace plunge::solver {

namespace fs = std::filesystem;

namespace {

using HostView3 = Kokkos::View<Real***, Kokkos::LayoutRight, Kokkos::HostSpace>;

// Interior of a padded view (extents n + 2g + extra), transposed to x-fastest order.
std::vector<double> interior_xfast(const HostView3& v, int g, int nx, int ny, int nz) {
  std::vector<double> out(static_cast<size_t>(nx) * ny * nz);
  size_t m = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) out[m++] = v(i + g, j + g, k + g);
  return out;
}

std::string snapshot_name(long step) {
  std::ostringstream s;
  s << "snap_" << std::setw(6) << std::setfill('0') << step << ".h5";
  return s.str();
}

void write_pose(hid_t obj, double time, long step, const Pose& pose) {
  h5::write_attribute(obj, "time", std::vector<double>{time});
  h5::write_attribute(obj, "step", std::vector<double>{static_cast<double>(step)});
  h5::write_attribute(obj, "position", std::vector<double>(pose.position, pose.position + 3));
  h5::write_attribute(obj, "quaternion", std::vector<double>(pose.quaternion, pose.quaternion + 4));
}

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  h5::rename_into_place(tmp, path);
}

}  // namespace

SnapshotWriter::SnapshotWriter(const std::string& run_dir, bool inertial_frame)
    : run_dir_(run_dir), inertial_frame_(inertial_frame) {
  fs::create_directories(fs::path(run_dir_) / "fields");
}

std::string SnapshotWriter::write(const Grid& grid, const FlowFields& fields, double time, long step,
                                  const Pose& pose) {
  const int g = Grid::ghosts;
  const int nx = grid.cells(0), ny = grid.cells(1), nz = grid.cells(2);
  const std::string rel = "fields/" + snapshot_name(step);
  const std::string path = (fs::path(run_dir_) / rel).string();
  h5::write_atomically(path, [&](hid_t file) {
    write_pose(file, time, step, pose);
    {
      h5::Handle grp = h5::create_group(file, "grid");
      const char* names[3] = {"x", "y", "z"};
      for (int d = 0; d < 3; ++d)
        h5::write_doubles(grp, names[d], {grid.nodes(d).size()}, grid.nodes(d).data());
    }
    h5::Handle cells = h5::create_group(file, "cells");
    const std::vector<hsize_t> cdims{hsize_t(nz), hsize_t(ny), hsize_t(nx)};
    for (const auto& f : fields.cell_fields()) {
      auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f.view);
      auto data = interior_xfast(host, g, nx, ny, nz);
      h5::write_doubles(cells, f.name, cdims, data.data());
    }
    h5::Handle faces = h5::create_group(file, "faces");
    std::vector<double> centred(static_cast<size_t>(nx) * ny * nz * 3);
    for (const auto& f : fields.face_fields()) {
      for (int d = 0; d < 3; ++d) {
        auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f.view[d]);
        const int ext[3] = {nx + (d == 0), ny + (d == 1), nz + (d == 2)};
        auto data = interior_xfast(host, g, ext[0], ext[1], ext[2]);
        const char* suffix[3] = {"_x", "_y", "_z"};
        h5::write_doubles(faces, f.name + suffix[d],
                          {hsize_t(ext[2]), hsize_t(ext[1]), hsize_t(ext[0])}, data.data());
        if (f.name != "velocity") continue;
        // Cell-centred velocity for ParaView: the mean of the two faces normal to each axis.
        const int off[3] = {d == 0, d == 1, d == 2};
        size_t m = 0;
        for (int k = 0; k < nz; ++k)
          for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i, ++m)
              centred[3 * m + d] = 0.5 * (host(i + g, j + g, k + g) + host(i + g + off[0], j + g + off[1], k + g + off[2]));
      }
    }
    h5::write_doubles(cells, "velocity", {hsize_t(nz), hsize_t(ny), hsize_t(nx), 3}, centred.data());
    if (inertial_frame_) {
      h5::Handle grp = h5::create_group(file, "inertial");
      std::vector<double> xyz(static_cast<size_t>(nx + 1) * (ny + 1) * (nz + 1) * 3);
      size_t m = 0;
      for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
          for (int i = 0; i <= nx; ++i, ++m) {
            const double p[3] = {grid.nodes(0)[i], grid.nodes(1)[j], grid.nodes(2)[k]};
            pose.to_inertial(p, &xyz[3 * m]);
          }
      h5::write_doubles(grp, "xyz", {hsize_t(nz + 1), hsize_t(ny + 1), hsize_t(nx + 1), 3}, xyz.data());
    }
  });
  cell_names_.clear();
  for (const auto& f : fields.cell_fields()) cell_names_.push_back(f.name);
  entries_.push_back({rel, time, step, pose});
  write_xdmf(grid, false);
  if (inertial_frame_) write_xdmf(grid, true);
  return path;
}

void SnapshotWriter::write_xdmf(const Grid& grid, bool inertial) const {
  const int nx = grid.cells(0), ny = grid.cells(1), nz = grid.cells(2);
  std::ostringstream x;
  x << std::setprecision(17);
  const std::string cdims = std::to_string(nz) + " " + std::to_string(ny) + " " + std::to_string(nx);
  const std::string ndims = std::to_string(nz + 1) + " " + std::to_string(ny + 1) + " " + std::to_string(nx + 1);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"" << (inertial ? "fields_inertial" : "fields") << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries_) {
    x << "   <Grid Name=\"step_" << e.step << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << e.time << "\"/>\n"
      << "    <Information Name=\"pose\" Value=\"position " << e.pose.position[0] << " " << e.pose.position[1] << " "
      << e.pose.position[2] << " quaternion " << e.pose.quaternion[0] << " " << e.pose.quaternion[1] << " "
      << e.pose.quaternion[2] << " " << e.pose.quaternion[3] << "\"/>\n";
    if (inertial) {
      x << "    <Topology TopologyType=\"3DSMesh\" Dimensions=\"" << ndims << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n"
        << "     <DataItem Dimensions=\"" << ndims << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << e.file << ":/inertial/xyz</DataItem>\n    </Geometry>\n";
    } else {
      x << "    <Topology TopologyType=\"3DRectMesh\" Dimensions=\"" << ndims << "\"/>\n"
        << "    <Geometry GeometryType=\"VXVYVZ\">\n";
      const int n[3] = {nx, ny, nz};
      const char* axes[3] = {"x", "y", "z"};
      for (int d = 0; d < 3; ++d)
        x << "     <DataItem Dimensions=\"" << n[d] + 1 << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
          << e.file << ":/grid/" << axes[d] << "</DataItem>\n";
      x << "    </Geometry>\n";
    }
    for (const std::string& name : cell_names_)
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << cdims << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << e.file << ":/cells/" << name << "</DataItem>\n    </Attribute>\n";
    x << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
      << "     <DataItem Dimensions=\"" << cdims << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
      << e.file << ":/cells/velocity</DataItem>\n    </Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_atomically((fs::path(run_dir_) / (inertial ? "fields_inertial.xmf" : "fields.xmf")).string(), x.str());
}

void write_checkpoint(const std::string& path, const Grid& grid, const FlowFields& fields, const CheckpointMeta& meta) {
  h5::write_atomically(path, [&](hid_t file) {
    write_pose(file, meta.time, meta.step, meta.pose);
    h5::write_attribute(file, "dt", std::vector<double>{meta.dt});
    h5::write_attribute(file, "cells_per_axis",
                        std::vector<double>{double(grid.cells(0)), double(grid.cells(1)), double(grid.cells(2))});
    h5::write_attribute(file, "format", std::string("plunge checkpoint 1"));
    h5::Handle cells = h5::create_group(file, "cells");
    for (const auto& f : fields.cell_fields()) {
      auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f.view);
      h5::write_doubles(cells, f.name, {host.extent(0), host.extent(1), host.extent(2)}, host.data());
    }
    h5::Handle faces = h5::create_group(file, "faces");
    for (const auto& f : fields.face_fields()) {
      const char* suffix[3] = {"_x", "_y", "_z"};
      for (int d = 0; d < 3; ++d) {
        auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f.view[d]);
        h5::write_doubles(faces, f.name + suffix[d], {host.extent(0), host.extent(1), host.extent(2)}, host.data());
      }
    }
  });
}

namespace {
void read_into(hid_t group, const std::string& name, const View3& view, const std::string& path) {
  std::vector<hsize_t> dims;
  auto data = h5::read_doubles(group, name, &dims);
  if (dims.size() != 3 || dims[0] != view.extent(0) || dims[1] != view.extent(1) || dims[2] != view.extent(2))
    throw std::runtime_error(path + ": field " + name + " has a shape that does not match the grid");
  auto host = Kokkos::create_mirror_view(view);
  std::copy(data.begin(), data.end(), host.data());
  Kokkos::deep_copy(view, host);
}
}  // namespace

CheckpointMeta read_checkpoint(const std::string& path, const Grid& grid, FlowFields& fields) {
  h5::Handle file = h5::open_file_read(path);
  const std::string format = h5::read_string_attribute(file, "format");
  if (format != "plunge checkpoint 1") throw std::runtime_error(path + ": not a plunge checkpoint (" + format + ")");
  const auto n = h5::read_attribute(file, "cells_per_axis");
  if (n.size() != 3 || n[0] != grid.cells(0) || n[1] != grid.cells(1) || n[2] != grid.cells(2))
    throw std::runtime_error(path + ": checkpoint grid does not match the case's grid");
  CheckpointMeta meta;
  meta.time = h5::read_attribute(file, "time").at(0);
  meta.step = static_cast<long>(h5::read_attribute(file, "step").at(0));
  meta.dt = h5::read_attribute(file, "dt").at(0);
  const auto pos = h5::read_attribute(file, "position");
  const auto q = h5::read_attribute(file, "quaternion");
  std::copy(pos.begin(), pos.end(), meta.pose.position);
  std::copy(q.begin(), q.end(), meta.pose.quaternion);
  for (const auto& f : fields.cell_fields()) read_into(file, "cells/" + f.name, f.view, path);
  const char* suffix[3] = {"_x", "_y", "_z"};
  for (const auto& f : fields.face_fields())
    for (int d = 0; d < 3; ++d) read_into(file, "faces/" + f.name + suffix[d], f.view[d], path);
  return meta;
}

HistoryRow& HistoryRow::add(const std::string& name, const std::string& unit, double value) {
  columns_.push_back({name, unit});
  values_.push_back(value);
  return *this;
}

History::History(const std::string& run_dir) : run_dir_(run_dir) {
  fs::create_directories(run_dir_);
  const std::string path = (fs::path(run_dir_) / "history.csv").string();
  csv_.open(path, std::ios::trunc);
  if (!csv_) throw std::runtime_error("cannot write " + path);
}

void History::check_columns(const HistoryRow& row) const {
  const std::vector<Column>& got = row.columns();
  const auto quoted = [](const Column& c) { return "'" + c.name + "' [" + c.unit + "]"; };
  for (size_t c = 0; c < std::max(got.size(), columns_.size()); ++c) {
    if (c < got.size() && c < columns_.size() && got[c].name == columns_[c].name && got[c].unit == columns_[c].unit)
      continue;
    std::string what = "history row " + std::to_string(rows() + 1) + ", column " + std::to_string(c + 1) + ": ";
    if (c >= got.size())
      what += "missing; the header has " + quoted(columns_[c]) + " there";
    else if (c >= columns_.size())
      what += quoted(got[c]) + " is not in the header (" + std::to_string(columns_.size()) + " columns)";
    else
      what += quoted(got[c]) + " where the header has " + quoted(columns_[c]);
    throw std::logic_error(what);
  }
}

void History::append(const HistoryRow& row) {
  if (row.size() == 0) throw std::logic_error("history row without columns");
  if (columns_.empty()) {
    // The first row makes the header: names that the CSV header (name[unit], comma-separated)
    // and HDF5 (/history/<name>, unique) can hold.
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string& name = row.columns()[c].name;
      if (name.empty() || name.find_first_of(",[]/ ") != std::string::npos)
        throw std::logic_error("history column " + std::to_string(c + 1) + ": name '" + name +
                               "' is empty or holds one of , [ ] / or a space");
      for (size_t d = 0; d < c; ++d)
        if (row.columns()[c].name == row.columns()[d].name)
          throw std::logic_error("history column '" + row.columns()[c].name + "' appears twice (columns " +
                                 std::to_string(d + 1) + " and " + std::to_string(c + 1) + ")");
    }
    columns_ = row.columns();
    for (size_t c = 0; c < columns_.size(); ++c)
      csv_ << (c ? "," : "") << columns_[c].name << "[" << columns_[c].unit << "]";
    csv_ << "\n";
  } else {
    check_columns(row);
  }
  const std::vector<double>& values = row.values();
  rows_.insert(rows_.end(), values.begin(), values.end());
  char buf[32];
  for (size_t c = 0; c < values.size(); ++c) {
    std::snprintf(buf, sizeof buf, "%.12g", values[c]);
    csv_ << (c ? "," : "") << buf;
  }
  csv_ << "\n";
  csv_.flush();
}

void History::write_hdf5() const {
  const size_t n = rows();
  h5::write_atomically((fs::path(run_dir_) / "history.h5").string(), [&](hid_t file) {
    h5::Handle grp = h5::create_group(file, "history");
    std::vector<double> col(n);
    for (size_t c = 0; c < columns_.size(); ++c) {
      for (size_t r = 0; r < n; ++r) col[r] = rows_[r * columns_.size() + c];
      h5::write_doubles(grp, columns_[c].name, {n}, col.data());
      h5::Handle set(H5Dopen2(grp, columns_[c].name.c_str(), H5P_DEFAULT), H5Dclose, "dataset");
      h5::write_attribute(set, "unit", columns_[c].unit);
    }
  });
}

}  // namespace plunge::solver
