#include "solver/output.hpp"

#include "solver/hdf5_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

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

void SnapshotWriter::restore(const Grid& grid, const FlowFields& fields, const std::vector<Entry>& entries) {
  entries_ = entries;
  cell_names_.clear();
  for (const auto& f : fields.cell_fields()) cell_names_.push_back(f.name);
  write_xdmf(grid, false);
  if (inertial_frame_) write_xdmf(grid, true);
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

namespace {

constexpr const char* checkpoint_format = "plunge checkpoint 2";

void write_vector(hid_t group, const std::string& name, const double* v, hsize_t n) {
  h5::write_doubles(group, name, {n}, v);
}
std::vector<double> read_vector(hid_t group, const std::string& name, size_t n, const std::string& path) {
  std::vector<double> v = h5::read_doubles(group, name);
  if (v.size() != n) throw std::runtime_error(path + ": checkpoint entry " + name + " has the wrong size");
  return v;
}

void write_body(hid_t file, const bodies::RigidBodyMemory& m) {
  h5::Handle g = h5::create_group(file, "body");
  const bodies::RigidBodyState& s = m.state;
  const double attitude[4] = {s.attitude.w(), s.attitude.x(), s.attitude.y(), s.attitude.z()};
  write_vector(g, "time", &s.time, 1);
  write_vector(g, "position", s.position.data(), 3);
  write_vector(g, "velocity", s.velocity.data(), 3);
  write_vector(g, "attitude_wxyz", attitude, 4);
  write_vector(g, "angular_velocity", s.angular_velocity.data(), 3);
  write_vector(g, "force", s.force.data(), 3);
  write_vector(g, "moment", s.moment.data(), 3);
  write_vector(g, "acceleration", s.acceleration.data(), 3);
  write_vector(g, "angular_acceleration", s.angular_acceleration.data(), 3);
  write_vector(g, "velocity_before", m.velocity_before.data(), 3);
  write_vector(g, "angular_velocity_before", m.angular_velocity_before.data(), 3);
  write_vector(g, "dt_before", &m.dt_before, 1);
  const double steps = double(m.steps);
  write_vector(g, "steps", &steps, 1);
  h5::write_doubles(g, "fluid_response", {6, 6}, m.response.data());  // Eigen's column-major order
}

bodies::RigidBodyMemory read_body(hid_t file, const std::string& path) {
  bodies::RigidBodyMemory m;
  bodies::RigidBodyState& s = m.state;
  const auto vec3 = [&](const std::string& name) {
    const std::vector<double> v = read_vector(file, "body/" + name, 3, path);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  s.time = read_vector(file, "body/time", 1, path)[0];
  s.position = vec3("position");
  s.velocity = vec3("velocity");
  const std::vector<double> q = read_vector(file, "body/attitude_wxyz", 4, path);
  s.attitude = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  s.angular_velocity = vec3("angular_velocity");
  s.force = vec3("force");
  s.moment = vec3("moment");
  s.acceleration = vec3("acceleration");
  s.angular_acceleration = vec3("angular_acceleration");
  m.velocity_before = vec3("velocity_before");
  m.angular_velocity_before = vec3("angular_velocity_before");
  m.dt_before = read_vector(file, "body/dt_before", 1, path)[0];
  m.steps = static_cast<long>(read_vector(file, "body/steps", 1, path)[0]);
  const std::vector<double> r = read_vector(file, "body/fluid_response", 36, path);
  std::copy(r.begin(), r.end(), m.response.data());
  return m;
}

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (size_t n = 0; n < parts.size(); ++n) out += (n ? "\n" : "") + parts[n];
  return out;
}
std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  if (text.empty()) return parts;
  size_t pos = 0;
  while (true) {
    const size_t next = text.find('\n', pos);
    parts.push_back(text.substr(pos, next - pos));
    if (next == std::string::npos) return parts;
    pos = next + 1;
  }
}

void write_view(hid_t group, const std::string& name, const View3& view) {
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), view);
  h5::write_doubles(group, name, {host.extent(0), host.extent(1), host.extent(2)}, host.data());
}

