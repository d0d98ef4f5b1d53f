#pragma once
// Test-only: edits of a written artifact as a hostile or unlucky file would have them (a lying
// attribute, a rewritten dataset, a link to another file), through the HDF5 C API.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace floorcast::artifacts::forge {

class Open {
 public:
  explicit Open(const std::filesystem::path& p)
      : id_(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {}
  ~Open() { H5Fclose(id_); }
  Open(const Open&) = delete;
  Open& operator=(const Open&) = delete;
  hid_t id() const { return id_; }

 private:
  hid_t id_;
};

inline void set_attr(const std::filesystem::path& p, const char* name, hid_t type,
                     const void* value, hsize_t n = 0) {
  Open f(p);
  H5Adelete(f.id(), name);
  const hid_t space = n == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  const hid_t a = H5Acreate2(f.id(), name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value);
  H5Aclose(a);
  H5Sclose(space);
}
inline void set_int(const std::filesystem::path& p, const char* name, std::int64_t v) {
  set_attr(p, name, H5T_NATIVE_INT64, &v);
}
inline void set_double(const std::filesystem::path& p, const char* name, double v) {
  set_attr(p, name, H5T_NATIVE_DOUBLE, &v);
}
inline void set_doubles(const std::filesystem::path& p, const char* name,
                        const std::vector<double>& v) {
  set_attr(p, name, H5T_NATIVE_DOUBLE, v.data(), v.size());
}

// Overwrites a whole dataset's values in place (same shape).
template <class T>
void overwrite(const std::filesystem::path& p, const char* dataset, hid_t type,
               const std::vector<T>& values) {
  Open f(p);
  const hid_t d = H5Dopen2(f.id(), dataset, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(d);
}

template <class T>
std::vector<T> read(const std::filesystem::path& p, const char* dataset, hid_t type,
                    std::size_t n) {
  Open f(p);
  std::vector<T> v(n);
  const hid_t d = H5Dopen2(f.id(), dataset, H5P_DEFAULT);
  H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

// Replaces `dataset` by an external link to `target_object` in `target_file`.
inline void link_external(const std::filesystem::path& p, const char* dataset,
                          const std::filesystem::path& target_file, const char* target_object) {
  Open f(p);
  H5Ldelete(f.id(), dataset, H5P_DEFAULT);
  H5Lcreate_external(target_file.c_str(), target_object, f.id(), dataset, H5P_DEFAULT, H5P_DEFAULT);
}

inline void link_soft(const std::filesystem::path& p, const char* dataset, const char* target) {
  Open f(p);
  H5Ldelete(f.id(), dataset, H5P_DEFAULT);
  H5Lcreate_soft(target, f.id(), dataset, H5P_DEFAULT, H5P_DEFAULT);
}

// Replaces a 2-D uint8 dataset by one of the same shape built by `dcpl` (filters, external
// storage, a virtual mapping), filled with `values` when it can be written.
inline void replace_u8_2d(const std::filesystem::path& p, const char* dataset, hsize_t rows,
                          hsize_t cols, hid_t dcpl, const std::vector<std::uint8_t>* values) {
  Open f(p);
  H5Ldelete(f.id(), dataset, H5P_DEFAULT);
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t d =
      H5Dcreate2(f.id(), dataset, H5T_NATIVE_UINT8, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (values) H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, values->data());
  H5Dclose(d);
  H5Sclose(space);
}

}  // namespace floorcast::artifacts::forge
