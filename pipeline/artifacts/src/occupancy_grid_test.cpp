#include "floorcast/artifacts/occupancy_grid.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::artifacts {
namespace {

OccupancyGrid sample_grid() {
  OccupancyGrid g(core::GridGeometry(3, 4, 0.05, {1.0, -2.0}), Cell::Free);
  g.set({0, 0}, Cell::Occupied);
  g.set({2, 3}, Cell::Unknown);
  return g;
}

TEST(GridFile, RoundTrip) {
  testing::TempDir dir;
  const OccupancyGrid g = sample_grid();
  write_grid_file(dir / "grid.h5", g, {"plan.png", std::string(64, 'a'), "test 1", 3});
  const GridFile back = read_grid_file(dir / "grid.h5");
  EXPECT_EQ(back.grid, g);
  EXPECT_EQ(back.provenance.source, "plan.png");
  EXPECT_EQ(back.provenance.module, 3);
  EXPECT_EQ(back.grid_sha256, g.content_sha256());
  EXPECT_EQ(testing::count_files(dir.path()), 1);  // no temporary left
  const std::string info = describe_artifact(dir / "grid.h5");
  EXPECT_NE(info.find("3 rows x 4 cols"), std::string::npos) << info;
}

TEST(GridFile, HashCoversGeometryAndCells) {
  const OccupancyGrid a = sample_grid();
  OccupancyGrid b = a;
  b.set({1, 1}, Cell::Occupied);
  EXPECT_NE(a.content_sha256(), b.content_sha256());
  const OccupancyGrid c(core::GridGeometry(3, 4, 0.05, {1.0, -2.05}), a.cells());
  EXPECT_NE(a.content_sha256(), c.content_sha256());
}

TEST(GridFile, RejectsBadCellValues) {
  EXPECT_THROW(OccupancyGrid(core::GridGeometry(1, 2, 1.0), std::vector<std::uint8_t>{0, 7}),
               core::Error);
  EXPECT_THROW(OccupancyGrid(core::GridGeometry(1, 2, 1.0), std::vector<std::uint8_t>{0}),
               core::Error);
}

TEST(GridFile, TruncatedFileIsAClearError) {
  testing::TempDir dir;
  write_grid_file(dir / "grid.h5", sample_grid(), {});
  const auto size = std::filesystem::file_size(dir / "grid.h5");
  std::filesystem::resize_file(dir / "grid.h5", size / 2);
  try {
    read_grid_file(dir / "grid.h5");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid.h5"), std::string::npos) << e.what();
  }
  testing::write_text(dir / "garbage.h5", "not hdf5 at all");
  EXPECT_THROW(read_grid_file(dir / "garbage.h5"), core::Error);
  EXPECT_THROW(read_grid_file(dir / "missing.h5"), core::Error);
}

// Writes a file by hand with the raw HDF5 API, to forge what the writer never produces.
struct Forge {
  hid_t f;
  explicit Forge(const std::filesystem::path& p) {
    f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  }
  ~Forge() { H5Fclose(f); }
  void str(const char* name, const std::string& v) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, v.size());
    hid_t s = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(f, name, t, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, v.data());
    H5Aclose(a);
    H5Sclose(s);
    H5Tclose(t);
  }
  void num(const char* name, hid_t type, const void* v, hsize_t n = 0) {
    hid_t s = n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(f, name, type, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, v);
    H5Aclose(a);
    H5Sclose(s);
  }
  void i64(const char* name, std::int64_t v) { num(name, H5T_NATIVE_INT64, &v); }
  void f64(const char* name, double v) { num(name, H5T_NATIVE_DOUBLE, &v); }
  void dataset(const char* name, hid_t type, std::vector<hsize_t> dims, const void* data) {
    hid_t s = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    hid_t d = H5Dcreate2(f, name, type, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (data) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(s);
  }
};

void forge_grid(const std::filesystem::path& p, std::int64_t rows, std::int64_t cols, double res,
                hid_t dtype, std::vector<hsize_t> dims, bool with_resolution = true) {
  Forge g(p);
  g.str("format", "floorcast.grid");
  g.i64("format_version", 1);
  g.str("generator", "forge");
  g.i64("rows", rows);
  g.i64("cols", cols);
  if (with_resolution) g.f64("resolution_m", res);
  const double origin[2] = {0, 0};
  g.num("origin_m", H5T_NATIVE_DOUBLE, origin, 2);
  g.str("source", "x");
  g.str("source_sha256", "x");
  g.i64("module", 0);
  g.str("grid_sha256", "x");
  std::vector<std::uint8_t> zeros(4096, 0);
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  g.dataset("/occupancy", dtype, dims, n <= 1024 ? zeros.data() : nullptr);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(GridFile, RefusesForgedFilesWithClearMessages) {
  testing::TempDir dir;
  const auto p = dir / "forged.h5";
  forge_grid(p, 2, 2, 0.05, H5T_NATIVE_UINT16, {2, 2});
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("wrong type"), std::string::npos);
  forge_grid(p, 2, 3, 0.05, H5T_NATIVE_UINT8, {2, 2});
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("attributes say"), std::string::npos);
  forge_grid(p, 2, 2, std::nan(""), H5T_NATIVE_UINT8, {2, 2});
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("resolution_m"), std::string::npos);
  forge_grid(p, 2, 2, 0.05, H5T_NATIVE_UINT8, {2, 2}, false);
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("missing attribute 'resolution_m'"),
            std::string::npos);
  // Absurd dimensions: refused from the attributes, before anything is allocated.
  forge_grid(p, 100'000'000, 100'000'000, 0.05, H5T_NATIVE_UINT8, {2, 2});
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("out of range"), std::string::npos);
  // A dataset that declares more bytes than the file holds (no storage allocated).
  forge_grid(p, 60000, 60000, 0.05, H5T_NATIVE_UINT8, {60000, 60000});
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("more than the whole file"),
            std::string::npos);
  // Valid structure, tampered contents: the recorded hash does not match.
  forge_grid(p, 2, 2, 0.05, H5T_NATIVE_UINT8, {2, 2});
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("grid_sha256"), std::string::npos);
}

TEST(GridFile, OtherFormatsAndVersionsAreNamed) {
  testing::TempDir dir;
  const auto p = dir / "x.h5";
  {
    Forge g(p);
    g.str("format", "floorcast.rays");
    g.i64("format_version", 1);
  }
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("expected 'floorcast.grid'"),
            std::string::npos);
  {
    Forge g(p);
    g.str("format", "floorcast.grid");
    g.i64("format_version", 99);
  }
  EXPECT_THROW(read_grid_file(p), core::StaleArtifactError);
  EXPECT_NE(error_of([&] { read_grid_file(p); }).find("rebuild"), std::string::npos);
}

}  // namespace
}  // namespace floorcast::artifacts