void read_into(hid_t group, const std::string& name, const View3& view, const std::string& path) {
  std::vector<hsize_t> dims;
  auto data = h5::read_doubles(group, name, &dims);
  if (dims.size() != 3 || dims[0] != view.extent(0) || dims[1] != view.extent(1) || dims[2] != view.extent(2))
    throw std::runtime_error(path + ": field " + name + " has a shape that does not match the grid");
  auto host = Kokkos::create_mirror_view(view);
  std::copy(data.begin(), data.end(), host.data());
  Kokkos::deep_copy(view, host);
}

const char* face_suffix[3] = {"_x", "_y", "_z"};

}  // namespace

void write_checkpoint(const std::string& path, const Grid& grid, const FlowFields& fields, const CheckpointMeta& meta,
                      void (*before_rename)()) {
  h5::write_atomically(
      path,
      [&](hid_t file) {
        write_pose(file, meta.time, meta.step, meta.pose);
        h5::write_attribute(file, "dt", std::vector<double>{meta.dt});
        h5::write_attribute(file, "cells_per_axis",
                            std::vector<double>{double(grid.cells(0)), double(grid.cells(1)), double(grid.cells(2))});
        h5::write_attribute(file, "format", std::string(checkpoint_format));
        {
          h5::Handle cells = h5::create_group(file, "cells");
          for (const auto& f : fields.cell_fields()) write_view(cells, f.name, f.view);
          h5::Handle faces = h5::create_group(file, "faces");
          for (const auto& f : fields.face_fields())
            for (int d = 0; d < 3; ++d) write_view(faces, f.name + face_suffix[d], f.view[d]);
        }
        {
          h5::Handle solver = h5::create_group(file, "solver");
          for (const auto& f : meta.extra_cells)
            if (f.view.data()) write_view(solver, f.name, f.view);
          for (const auto& f : meta.extra_faces)
            for (int d = 0; d < 3; ++d) write_view(solver, f.name + face_suffix[d], f.view[d]);
          const Frame& c = meta.continuity_frame;
          const double frame[6] = {c.velocity[0], c.velocity[1], c.velocity[2],
                                   c.angular_velocity[0], c.angular_velocity[1], c.angular_velocity[2]};
          write_vector(solver, "continuity_frame", frame, 6);
        }
        {
          h5::Handle run = h5::create_group(file, "run");
          const LoopState& l = meta.loop;
          const GuardState& g = l.guard;
          const double loop[5] = {l.dt, l.dt_previous, l.next_snapshot, l.next_checkpoint, meta.contact_time};
          write_vector(run, "dt_dt_previous_next_snapshot_next_checkpoint_contact", loop, 5);
          const double guard[5] = {double(g.high_residual), double(g.unconverged_pressure), double(g.growth),
                                   double(g.at_dt_min), g.last_acceleration};
          write_vector(run, "guard", guard, 5);
          if (l.peak_step >= 0) {
            const double peak[3] = {l.peak_value, l.peak_time, double(l.peak_step)};
            write_vector(run, "peak_value_time_step", peak, 3);
          }
          h5::write_text(run, "case_text", meta.case_text);
        }
        if (meta.has_body) write_body(file, meta.body);
        {
          h5::Handle history = h5::create_group(file, "history");
          std::vector<std::string> names, units;
          for (const auto& c : meta.history_columns) {
            names.push_back(c.name);
            units.push_back(c.unit);
          }
          h5::write_text(history, "columns", join(names));
          h5::write_text(history, "units", join(units));
          const hsize_t n = meta.history_columns.size();
          h5::write_doubles(history, "rows", {n ? meta.history_rows.size() / n : 0, n}, meta.history_rows.data());
        }
        {
          h5::Handle snaps = h5::create_group(file, "snapshots");
          std::vector<double> table;
          std::vector<std::string> files;
          for (const auto& e : meta.snapshots) {
            table.insert(table.end(), {double(e.step), e.time});
            table.insert(table.end(), e.pose.position, e.pose.position + 3);
            table.insert(table.end(), e.pose.quaternion, e.pose.quaternion + 4);
            files.push_back(e.file);
          }
          h5::write_doubles(snaps, "step_time_position_quaternion", {meta.snapshots.size(), 9}, table.data());
          h5::write_text(snaps, "files", join(files));
        }
      },
      before_rename);
}

