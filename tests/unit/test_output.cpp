#include "solver/hdf5_file.hpp"
#include "solver/output.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

using namespace plunge;
using namespace plunge::solver;
namespace fs = std::filesystem;

namespace {
Grid test_grid() {
  AxisSpec x, y, z;
  x.lo = 0, x.hi = 1, x.zones = {{0.3, 0.5, 0.05}}, x.stretch_ratio = 1.2;
  y.lo = 0, y.hi = 0.2, y.cells = 3;
  z.lo = -0.4, z.hi = 0.1, z.cells = 6;
  return Grid(x, y, z);
}

void fill_random(const View3& v, unsigned seed) {
  auto h = Kokkos::create_mirror_view(v);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> dist(-1e3, 1e3);
  for (size_t m = 0; m < h.size(); ++m) h.data()[m] = dist(gen);
  Kokkos::deep_copy(v, h);
}

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("plunge_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool bitwise_equal(const View3& a, const View3& b) {
  auto ha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a);
  auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b);
  return ha.size() == hb.size() && std::memcmp(ha.data(), hb.data(), ha.size() * sizeof(double)) == 0;
}

std::string debian_python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }
}  // namespace

TEST(Output, CheckpointRoundTripsEveryFieldBitForBit) {
  Grid grid = test_grid();
  FlowFields a(grid), b(grid);
  unsigned seed = 10;
  for (auto& f : a.cell_fields()) fill_random(f.view, seed++);
  for (auto& f : a.face_fields())
    for (int d = 0; d < 3; ++d) fill_random(f.view[d], seed++);
  CheckpointMeta meta;
  meta.time = 0.1 + 1e-17;
  meta.step = 1234;
  meta.dt = 1.0 / 3.0;
  meta.pose.position[2] = -0.25;
  meta.pose.quaternion[0] = std::cos(0.05);
  meta.pose.quaternion[2] = std::sin(0.05);
  // The carried state of a restart: loop, guard, body, solver fields, history, snapshots.
  meta.loop.dt = 1.0 / 3.0;
  meta.loop.dt_previous = 2.0 / 7.0;
  meta.loop.next_snapshot = 0.3 + 1e-17;
  meta.loop.next_checkpoint = 1e300;
  meta.loop.guard = {1, 2, 0, 3, 123.456};
  meta.contact_time = 0.01;
  meta.case_text = "[case]\nname = \"x\"\n";
  meta.continuity_frame.velocity[2] = -5.5;
  meta.continuity_frame.angular_velocity[1] = 0.125;
  meta.has_body = true;
  meta.body.state.velocity = Eigen::Vector3d(0.1, 0.2, -5.3);
  meta.body.state.attitude = Eigen::Quaterniond(std::cos(0.1), 0, std::sin(0.1), 0);
  meta.body.angular_velocity_before = Eigen::Vector3d(0, -1.0 / 3.0, 0);
  meta.body.dt_before = 1e-6;
  meta.body.steps = 77;
  for (int n = 0; n < 36; ++n) meta.body.response.data()[n] = n + 1.0 / 3.0;
  FlowFields extra(grid), extra_back(grid);
  fill_random(extra.pressure, 99);
  meta.extra_cells = {{"response_potential_2", extra.pressure, "-"}};
  meta.extra_faces = {{"outlet_pressure_held", extra.velocity, "Pa"}};
  for (int d = 0; d < 3; ++d) fill_random(extra.velocity[d], 100 + d);
  meta.history_columns = {{"t", "s"}, {"z", "m"}};
  meta.history_rows = {0, 1, 0.5, 1.0 / 3.0};
  meta.snapshots = {{"fields/snap_000000.h5", 0, 0, Pose()}, {"fields/snap_000012.h5", 0.25, 12, meta.pose}};
  const fs::path dir = fresh_dir("checkpoint");
  const std::string path = (dir / "checkpoint.h5").string();
  write_checkpoint(path, grid, a, meta);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const CheckpointMeta back = read_checkpoint(path, grid, b, {{"response_potential_2", extra_back.pressure, "-"}},
                                              {{"outlet_pressure_held", extra_back.velocity, "Pa"}});
  EXPECT_EQ(back.time, meta.time);
  EXPECT_EQ(back.step, meta.step);
  EXPECT_EQ(back.dt, meta.dt);
  for (int q = 0; q < 4; ++q) EXPECT_EQ(back.pose.quaternion[q], meta.pose.quaternion[q]);
  EXPECT_EQ(back.loop.dt_previous, meta.loop.dt_previous);
  EXPECT_EQ(back.loop.next_snapshot, meta.loop.next_snapshot);
  EXPECT_EQ(back.loop.next_checkpoint, meta.loop.next_checkpoint);
  EXPECT_EQ(back.loop.guard.unconverged_pressure, 2);
  EXPECT_EQ(back.loop.guard.at_dt_min, 3);
  EXPECT_EQ(back.loop.guard.last_acceleration, 123.456);
  EXPECT_EQ(back.contact_time, meta.contact_time);
  EXPECT_EQ(back.case_text, meta.case_text);
  EXPECT_EQ(back.continuity_frame.velocity[2], -5.5);
  EXPECT_EQ(back.continuity_frame.angular_velocity[1], 0.125);
  ASSERT_TRUE(back.has_body);
  EXPECT_EQ(back.body.state.velocity, meta.body.state.velocity);
  EXPECT_EQ(back.body.state.attitude.coeffs(), meta.body.state.attitude.coeffs());
  EXPECT_EQ(back.body.angular_velocity_before, meta.body.angular_velocity_before);
  EXPECT_EQ(back.body.dt_before, meta.body.dt_before);
  EXPECT_EQ(back.body.steps, 77);
  EXPECT_EQ(back.body.response, meta.body.response);
  EXPECT_TRUE(bitwise_equal(extra.pressure, extra_back.pressure));
  for (int d = 0; d < 3; ++d) EXPECT_TRUE(bitwise_equal(extra.velocity[d], extra_back.velocity[d]));
  ASSERT_EQ(back.history_columns.size(), 2u);
  EXPECT_EQ(back.history_columns[1].name, "z");
  EXPECT_EQ(back.history_columns[1].unit, "m");
  EXPECT_EQ(back.history_rows, meta.history_rows);
  ASSERT_EQ(back.snapshots.size(), 2u);
  EXPECT_EQ(back.snapshots[1].file, "fields/snap_000012.h5");
  EXPECT_EQ(back.snapshots[1].step, 12);
  EXPECT_EQ(back.snapshots[1].time, 0.25);
  EXPECT_EQ(back.snapshots[1].pose.quaternion[2], meta.pose.quaternion[2]);
  auto ca = a.cell_fields(), cb = b.cell_fields();
  for (size_t n = 0; n < ca.size(); ++n) EXPECT_TRUE(bitwise_equal(ca[n].view, cb[n].view)) << ca[n].name;
  auto fa = a.face_fields(), fb = b.face_fields();
  for (size_t n = 0; n < fa.size(); ++n)
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(bitwise_equal(fa[n].view[d], fb[n].view[d])) << fa[n].name << d;
  fs::remove_all(dir);
}

