#pragma once
// Shared by the artifact fuzz targets: a reader that returns or throws must have closed every
// HDF5 object it opened (a leaked handle keeps the file open, and HDF5 then hands the stale
// file to the next open of the same path).
#include <hdf5.h>

#include <cstdio>
#include <cstdlib>

namespace floorcast::fuzz {

inline void require_no_open_hdf5_objects(const char* after) {
  const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open != 0) {
    std::fprintf(stderr, "%zd HDF5 objects still open after %s\n", open, after);
    std::abort();
  }
}

}  // namespace floorcast::fuzz
