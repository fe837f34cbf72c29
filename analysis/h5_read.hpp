// The analysis library's two HDF5 helpers (it links HDF5 but not the solver, whose h5 layer
// lives in solver/hdf5_file.hpp): a handle that closes itself, so that an exception midway
// leaks nothing, and a scope that keeps HDF5's own error-stack print quiet while a file is read
// (the readers' exceptions say what went wrong, naming the file).
#pragma once

#include <hdf5.h>

namespace plunge::analysis {

struct H5Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5Handle() {
    if (id >= 0) close(id);
  }
};

class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace plunge::analysis
