#include "h5.hpp"

#include <zstd.h>

#include <cmath>

#include "floorcast/core/error.hpp"

namespace floorcast::h5 {

void quiet() {
  // No library shutdown at exit: HDF5 1.10's crashed (SIGSEGV in H5F__close_cb) on a file whose
  // close had failed for lack of space, turning a clean "no space" exit 1 into 139. Every file
  // floorcast opens is closed by its owner (h5::File); the OS reclaims the rest. Only effective
  // before the first HDF5 call of the process, which this is for the tools.
  static const bool no_atexit = [] {
    H5dont_atexit();
    return true;
  }();
  (void)no_atexit;
  // Per thread: a thread-safe HDF5 (Debian's) keeps one error stack, and one automatic printer,
  // per thread, so a writer thread silenced nothing when only the main thread had (the 42 lines
  // of diagnostics before a disk-full message, issue 16).
  static thread_local const bool once = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

namespace {
// The operating system's reason in HDF5's error stack, if a frame carries one (the sec2 driver
// records "..., errno = 28, error message = 'No space left on device', ..."); else the
// innermost frame's description.
herr_t find_reason(unsigned n, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (e->desc == nullptr) return 0;
  const std::string desc = e->desc;
  const std::string key = "error message = '";
  const auto at = desc.find(key);
  if (at != std::string::npos) {
    const auto end = desc.find('\'', at + key.size());
    *out = desc.substr(at + key.size(), end == std::string::npos ? end : end - at - key.size());
    return 1;  // stop: the system's reason is the one to show
  }
  if (n == 0) *out = desc;
  return 0;
}
}  // namespace

std::string last_error() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_reason, &reason);
  for (char& c : reason)
    if (c == '\n') c = ' ';
  return reason.empty() ? std::string("unknown HDF5 error") : reason;
}

File File::create(const std::filesystem::path& path, const std::string& display_name,
                  std::size_t alignment, bool track_times) {
  quiet();
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (!track_times) H5Pset_obj_track_times(fcpl.get(), 0);  // the root group's
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (alignment > 0) H5Pset_alignment(fapl.get(), alignment, alignment);
  // Closing the file closes whatever is still open in it: after a failed write (disk full) a
  // dataset whose close failed must not keep the file open until exit, where HDF5's library
  // shutdown crashed on it.
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  File f;
  f.name_ = display_name;
  f.track_times_ = track_times;
  f.file_ = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  if (f.file_.get() < 0)
    core::fail(display_name, ": cannot create HDF5 file ", path.string(), ": ", last_error());
  return f;
}

File File::open_read(const std::filesystem::path& path) {
  quiet();
  File f;
  f.name_ = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) core::fail(f.name_, ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    core::fail(f.name_, ": not an HDF5 file (truncated or foreign)");
  f.file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (f.file_.get() < 0) core::fail(f.name_, ": cannot open as HDF5 (truncated or corrupt)");
  return f;
}

void File::close() {
  quiet();
  if (file_.get() >= 0 && H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) {
    const std::string why = last_error();
    file_.reset();
    core::fail(name_, ": writing failed: ", why);
  }
  if (file_.get() >= 0 && H5Fclose(file_.release()) < 0)
    core::fail(name_, ": writing failed: ", last_error());
}

bool File::has_attr(const std::string& attr) const {
  return H5Aexists(file_.get(), attr.c_str()) > 0;
}