TEST(Output, CheckpointOfAnotherGridIsRejected) {
  Grid grid = test_grid();
  FlowFields a(grid);
  const fs::path dir = fresh_dir("checkpoint_grid");
  const std::string path = (dir / "c.h5").string();
  write_checkpoint(path, grid, a, {});
  AxisSpec x, y, z;
  x.lo = 0, x.hi = 1, x.cells = 4;
  y = x;
  z = x;
  Grid other(x, y, z);
  FlowFields b(other);
  EXPECT_THROW(read_checkpoint(path, other, b), std::runtime_error);
  EXPECT_THROW(read_checkpoint((dir / "missing.h5").string(), grid, a), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Output, SnapshotsAndXdmfAreValidAndReadable) {
  Grid grid = test_grid();
  FlowFields f(grid);
  fill_random(f.alpha, 1);
  fill_random(f.velocity.x, 2);
  const fs::path dir = fresh_dir("snapshot");
  SnapshotWriter writer(dir.string(), true);
  Pose pose;
  writer.write(grid, f, 0.0, 0, pose);
  pose.position[2] = -0.01;
  pose.quaternion[0] = std::cos(0.1);
  pose.quaternion[2] = std::sin(0.1);
  const std::string snap = writer.write(grid, f, 0.01, 10, pose);
  ASSERT_TRUE(fs::exists(dir / "fields.xmf"));
  ASSERT_TRUE(fs::exists(dir / "fields_inertial.xmf"));
  for (auto& e : fs::recursive_directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp");

  // The stored alpha is the interior of the field, x fastest, as the XDMF Dimensions claim.
  h5::Handle file = h5::open_file_read(snap);
  std::vector<hsize_t> dims;
  auto alpha = h5::read_doubles(file, "cells/alpha", &dims);
  ASSERT_EQ(dims.size(), 3u);
  EXPECT_EQ(dims[0], hsize_t(grid.cells(2)));
  EXPECT_EQ(dims[2], hsize_t(grid.cells(0)));
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f.alpha);
  const int g = Grid::ghosts;
  EXPECT_EQ(alpha[1], host(g + 1, g, g));
  EXPECT_EQ(alpha[grid.cells(0)], host(g, g + 1, g));
  EXPECT_EQ(h5::read_attribute(file, "quaternion").at(2), std::sin(0.1));

  // Parse both XDMF files as XML and, where h5py is there, read every DataItem and compare its
  // shape with the declared Dimensions.
  const fs::path script = dir / "check.py";
  std::ofstream(script) << R"(import sys, os, xml.etree.ElementTree as ET
base = sys.argv[1]
try:
    import h5py
except ImportError:
    h5py = None
for name in ("fields.xmf", "fields_inertial.xmf"):
    root = ET.parse(os.path.join(base, name)).getroot()
    steps = root.findall("./Domain/Grid/Grid")
    assert len(steps) == 2, (name, len(steps))
    items = root.iter("DataItem")
    n = 0
    for item in items:
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        f, path = item.text.strip().split(":")
        n += 1
        if h5py is not None:
            with h5py.File(os.path.join(base, f), "r") as h:
                assert h[path].shape == dims, (name, path, h[path].shape, dims)
    assert n > 0
print("h5py" if h5py else "xml-only")
)";
  const std::string cmd = debian_python() + " " + script.string() + " " + dir.string() + " > " +
                          (dir / "check.out").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream out(dir / "check.out");
  std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << text;
  fs::remove_all(dir);
}