CheckpointMeta read_checkpoint(const std::string& path, const Grid& grid, FlowFields& fields,
                               const std::vector<FlowFields::NamedCell>& extra_cells,
                               const std::vector<FlowFields::NamedFace>& extra_faces) {
  h5::Handle file = h5::open_file_read(path);
  const std::string format = h5::read_string_attribute(file, "format");
  if (format != checkpoint_format)
    throw std::runtime_error(path + ": '" + format + "' is not a checkpoint this plunge can restart from (it reads '" +
                             checkpoint_format + "')");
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
  for (const auto& f : fields.face_fields())
    for (int d = 0; d < 3; ++d) read_into(file, "faces/" + f.name + face_suffix[d], f.view[d], path);
  for (const auto& f : extra_cells)
    if (h5::exists(file, "solver/" + f.name)) read_into(file, "solver/" + f.name, f.view, path);
  for (const auto& f : extra_faces)
    for (int d = 0; d < 3; ++d) read_into(file, "solver/" + f.name + face_suffix[d], f.view[d], path);
  const std::vector<double> frame = read_vector(file, "solver/continuity_frame", 6, path);
  for (int a = 0; a < 3; ++a) {
    meta.continuity_frame.velocity[a] = frame[a];
    meta.continuity_frame.angular_velocity[a] = frame[3 + a];
  }
  const std::vector<double> loop = read_vector(file, "run/dt_dt_previous_next_snapshot_next_checkpoint_contact", 5, path);
  meta.loop.dt = loop[0];
  meta.loop.dt_previous = loop[1];
  meta.loop.next_snapshot = loop[2];
  meta.loop.next_checkpoint = loop[3];
  meta.contact_time = loop[4];
  const std::vector<double> guard = read_vector(file, "run/guard", 5, path);
  meta.loop.guard = {int(guard[0]), int(guard[1]), int(guard[2]), int(guard[3]), guard[4]};
  if (h5::exists(file, "run/peak_value_time_step")) {
    const std::vector<double> peak = read_vector(file, "run/peak_value_time_step", 3, path);
    meta.loop.peak_value = peak[0];
    meta.loop.peak_time = peak[1];
    meta.loop.peak_step = static_cast<long>(peak[2]);
  }
  meta.case_text = h5::read_text(file, "run/case_text");
  meta.has_body = h5::exists(file, "body");
  if (meta.has_body) meta.body = read_body(file, path);
  const std::vector<std::string> names = split(h5::read_text(file, "history/columns"));
  const std::vector<std::string> units = split(h5::read_text(file, "history/units"));
  if (names.size() != units.size()) throw std::runtime_error(path + ": history columns and units differ in number");
  for (size_t c = 0; c < names.size(); ++c) meta.history_columns.push_back({names[c], units[c]});
  std::vector<hsize_t> dims;
  meta.history_rows = h5::read_doubles(file, "history/rows", &dims);
  if (dims.size() != 2 || dims[1] != names.size())
    throw std::runtime_error(path + ": history rows do not match its " + std::to_string(names.size()) + " columns");
  const std::vector<double> table = h5::read_doubles(file, "snapshots/step_time_position_quaternion", &dims);
  const std::vector<std::string> files = split(h5::read_text(file, "snapshots/files"));
  if (dims.size() != 2 || dims[0] != files.size() || (dims[0] > 0 && dims[1] != 9))
    throw std::runtime_error(path + ": the snapshot table does not match its file names");
  for (size_t e = 0; e < files.size(); ++e) {
    SnapshotWriter::Entry entry{files[e], table[9 * e + 1], static_cast<long>(table[9 * e]), Pose()};
    std::copy(&table[9 * e + 2], &table[9 * e + 5], entry.pose.position);
    std::copy(&table[9 * e + 5], &table[9 * e + 9], entry.pose.quaternion);
    meta.snapshots.push_back(entry);
  }
  return meta;
}

