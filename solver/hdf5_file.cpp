#include "solver/hdf5_file.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace plunge::solver::h5 {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("HDF5: " + what); }
}  // namespace

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id_ < 0) fail(what);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

Handle create_file(const std::string& path) {
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "cannot create " + path);
}

Handle open_file_read(const std::string& path) {
  // Silence HDF5's own error stack print: the exception says what went wrong.
  H5E_auto2_t old_func;
  void* old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  return Handle(id, H5Fclose, "cannot open " + path + " (missing or not an HDF5 file)");
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "cannot create group " + name);
}

void write_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "cannot create dataset " + name);
  if (H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot write " + name);
}

bool exists(hid_t parent, const std::string& path) {
  // Check each component so that a missing parent group is not an error.
  size_t pos = 0;
  while (true) {
    const size_t next = path.find('/', pos);
    const std::string part = path.substr(0, next);
    if (!part.empty() && H5Lexists(parent, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

std::vector<double> read_doubles(hid_t parent, const std::string& name, std::vector<hsize_t>* dims) {
  if (!exists(parent, name)) fail("dataset " + name + " is missing");
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset " + name);
  Handle space(H5Dget_space(set), H5Sclose, "dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> shape(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, shape.data(), nullptr);
  size_t count = 1;
  for (hsize_t s : shape) count *= s;
  std::vector<double> data(count);
  if (count > 0 && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail("cannot read " + name);
  if (dims) *dims = shape;
  return data;
}

void write_attribute(hid_t object, const std::string& name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "attribute space");
  Handle attr(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "cannot create attribute " + name);
  if (H5Awrite(attr, H5T_NATIVE_DOUBLE, values.data()) < 0) fail("cannot write attribute " + name);
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "attribute space");
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "cannot create attribute " + name);
  if (H5Awrite(attr, type, value.c_str()) < 0) fail("cannot write attribute " + name);
}

std::vector<double> read_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) fail("attribute " + name + " is missing");
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute " + name);
  Handle space(H5Aget_space(attr), H5Sclose, "attribute space");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(n > 0 ? n : 0);
  if (n > 0 && H5Aread(attr, H5T_NATIVE_DOUBLE, v.data()) < 0) fail("cannot read attribute " + name);
  return v;
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) fail("attribute " + name + " is missing");
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute " + name);
  Handle type(H5Aget_type(attr), H5Tclose, "attribute type");
  const size_t size = H5Tget_size(type);
  std::string s(size, '\0');
  if (H5Aread(attr, type, s.data()) < 0) fail("cannot read attribute " + name);
  return std::string(s.c_str());
}

void sync_file(const std::string& path) {
  // fsync through a fresh descriptor: it flushes the file's pages whoever wrote them.
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " to sync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error("cannot sync " + path + " to disk");
}

void rename_into_place(const std::string& tmp, const std::string& path) {
  // The data reaches the disk before the name does, and the new name before the caller goes
  // on: after a crash the path holds the old file or the new one, whole.
  sync_file(tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename " + tmp + " to " + path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  sync_file(dir.empty() ? std::string(".") : dir.string());
}

void write_text(hid_t parent, const std::string& name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(type, text.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
             "cannot create dataset " + name);
  if (H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()) < 0) fail("cannot write " + name);
}

std::string read_text(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) fail("dataset " + name + " is missing");
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset " + name);
  Handle type(H5Dget_type(set), H5Tclose, "dataset type");
  if (H5Tget_class(type) != H5T_STRING) fail("dataset " + name + " is not text");
  std::string s(H5Tget_size(type), '\0');
  if (H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) fail("cannot read " + name);
  return std::string(s.c_str());
}

}  // namespace plunge::solver::h5