TEST(Output, HistoryIsFlushedAsCsvAndWrittenAsHdf5) {
  const fs::path dir = fresh_dir("history");
  History h(dir.string());
  auto row = [](double t, double az) {
    HistoryRow r;
    r.add("t", "s", t).add("az", "m/s2", az);
    return r;
  };
  h.append(row(0.0, 1.5));
  h.append(row(0.001, -2.25));
  // Flushed at once: readable while the run goes on (or after it crashed).
  std::ifstream csv(dir / "history.csv");
  std::string header, row1, row2;
  std::getline(csv, header);
  std::getline(csv, row1);
  std::getline(csv, row2);
  EXPECT_EQ(header, "t[s],az[m/s2]");
  EXPECT_EQ(row2, "0.001,-2.25");
  h.write_hdf5();
  h5::Handle file = h5::open_file_read((dir / "history.h5").string());
  auto az = h5::read_doubles(file, "history/az");
  ASSERT_EQ(az.size(), 2u);
  EXPECT_EQ(az[1], -2.25);
  h5::Handle set(H5Dopen2(file, "history/az", H5P_DEFAULT), H5Dclose, "az");
  EXPECT_EQ(h5::read_string_attribute(set, "unit"), "m/s2");
  fs::remove_all(dir);
}

TEST(Output, ARunLockKeepsASecondRunOut) {
  const fs::path dir = fresh_dir("lock");
  {
    RunLock first(dir.string());
    try {
      RunLock second(dir.string());
      ADD_FAILURE() << "a second lock on a locked run folder was granted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("another plunge run is writing in this folder"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(RunLock again(dir.string()));  // the first one's end released it
  fs::remove_all(dir);
}

TEST(Output, AnEarlierRunsFilesAreRemovedAndOnlyThose) {
  // plunge's own names go (a symbolic link among them is removed, not its target); other files stay.
  const fs::path dir = fresh_dir("earlier");
  fs::create_directories(dir / "fields");
  const fs::path target = dir.parent_path() / ("plunge_link_target_" + std::to_string(::getpid()));
  std::ofstream(target) << "keep me";
  for (const char* f : {"history.csv", "checkpoint.h5", "fields.xmf", "checkpoint.h5.tmp", "notes.txt"})
    std::ofstream(dir / f) << "x";
  for (const char* f : {"snap_000000.h5", "snap_000120.h5", "snap_000120.h5.tmp", "snap_final.h5"})
    std::ofstream(dir / "fields" / f) << "x";
  fs::create_symlink(target, dir / "history.h5");
  EXPECT_EQ(remove_earlier_output(dir.string()), 8);
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "fields" / "snap_final.h5"));
  EXPECT_FALSE(fs::exists(dir / "fields" / "snap_000120.h5"));
  EXPECT_FALSE(fs::is_symlink(dir / "history.h5"));
  std::ifstream kept(target);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(kept)), std::istreambuf_iterator<char>()), "keep me");
  // After a restart from step 60: what was written after it goes, what came before stays.
  for (const char* f : {"snap_000000.h5", "snap_000060.h5", "snap_000090.h5"}) std::ofstream(dir / "fields" / f) << "x";
  std::ofstream(dir / "checkpoint.h5.tmp") << "x";
  EXPECT_EQ(remove_output_after(dir.string(), 60), 2);
  EXPECT_TRUE(fs::exists(dir / "fields" / "snap_000060.h5"));
  EXPECT_FALSE(fs::exists(dir / "fields" / "snap_000090.h5"));
  fs::remove(target);
  fs::remove_all(dir);
}