std::string checkpoint_case_text(const std::string& path) {
  h5::Handle file = h5::open_file_read(path);
  const std::string format = h5::read_string_attribute(file, "format");
  if (format != checkpoint_format)
    throw std::runtime_error(path + ": '" + format + "' is not a checkpoint this plunge can restart from");
  return h5::read_text(file, "run/case_text");
}

RunLock::RunLock(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open the run lock " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(run_dir + ": another plunge run is writing in this folder (" + path +
                             " is locked); wait for it to end, or give another --output");
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

namespace {
bool is_snapshot_name(const std::string& name, long* step) {
  // snap_NNNNNN.h5
  if (name.size() < 9 || name.rfind("snap_", 0) != 0 || name.substr(name.size() - 3) != ".h5") return false;
  const std::string digits = name.substr(5, name.size() - 8);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  *step = std::stol(digits);
  return true;
}
bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
// Removes the entries of `dir` (not recursing) for which `remove_it(name)` holds.
template <class F>
int remove_if(const fs::path& dir, F&& remove_it) {
  int removed = 0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!remove_it(name)) continue;
    fs::remove(entry.path());  // a symbolic link is removed, not its target
    ++removed;
  }
  return removed;
}
}  // namespace

int remove_earlier_output(const std::string& run_dir) {
  const char* fixed[] = {"history.csv", "history.h5", "checkpoint.h5", "fields.xmf", "fields_inertial.xmf"};
  int removed = remove_if(run_dir, [&](const std::string& name) {
    for (const char* f : fixed)
      if (name == f) return true;
    return ends_with(name, ".tmp");
  });
  removed += remove_if(fs::path(run_dir) / "fields", [](const std::string& name) {
    long step;
    return is_snapshot_name(name, &step) || ends_with(name, ".tmp");
  });
  return removed;
}

int remove_output_after(const std::string& run_dir, long step) {
  int removed = remove_if(run_dir, [](const std::string& name) { return ends_with(name, ".tmp"); });
  removed += remove_if(fs::path(run_dir) / "fields", [step](const std::string& name) {
    long s;
    return (is_snapshot_name(name, &s) && s > step) || ends_with(name, ".tmp");
  });
  return removed;
}

HistoryRow& HistoryRow::add(const std::string& name, const std::string& unit, double value) {
  columns_.push_back({name, unit});
  values_.push_back(value);
  return *this;
}

History::History(const std::string& run_dir) : run_dir_(run_dir) { open_csv(); }

History::History(const std::string& run_dir, const std::vector<Column>& columns, const std::vector<double>& rows)
    : run_dir_(run_dir), columns_(columns), rows_(rows) {
  open_csv();
  if (columns_.empty()) return;
  write_csv_header();
  for (size_t r = 0; r < rows_.size() / columns_.size(); ++r) write_csv_row(&rows_[r * columns_.size()]);
  csv_.flush();
}

void History::open_csv() {
  fs::create_directories(run_dir_);
  const fs::path path = fs::path(run_dir_) / "history.csv";
  fs::remove(path);  // a symbolic link there is replaced, its target left alone
  csv_.open(path, std::ios::trunc);
  if (!csv_) throw std::runtime_error("cannot write " + path.string());
}

void History::write_csv_header() {
  for (size_t c = 0; c < columns_.size(); ++c) csv_ << (c ? "," : "") << columns_[c].name << "[" << columns_[c].unit << "]";
  csv_ << "\n";
}

void History::write_csv_row(const double* values) {
  char buf[32];
  for (size_t c = 0; c < columns_.size(); ++c) {
    std::snprintf(buf, sizeof buf, "%.12g", values[c]);
    csv_ << (c ? "," : "") << buf;
  }
  csv_ << "\n";
}

void History::sync() const { h5::sync_file((fs::path(run_dir_) / "history.csv").string()); }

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
    write_csv_header();
  } else {
    check_columns(row);
  }
  const std::vector<double>& values = row.values();
  rows_.insert(rows_.end(), values.begin(), values.end());
  write_csv_row(values.data());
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