namespace {
void write_attr(hid_t loc, const std::string& file, const std::string& attr, hid_t type,
                hid_t space, const void* data) {
  if (H5Aexists(loc, attr.c_str()) > 0) H5Adelete(loc, attr.c_str());
  Handle a(H5Acreate2(loc, attr.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (a.get() < 0 || H5Awrite(a.get(), type, data) < 0)
    core::fail(file, ": cannot write attribute '", attr, "'");
}

Handle open_attr(hid_t loc, const std::string& file, const std::string& attr) {
  if (H5Aexists(loc, attr.c_str()) <= 0) core::fail(file, ": missing attribute '", attr, "'");
  Handle a(H5Aopen(loc, attr.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.get() < 0) core::fail(file, ": cannot open attribute '", attr, "'");
  return a;
}

hssize_t attr_points(hid_t a) {
  Handle space(H5Aget_space(a), H5Sclose);
  return H5Sget_simple_extent_npoints(space.get());
}
}  // namespace

void File::set_string(const std::string& attr, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  write_attr(file_.get(), name_, attr, type.get(), space.get(), padded.data());
}

void File::set_int(const std::string& attr, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(file_.get(), name_, attr, H5T_NATIVE_INT64, space.get(), &value);
}

void File::set_double(const std::string& attr, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(file_.get(), name_, attr, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void File::set_doubles(const std::string& attr, const std::vector<double>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  write_attr(file_.get(), name_, attr, H5T_NATIVE_DOUBLE, space.get(), values.data());
}

std::string File::get_string(const std::string& attr) const {
  Handle a = open_attr(file_.get(), name_, attr);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    core::fail(name_, ": attribute '", attr, "' is not a string");
  if (attr_points(a.get()) != 1) core::fail(name_, ": attribute '", attr, "' is not a scalar");
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(a.get(), mem.get(), &s) < 0 || !s)
      core::fail(name_, ": cannot read attribute '", attr, "'");
    std::string out(s);
    H5free_memory(s);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > (1u << 20))
    core::fail(name_, ": attribute '", attr, "' has an absurd size ", size);
  std::string out(size, '\0');
  if (H5Aread(a.get(), type.get(), out.data()) < 0)
    core::fail(name_, ": cannot read attribute '", attr, "'");
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

std::int64_t File::get_int(const std::string& attr) const {
  Handle a = open_attr(file_.get(), name_, attr);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER)
    core::fail(name_, ": attribute '", attr, "' is not an integer");
  if (attr_points(a.get()) != 1) core::fail(name_, ": attribute '", attr, "' is not a scalar");
  std::int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0)
    core::fail(name_, ": cannot read attribute '", attr, "'");
  return v;
}

double File::get_double(const std::string& attr) const {
  Handle a = open_attr(file_.get(), name_, attr);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT)
    core::fail(name_, ": attribute '", attr, "' is not a float");
  if (attr_points(a.get()) != 1) core::fail(name_, ": attribute '", attr, "' is not a scalar");
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    core::fail(name_, ": cannot read attribute '", attr, "'");
  if (!std::isfinite(v)) core::fail(name_, ": attribute '", attr, "' is not finite (", v, ")");
  return v;
}

std::vector<double> File::get_doubles(const std::string& attr, std::size_t expected_count) const {
  Handle a = open_attr(file_.get(), name_, attr);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT)
    core::fail(name_, ": attribute '", attr, "' is not a float array");
  const hssize_t n = attr_points(a.get());
  if (n != hssize_t(expected_count))
    core::fail(name_, ": attribute '", attr, "' has ", n, " values, expected ", expected_count);
  std::vector<double> v(expected_count);
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) < 0)
    core::fail(name_, ": cannot read attribute '", attr, "'");
  for (double x : v)
    if (!std::isfinite(x)) core::fail(name_, ": attribute '", attr, "' has a non-finite value");
  return v;
}

