#include "floorcast/artifacts/ray_table.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "common.hpp"
#include "floorcast/core/atomic_file.hpp"

namespace floorcast::artifacts {

const char* to_string(RangeEncoding e) { return e == RangeEncoding::U16 ? "uint16" : "uint8"; }

RangeEncoding range_encoding_from_string(const std::string& s) {
  if (s == "uint16") return RangeEncoding::U16;
  if (s == "uint8") return RangeEncoding::U8;
  core::fail("range encoding '", s, "' is unknown: expected uint16 or uint8");
}

void RayTableMeta::validate() const {
  if (!std::isfinite(max_range_m) || max_range_m <= 0)
    core::fail("max range ", max_range_m, " m is invalid: expected a finite length > 0");
  if (!std::isfinite(range_scale_m) || range_scale_m <= 0)
    core::fail("range scale ", range_scale_m, " m is invalid: expected a finite length > 0");
  const double max_units = encoding == RangeEncoding::U16 ? 65535.0 : 255.0;
  if (max_range_m > range_scale_m * max_units * (1 + 1e-12))
    core::fail("max range ", max_range_m, " m does not fit ", to_string(encoding), " at ",
               range_scale_m, " m per unit (at most ", range_scale_m * max_units, " m)");
  if (geometry_source != "grid" && geometry_source != "polygons")
    core::fail("geometry source '", geometry_source, "' is unknown: expected grid or polygons");
  if (border != "wall" && border != "max-range")
    core::fail("border '", border, "' is unknown: expected wall or max-range");
  if (grid_sha256.size() != 64)
    core::fail("grid_sha256 '", grid_sha256, "' is not a SHA-256 hex digest");
}

// ---------------------------------------------------------------- writer

struct RayTableWriter::Impl {
  core::AtomicFile file;
  h5::File h5;
  h5::Handle dataset;
  int next_row = 0;
  explicit Impl(const std::filesystem::path& target) : file(target) {}
};

namespace {
hid_t mem_type(RangeEncoding e) {
  return e == RangeEncoding::U16 ? H5T_NATIVE_UINT16 : H5T_NATIVE_UINT8;
}
}  // namespace

RayTableWriter::RayTableWriter(std::filesystem::path target, RayTableMeta meta,
                               const std::vector<std::uint8_t>& cast_mask)
    : meta_(std::move(meta)) {
  meta_.validate();
  if (cast_mask.size() != meta_.geometry.cell_count())
    core::fail(target.string(), ": cast mask has ", cast_mask.size(), " cells, grid has ",
               meta_.geometry.cell_count());
  impl_ = std::make_unique<Impl>(target);
  auto& f = impl_->h5;
  // Page alignment lets the reader map /ranges directly (H5Pset_alignment).
  f = h5::File::create(impl_->file.temp_path(), target.string(), kRaysAlignment);
  detail::write_header(f, kRaysFormat, kRaysFormatVersion, meta_.generator);
  detail::write_geometry(f, meta_.geometry);
  f.set_int("angle_count", meta_.angles.count());
  f.set_double("angle0_rad", meta_.angles.angle0_rad());
  f.set_double("max_range_m", meta_.max_range_m);
  f.set_string("range_dtype", to_string(meta_.encoding));
  f.set_double("range_scale_m", meta_.range_scale_m);
  f.set_string("grid_sha256", meta_.grid_sha256);
  f.set_string("geometry_source", meta_.geometry_source);
  f.set_string("border", meta_.border);
  f.set_int("module", meta_.module);
  std::size_t cast = 0;
  for (std::uint8_t m : cast_mask) cast += m != 0;
  f.set_int("cast_cells", std::int64_t(cast));
  const auto& g = meta_.geometry;
  f.write_dataset("/cast_mask", H5T_NATIVE_UINT8, {hsize_t(g.rows()), hsize_t(g.cols())},
                  cast_mask.data());

  const hsize_t dims[3] = {hsize_t(g.rows()), hsize_t(g.cols()), hsize_t(meta_.angles.count())};
  h5::Handle space(H5Screate_simple(3, dims, nullptr), H5Sclose);
  h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS);
  // Allocate now so the offset is fixed, and skip the fill pass: every row gets written.
  H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  impl_->dataset = h5::Handle(H5Dcreate2(f.id(), "/ranges", mem_type(meta_.encoding), space.get(),
                                         H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                              H5Dclose);
  if (impl_->dataset.get() < 0) core::fail(target.string(), ": cannot create /ranges (disk full?)");
}

RayTableWriter::~RayTableWriter() = default;

void RayTableWriter::write_rows(int row0, int row_count, const void* values) {
  if (!impl_) core::fail("ray table writer: already committed");
  if (row0 != impl_->next_row || row_count < 0 || row0 + row_count > meta_.geometry.rows())
    core::fail(impl_->h5.name(), ": rows ", row0, "..", row0 + row_count,
               " written out of order (next is ", impl_->next_row, " of ", meta_.geometry.rows(),
               ")");
  if (row_count == 0) return;
  const hsize_t start[3] = {hsize_t(row0), 0, 0};
  const hsize_t count[3] = {hsize_t(row_count), hsize_t(meta_.geometry.cols()),
                            hsize_t(meta_.angles.count())};
  h5::Handle fspace(H5Dget_space(impl_->dataset.get()), H5Sclose);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  h5::Handle mspace(H5Screate_simple(3, count, nullptr), H5Sclose);
  if (H5Dwrite(impl_->dataset.get(), mem_type(meta_.encoding), mspace.get(), fspace.get(),
               H5P_DEFAULT, values) < 0)
    core::fail(impl_->h5.name(), ": writing rows ", row0, "..", row0 + row_count,
               " failed (disk full?)");
  impl_->next_row += row_count;
}

void RayTableWriter::commit() {
  if (!impl_) core::fail("ray table writer: already committed");
  if (impl_->next_row != meta_.geometry.rows())
    core::fail(impl_->h5.name(), ": only ", impl_->next_row, " of ", meta_.geometry.rows(),
               " rows were written");
  impl_->dataset.reset();
  impl_->h5.close();
  impl_->file.commit();
  impl_.reset();
}

// ---------------------------------------------------------------- reader

RayTable::RayTable(RayTable&& o) noexcept { *this = std::move(o); }

RayTable& RayTable::operator=(RayTable&& o) noexcept {
  if (this != &o) {
    unmap();
    path_ = std::move(o.path_);
    meta_ = std::move(o.meta_);
    // The view's pointers stay valid: the mapping moves as is, and a moved vector keeps its
    // buffer.
    cast_mask_ = std::move(o.cast_mask_);
    map_ = o.map_;
    map_len_ = o.map_len_;
    view_ = o.view_;
    o.map_ = nullptr;
    o.map_len_ = 0;
    o.view_.reset();
  }
  return *this;
}

RayTable::~RayTable() { unmap(); }

void RayTable::unmap() {
  if (map_) ::munmap(map_, map_len_);
  map_ = nullptr;
}

namespace {
std::string short_hash(const std::string& h) { return h.substr(0, 12); }
}  // namespace

RayTable RayTable::open(const std::filesystem::path& path, const RayTableExpectation& expect) {
  RayTable t;
  t.path_ = path;
  haddr_t offset = HADDR_UNDEF;
  {
    auto f = h5::File::open_read(path);
    detail::check_header(f, kRaysFormat, kRaysFormatVersion, "raycast-gen");
    RayTableMeta m;
    m.geometry = detail::read_geometry(f);
    const auto angle_count = f.get_int("angle_count");
    if (angle_count < 1 || angle_count > core::AngleBins::kMaxCount)
      core::fail(f.name(), ": attribute angle_count = ", angle_count, " is out of range 1..",
                 core::AngleBins::kMaxCount);
    m.angles = core::AngleBins(int(angle_count), f.get_double("angle0_rad"));
    m.max_range_m = f.get_double("max_range_m");
    m.encoding = [&] {
      try {
        return range_encoding_from_string(f.get_string("range_dtype"));
      } catch (const core::Error& e) {
        core::fail(f.name(), ": ", e.what());
      }
    }();
    m.range_scale_m = f.get_double("range_scale_m");
    m.grid_sha256 = f.get_string("grid_sha256");
    m.geometry_source = f.get_string("geometry_source");
    m.border = f.get_string("border");
    m.generator = f.get_string("generator");
    m.module = int(f.get_int("module"));
    try {
      m.validate();
    } catch (const core::Error& e) {
      core::fail(f.name(), ": ", e.what());
    }

    const auto mask_shape = f.dataset_shape("/cast_mask", H5T_INTEGER, 1, 2);
    if (mask_shape[0] != hsize_t(m.geometry.rows()) || mask_shape[1] != hsize_t(m.geometry.cols()))
      core::fail(f.name(), ": /cast_mask is ", mask_shape[0], " x ", mask_shape[1], ", expected ",
                 m.geometry.rows(), " x ", m.geometry.cols());
    const auto shape = f.dataset_shape("/ranges", H5T_INTEGER, m.bytes_per_range(), 3);
    if (shape[0] != hsize_t(m.geometry.rows()) || shape[1] != hsize_t(m.geometry.cols()) ||
        shape[2] != hsize_t(m.angles.count()))
      core::fail(f.name(), ": /ranges is ", shape[0], " x ", shape[1], " x ", shape[2],
                 ", expected ", m.geometry.rows(), " x ", m.geometry.cols(), " x ",
                 m.angles.count());

    h5::Handle ds(H5Dopen2(f.id(), "/ranges", H5P_DEFAULT), H5Dclose);
    h5::Handle type(H5Dget_type(ds.get()), H5Tclose);
    const hid_t native = m.encoding == RangeEncoding::U16 ? H5T_NATIVE_UINT16 : H5T_NATIVE_UINT8;
    if (H5Tequal(type.get(), native) <= 0)
      core::fail(f.name(), ": /ranges is not stored as native ", to_string(m.encoding),
                 " (byte order or sign differ): it cannot be mapped");
    h5::Handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
    if (H5Pget_layout(dcpl.get()) != H5D_CONTIGUOUS || H5Pget_nfilters(dcpl.get()) != 0)
      core::fail(
          f.name(),
          ": /ranges is chunked or filtered: it cannot be mapped (rebuild with raycast-gen)");
    offset = H5Dget_offset(ds.get());
    if (offset == HADDR_UNDEF)
      core::fail(f.name(), ": /ranges has no storage allocated (incomplete file)");

    t.cast_mask_.resize(m.geometry.cell_count());
    f.read_dataset("/cast_mask", H5T_NATIVE_UINT8, t.cast_mask_.data());
    t.meta_ = std::move(m);
  }
  const RayTableMeta& m = t.meta_;

  if (expect.grid_sha256 && *expect.grid_sha256 != m.grid_sha256)
    throw core::StaleArtifactError(
        core::str_cat(path.string(), ": was cast from grid ", short_hash(m.grid_sha256),
                      "…, but the grid is now ", short_hash(*expect.grid_sha256),
                      "…: rebuild it with raycast-gen"));
  if (expect.geometry && !(*expect.geometry == m.geometry))
    throw core::StaleArtifactError(
        core::str_cat(path.string(), ": its grid geometry (", m.geometry.rows(), " x ",
                      m.geometry.cols(), " at ", m.geometry.resolution_m(),
                      " m) differs from the expected one: rebuild it with raycast-gen"));
  if (expect.angle_count && *expect.angle_count != m.angles.count())
    throw core::StaleArtifactError(core::str_cat(
        path.string(), ": has ", m.angles.count(), " angles, expected ", *expect.angle_count,
        ": rebuild it with raycast-gen --angles ", *expect.angle_count));

  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) core::fail(path.string(), ": cannot open: ", std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    core::fail(path.string(), ": cannot stat");
  }
  const std::size_t bytes = m.table_bytes();
  if (std::uint64_t(offset) + bytes > std::uint64_t(st.st_size)) {
    ::close(fd);
    core::fail(path.string(), ": truncated: /ranges needs ", bytes, " bytes at offset ", offset,
               " but the file has ", st.st_size);
  }
  const std::size_t page = std::size_t(::sysconf(_SC_PAGESIZE));
  const std::size_t map_off = std::size_t(offset) / page * page;
  const std::size_t skew = std::size_t(offset) - map_off;
  t.map_len_ = bytes + skew;
  t.map_ = ::mmap(nullptr, t.map_len_, PROT_READ, MAP_SHARED, fd, off_t(map_off));
  ::close(fd);
  if (t.map_ == MAP_FAILED) {
    t.map_ = nullptr;
    core::fail(path.string(), ": mmap failed: ", std::strerror(errno));
  }
  const auto* base = static_cast<const std::uint8_t*>(t.map_) + skew;
  if (m.encoding == RangeEncoding::U16)
    t.view_.emplace(m.geometry, m.angles, m.range_scale_m, m.max_range_m,
                    reinterpret_cast<const std::uint16_t*>(base), t.cast_mask_.data());
  else
    t.view_.emplace(m.geometry, m.angles, m.range_scale_m, m.max_range_m, base,
                    t.cast_mask_.data());
  return t;
}

}  // namespace floorcast::artifacts
