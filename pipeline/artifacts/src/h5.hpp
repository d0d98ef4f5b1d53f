#pragma once
// A thin RAII layer over the HDF5 C API, private to floorcast::artifacts. Every failure throws
// floorcast::core::Error naming the file and the object; HDF5's own error stack printing is turned
// off.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace floorcast::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  // Gives the id up without closing it.
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// An open HDF5 file and the name used in messages.
class File {
 public:
  // Creates (truncating) a file; alignment > 0 aligns objects of >= alignment bytes to it.
  // track_times false: no creation/modification times in the file's object headers, so that
  // the same content is the same bytes (the ray table: a one-process and an MPI build compare
  // by SHA-256).
  static File create(const std::filesystem::path& path, const std::string& display_name,
                     std::size_t alignment = 0, bool track_times = true);
  static File open_read(const std::filesystem::path& path);
  hid_t id() const { return file_.get(); }
  const std::string& name() const { return name_; }
  void close();

  // --- attributes on the root group ---
  bool has_attr(const std::string& attr) const;
  void set_string(const std::string& attr, const std::string& value);
  void set_int(const std::string& attr, std::int64_t value);
  void set_double(const std::string& attr, double value);
  void set_doubles(const std::string& attr, const std::vector<double>& values);
  std::string get_string(const std::string& attr) const;
  std::int64_t get_int(const std::string& attr) const;
  double get_double(const std::string& attr) const;  // finite, or throws
  std::vector<double> get_doubles(const std::string& attr, std::size_t expected_count) const;

  // --- datasets ---
  // Writes a whole contiguous dataset of the given native type and shape.
  void write_dataset(const std::string& path, hid_t mem_type, const std::vector<hsize_t>& shape,
                     const void* data);
  // Checks the dataset exists, has the expected class/size of element and rank; returns its
  // shape. Throws naming file and dataset otherwise.
  std::vector<hsize_t> dataset_shape(const std::string& path, H5T_class_t cls,
                                     std::size_t element_size, int rank) const;
  // Reads a whole dataset into `out` (caller sized it from dataset_shape, after its own checks).
  void read_dataset(const std::string& path, hid_t mem_type, void* out) const;
  // Opens a dataset after refusing what would take its data from elsewhere or inflate it: a
  // link level that is not a hard link (external or soft), a virtual dataset, external storage,
  // any filter (compression). Errors name the file and the object.
  Handle open_dataset(const std::string& path) const;
  // The same, for a chunked dataset whose one filter must be `filter_id` (the compact ray table's
  // zstd): any other filter, or more than one, is refused. Its shape is the caller's to bound.
  Handle open_filtered_dataset(const std::string& path, int filter_id) const;
  void create_group(const std::string& path);
  bool exists(const std::string& path) const;

 private:
  void check_hard_links(const std::string& path) const;
  Handle file_;
  std::string name_;
  bool track_times_ = true;
};

// Silences HDF5's automatic error printing for the calling thread (errors are reported through
// floorcast::core::Error instead). Idempotent and cheap: call it before any HDF5 call on a thread.
void quiet();
// Registers floorcast's zstd filter (HDF5 filter id 32015, the HDF Group's registered id, the
// frame format of the zstd plugin) with HDF5 in this process, once: the compact ray table's
// writer declares it and H5Dread can decode its chunks (the runtime reads them directly).
void register_zstd_filter();
// The reason of the last failure on this thread's HDF5 error stack, e.g. "No space left on
// device", for one-line messages.
std::string last_error();

}  // namespace floorcast::h5