void File::write_dataset(const std::string& path, hid_t mem_type, const std::vector<hsize_t>& shape,
                         const void* data) {
  quiet();
  Handle space(H5Screate_simple(int(shape.size()), shape.data(), nullptr), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!track_times_) H5Pset_obj_track_times(dcpl.get(), 0);
  Handle ds(H5Dcreate2(file_.get(), path.c_str(), mem_type, space.get(), lcpl.get(), dcpl.get(),
                       H5P_DEFAULT),
            H5Dclose);
  if (ds.get() < 0) core::fail(name_, ": cannot create dataset ", path, ": ", last_error());
  std::size_t n = 1;
  for (hsize_t s : shape) n *= s;
  if (n > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    core::fail(name_, ": cannot write dataset ", path, ": ", last_error());
}

bool File::exists(const std::string& path) const {
  return H5Lexists(file_.get(), path.c_str(), H5P_DEFAULT) > 0 &&
         H5Oexists_by_name(file_.get(), path.c_str(), H5P_DEFAULT) > 0;
}

void File::create_group(const std::string& path) {
  Handle g(H5Gcreate2(file_.get(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) core::fail(name_, ": cannot create group ", path);
}

void File::check_hard_links(const std::string& path) const {
  // Every level of the path must be a hard link in this file: a soft link could alias another
  // object, an external link reads another file, outside every hash and manifest (issue 16).
  std::size_t pos = 0;
  for (;;) {
    pos = path.find('/', pos + 1);
    const std::string level = path.substr(0, pos);
    if (H5Lexists(file_.get(), level.c_str(), H5P_DEFAULT) <= 0)
      core::fail(name_, ": missing dataset ", path);
    H5L_info_t info{};
    if (H5Lget_info(file_.get(), level.c_str(), &info, H5P_DEFAULT) < 0)
      core::fail(name_, ": cannot inspect link ", level);
    if (info.type != H5L_TYPE_HARD)
      core::fail(name_, ": ", level, " is ",
                 info.type == H5L_TYPE_EXTERNAL ? "an external link (to another file)"
                 : info.type == H5L_TYPE_SOFT   ? "a soft link"
                                                : "a user-defined link",
                 ": floorcast artifacts hold their data themselves; refused");
    if (pos == std::string::npos) break;
  }
}

Handle File::open_dataset(const std::string& path) const {
  quiet();
  check_hard_links(path);
  Handle ds(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) core::fail(name_, ": ", path, " is not a dataset");
  Handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
  if (dcpl.get() < 0) core::fail(name_, ": cannot inspect dataset ", path);
  if (H5Pget_layout(dcpl.get()) == H5D_VIRTUAL)
    core::fail(name_, ": dataset ", path,
               " is a virtual dataset (its data lives in other files): refused");
  if (H5Pget_external_count(dcpl.get()) != 0)
    core::fail(name_, ": dataset ", path,
               " has external storage (its data lives in other files): refused");
  // floorcast writes no filter; a compressed dataset can inflate far beyond the file (a 4 KB
  // file declaring 2^32 cells), so it is refused before anything is sized from it.
  if (H5Pget_nfilters(dcpl.get()) != 0)
    core::fail(name_, ": dataset ", path,
               " is compressed or filtered: floorcast writes none (rebuild it)");
  return ds;
}

Handle File::open_filtered_dataset(const std::string& path, int filter_id) const {
  quiet();
  check_hard_links(path);
  Handle ds(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) core::fail(name_, ": ", path, " is not a dataset");
  Handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
  if (dcpl.get() < 0) core::fail(name_, ": cannot inspect dataset ", path);
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED)
    core::fail(name_, ": dataset ", path, " is not chunked (expected tiles)");
  if (H5Pget_external_count(dcpl.get()) != 0)
    core::fail(name_, ": dataset ", path,
               " has external storage (its data lives in other files): refused");
  const int n = H5Pget_nfilters(dcpl.get());
  unsigned flags = 0, config = 0;
  std::size_t cd_n = 0;
  char fname[64];
  if (n != 1 || H5Pget_filter2(dcpl.get(), 0, &flags, &cd_n, nullptr, sizeof fname, fname,
                               &config) != H5Z_filter_t(filter_id))
    core::fail(name_, ": dataset ", path, " has ", n, " filters, expected exactly filter ",
               filter_id);
  return ds;
}

std::vector<hsize_t> File::dataset_shape(const std::string& path, H5T_class_t cls,
                                         std::size_t element_size, int rank) const {
  Handle ds = open_dataset(path);
  Handle type(H5Dget_type(ds.get()), H5Tclose);
  if (H5Tget_class(type.get()) != cls || H5Tget_size(type.get()) != element_size)
    core::fail(name_, ": dataset ", path, " has the wrong type: expected ",
               cls == H5T_FLOAT ? "float" : "integer", " of ", element_size, " bytes");
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int r = H5Sget_simple_extent_ndims(space.get());
  if (r != rank) core::fail(name_, ": dataset ", path, " has rank ", r, ", expected ", rank);
  std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  // A hostile header can declare any extent; unfiltered data can't be larger than the file.
  // Refuse before anyone allocates for it.
  long double bytes = element_size;
  for (hsize_t s : shape) bytes *= static_cast<long double>(s);
  hsize_t file_size = 0;
  H5Fget_filesize(file_.get(), &file_size);
  if (bytes > static_cast<long double>(file_size))
    core::fail(name_, ": dataset ", path, " declares ", static_cast<double>(bytes),
               " bytes, more than the whole file (", file_size, " bytes): corrupt or truncated");
  return shape;
}

void File::read_dataset(const std::string& path, hid_t mem_type, void* out) const {
  Handle ds = open_dataset(path);
  if (H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    core::fail(name_, ": cannot read dataset ", path,
               " (truncated or corrupt file): ", last_error());
}

}  // namespace floorcast::h5

// ------------------------------------------------------------------ zstd filter
namespace floorcast::h5 {
namespace {
// HDF5's filter callback: forward compresses *buf in place of itself, reverse decompresses.
// Returns the new size, 0 on failure (HDF5's convention). A frame must declare its content size
// and at most 1 GiB: a chunk cannot inflate without bound.
std::size_t zstd_filter(unsigned flags, std::size_t cd_nelmts, const unsigned cd_values[],
                        std::size_t nbytes, std::size_t* buf_size, void** buf) {
  if (flags & H5Z_FLAG_REVERSE) {
    const unsigned long long n = ZSTD_getFrameContentSize(*buf, nbytes);
    if (n == ZSTD_CONTENTSIZE_ERROR || n == ZSTD_CONTENTSIZE_UNKNOWN || n > (1ull << 30)) return 0;
    void* out = H5allocate_memory(std::size_t(n), false);
    if (out == nullptr) return 0;
    const std::size_t got = ZSTD_decompress(out, std::size_t(n), *buf, nbytes);
    if (ZSTD_isError(got) || got != n) {
      H5free_memory(out);
      return 0;
    }
    H5free_memory(*buf);
    *buf = out;
    *buf_size = std::size_t(n);
    return got;
  }
  const int level = cd_nelmts > 0 ? int(cd_values[0]) : 3;
  const std::size_t bound = ZSTD_compressBound(nbytes);
  void* out = H5allocate_memory(bound, false);
  if (out == nullptr) return 0;
  const std::size_t got = ZSTD_compress(out, bound, *buf, nbytes, level);
  if (ZSTD_isError(got)) {
    H5free_memory(out);
    return 0;
  }
  H5free_memory(*buf);
  *buf = out;
  *buf_size = bound;
  return got;
}
}  // namespace

void register_zstd_filter() {
  static const herr_t rc = [] {
    static const H5Z_class2_t cls = {H5Z_CLASS_T_VERS, H5Z_filter_t(32015), 1, 1, "zstd", nullptr,
                                     nullptr,          zstd_filter};
    return H5Zregister(&cls);
  }();
  if (rc < 0) core::fail("cannot register the zstd filter with HDF5: ", last_error());
}
}  // namespace floorcast::h5
