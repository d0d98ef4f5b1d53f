#include "floorcast/bundle/bundle.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::bundle {
namespace {

class BundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* d : {"bin", "data", "floors/00"}) std::filesystem::create_directories(dir / d);
    add("bin/floorcast", "ELF pretend");
    add("data/building.yaml", "format_version: 1\n");
    add("BUNDLE.txt", "version 0.1.0\n");
    write_module(grid_a());
    write_manifest();
  }
  static artifacts::OccupancyGrid grid_a(artifacts::Cell fill = artifacts::Cell::Free) {
    return artifacts::OccupancyGrid(core::GridGeometry(20, 30, 0.05), fill);
  }
  // floors/00: grid.h5 and a table that claims to be cast from `cast_from`.
  void write_module(const artifacts::OccupancyGrid& cast_from) {
    artifacts::write_grid_file(dir / "floors/00/grid.h5", grid_a(), {"plan.png", "", "test", 0});
    artifacts::RayTableMeta m;
    m.geometry = cast_from.geometry();
    m.angles = core::AngleBins(36);
    m.grid_sha256 = cast_from.content_sha256();
    m.generator = "test";
    artifacts::RayTableWriter w(dir / "floors/00/rays.h5", m,
                                std::vector<std::uint8_t>(m.geometry.cell_count(), 1));
    std::vector<std::uint16_t> v(m.entry_count(), 1234);
    w.write_rows(0, m.geometry.rows(), v.data());
    w.commit();
    for (const char* f : {"floors/00/grid.h5", "floors/00/rays.h5"})
      if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  }
  void add(const std::string& rel, const std::string& content) {
    testing::write_text(dir / rel, content);
    files.push_back(rel);
  }
  void write_manifest(const std::string& extra = "") {
    std::string m;
    for (const auto& f : files) m += core::sha256_file(dir / f) + "  " + f + "\n";
    testing::write_text(dir / "MANIFEST.sha256", m + extra);
  }
  std::string error_of(Depth d = Depth::Full) {
    try {
      verify_bundle(dir.path(), d);
    } catch (const core::Error& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir dir;
  std::vector<std::string> files;
};

TEST_F(BundleTest, IntactBundleVerifies) {
  const Report r = verify_bundle(dir.path(), Depth::Full);
  EXPECT_EQ(r.files, 5u);
  EXPECT_GT(r.bytes, 20u * 30u * 36u * 2u);
  EXPECT_NO_THROW(verify_listed_file(dir.path(), read_manifest(dir.path()), "floors/00/rays.h5"));
}

TEST_F(BundleTest, TableCastFromAnotherGridIsRefused) {
  // Every file matches the manifest, but the table was cast from another grid.
  write_module(grid_a(artifacts::Cell::Unknown));
  write_manifest();
  EXPECT_EQ(error_of(Depth::Structure), "");
  EXPECT_NE(error_of().find("floors/00/rays.h5 does not belong to floors/00/grid.h5"),
            std::string::npos)
      << error_of();
  EXPECT_THROW(verify_table_against_grid(dir.path(), "floors/00/rays.h5", Depth::Structure),
               core::StaleArtifactError);
  std::filesystem::remove(dir / "floors/00/grid.h5");
  files.erase(std::find(files.begin(), files.end(), "floors/00/grid.h5"));
  write_manifest();
  EXPECT_NE(error_of().find("floors/00/grid.h5, the grid floors/00/rays.h5 was cast from, is not "
                            "in the bundle"),
            std::string::npos)
      << error_of();
}

TEST_F(BundleTest, CorruptTableBlockIsFoundByTheFullCheck) {
  // A bit flipped in the ranges, and the manifest rewritten to match (a bundle made from a
  // corrupt build): only the table's own checksums tell.
  std::string bytes = testing::read_text(dir / "floors/00/rays.h5");
  const std::size_t at = bytes.find(std::string("\xd2\x04\xd2\x04", 4));
  ASSERT_NE(at, std::string::npos);
  bytes[at + 100] = '\x05';
  testing::write_text(dir / "floors/00/rays.h5", bytes);
  write_manifest();
  EXPECT_NE(error_of().find("do not match their CRC-32C"), std::string::npos) << error_of();
  EXPECT_NO_THROW(verify_table_against_grid(dir.path(), "floors/00/rays.h5", Depth::Structure));
}

TEST_F(BundleTest, TamperedFileIsNamed) {
  testing::write_text(dir / "floors/00/rays.h5",
                      std::string(std::filesystem::file_size(dir / "floors/00/rays.h5"), 's'));
  EXPECT_EQ(error_of(Depth::Structure), "");  // same names, sizes: only the sums tell
  EXPECT_NE(error_of().find("floors/00/rays.h5 does not match MANIFEST.sha256"), std::string::npos);
  EXPECT_THROW(verify_listed_file(dir.path(), read_manifest(dir.path()), "floors/00/rays.h5"),
               core::Error);
}

TEST_F(BundleTest, MissingUnexpectedAndLinkedFilesAreRefused) {
  std::filesystem::remove(dir / "BUNDLE.txt");
  EXPECT_NE(error_of(Depth::Structure).find("BUNDLE.txt is missing"), std::string::npos);
  testing::write_text(dir / "BUNDLE.txt", "version 0.1.0\n");
  testing::write_text(dir / "floors/00/extra.h5", "x");
  EXPECT_NE(error_of(Depth::Structure).find("floors/00/extra.h5 is not in MANIFEST.sha256"),
            std::string::npos);
  std::filesystem::remove(dir / "floors/00/extra.h5");
  std::filesystem::create_symlink("/etc/passwd", dir / "data/link");
  const std::string link_error = error_of(Depth::Structure);
  EXPECT_NE(link_error.find("data/link is not a regular file"), std::string::npos) << link_error;
}

TEST_F(BundleTest, MalformedManifestsAreRefused) {
  write_manifest("nothex  x\n");
  EXPECT_NE(error_of().find("line 6 is malformed"), std::string::npos);
  write_manifest(std::string(64, 'a') + "  ../etc/passwd\n");
  EXPECT_NE(error_of().find("outside the bundle"), std::string::npos);
  write_manifest(core::sha256_file(dir / "BUNDLE.txt") + "  BUNDLE.txt\n");
  EXPECT_NE(error_of().find("lists BUNDLE.txt twice"), std::string::npos);
  files.erase(files.begin());  // bin/floorcast
  write_manifest();
  EXPECT_NE(error_of().find("does not list bin/floorcast"), std::string::npos);
  std::filesystem::remove(dir / "MANIFEST.sha256");
  EXPECT_NE(error_of().find("MANIFEST.sha256 is missing"), std::string::npos);
}

}  // namespace
}  // namespace floorcast::bundle
