// Small RAII layer over the HDF5 C API: plunge's snapshots, checkpoints and histories use it.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

namespace plunge::solver::h5 {

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close, const std::string& what);
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  void reset();

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

Handle create_file(const std::string& path);  // truncates
Handle open_file_read(const std::string& path);
Handle create_group(hid_t parent, const std::string& name);

void write_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* data);
// Reads a whole double dataset; dims receives its shape.
std::vector<double> read_doubles(hid_t parent, const std::string& name, std::vector<hsize_t>* dims = nullptr);
bool exists(hid_t parent, const std::string& path);

void write_attribute(hid_t object, const std::string& name, const std::vector<double>& values);
void write_attribute(hid_t object, const std::string& name, const std::string& value);
std::vector<double> read_attribute(hid_t object, const std::string& name);
std::string read_string_attribute(hid_t object, const std::string& name);

// Text as a scalar string dataset (no size limit, unlike an attribute's 64 KiB).
void write_text(hid_t parent, const std::string& name, const std::string& text);
std::string read_text(hid_t parent, const std::string& name);

// Writes through `write` into path + ".tmp", then renames it over path, so that a reader (or a
// crash) never sees a half-written file: the temporary is synced to disk before the rename and
// the folder after it. `before_rename` (optional) runs between the two: the restart tests kill
// the process there.
template <class F>
void write_atomically(const std::string& path, F&& write, void (*before_rename)() = nullptr);
void rename_into_place(const std::string& tmp, const std::string& path);
void sync_file(const std::string& path);  // fsync of a file or folder; throws naming it

template <class F>
void write_atomically(const std::string& path, F&& write, void (*before_rename)()) {
  const std::string tmp = path + ".tmp";
  {
    Handle file = create_file(tmp);
    write(file.get());
  }
  if (before_rename) before_rename();
  rename_into_place(tmp, path);
}

}  // namespace plunge::solver::h5
