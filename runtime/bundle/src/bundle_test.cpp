#include "floorcast/bundle/bundle.hpp"

#include <gtest/gtest.h>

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
    add("floors/00/rays.h5", std::string(5000, 'r'));
    write_manifest();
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
  EXPECT_EQ(r.files, 4u);
  EXPECT_GT(r.bytes, 5000u);
  EXPECT_NO_THROW(verify_listed_file(dir.path(), read_manifest(dir.path()), "floors/00/rays.h5"));
}

TEST_F(BundleTest, TamperedFileIsNamed) {
  testing::write_text(dir / "floors/00/rays.h5", std::string(5000, 's'));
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
  EXPECT_NE(error_of().find("line 5 is malformed"), std::string::npos);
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
