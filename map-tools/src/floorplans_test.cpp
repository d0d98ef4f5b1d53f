// Real architectural plans (datasets/floorplans, MLSTRUCT-FP): palette/RGBA prints with a
// transparent background and walls as coloured double outlines, with the wall rectangles and the
// floor outline in metres (fp.json). The grid's free space must match the outline minus the
// walls (IoU >= 0.95 at 5 cm, the outline given as the boundary), and the polygons built from
// the wall rectangles must agree with the grid.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "floorcast/core/file_io.hpp"
#include "floorcast/maptools/navmesh_build.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "floorcast/rosmap/image_header.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::maptools {
namespace {

TEST(Floorplans, GridAndPolygonsMatchTheGroundTruth) {
  FLOORCAST_DATASET_OR_SKIP(dir, "floorplans/fp.json");
  const YAML::Node fp = YAML::LoadFile((dir_root.value() / "floorplans/fp.json").string());
  int floors = 0;
  for (const auto& floor : fp["floor"]) {
    const std::string id = floor.first.as<std::string>();
    const double scale = floor.second["scale"].as<double>();  // pixels per metre
    const auto image = dir_root.value() / "floorplans" / floor.second["image"].as<std::string>();
    // fp.json: column = x * scale, row = -y * scale. Our frame, uncropped: x right, y up from
    // the image's bottom edge, so y_map = y + height / scale.
    const rosmap::ImageHeader h =
        rosmap::probe_image_header(core::read_file(image), image.string());
    const double dy = h.height / scale;
    auto ring_of = [&](const YAML::Node& n) {
      artifacts::Ring r;
      for (std::size_t i = 0; i < n["x"].size(); ++i)
        r.push_back({n["x"][i].as<double>(), n["y"][i].as<double>() + dy});
      return r;
    };
    std::optional<artifacts::Ring> slab;
    for (const auto& s : fp["slab"])
      if (s.second["floorID"].as<std::string>() == id) slab = ring_of(s.second);
    ASSERT_TRUE(slab) << "floor " << id;
    std::vector<Polyline> walls;
    for (const auto& r : fp["rect"])
      if (r.second["floorID"].as<std::string>() == id)
        walls.push_back({r.first.as<std::string>(), ring_of(r.second), {}, {}});

    PlanGridOptions go;
    go.pixel_size_m = 1.0 / scale;
    go.resolution_m = 0.05;
    go.crop = false;
    go.boundary = slab;
    const PlanGridResult grid = build_plan_grid(image, go);
    ASSERT_FALSE(grid.leak) << "floor " << id;

    NavMeshOptions no;
    no.boundary = slab;
    no.erosion_m = 0.2;
    const NavMeshBuild mesh = build_navmesh(walls, no, "fp.json floor " + id);
    // mesh.free_space is exactly the outline minus the wall rectangles (exact Booleans).
    const Agreement a = compare_free_space(grid.grid, mesh.mesh.free_space);
    EXPECT_GE(a.iou, 0.95) << "floor " << id;
    EXPECT_LE(a.largest_offset_m, 0.5) << "floor " << id;
    RecordProperty("iou_" + id, std::to_string(a.iou));
    // --open-doors on a real plan: whatever it takes for a door must not cost the IoU.
    go.open_doors = true;
    const PlanGridResult opened = build_plan_grid(image, go);
    ASSERT_FALSE(opened.leak) << "floor " << id;
    const Agreement ao = compare_free_space(opened.grid, mesh.mesh.free_space);
    EXPECT_GE(ao.iou, 0.95) << "floor " << id << " with open_doors";
    std::cout << "floor " << id << ": IoU " << a.iou << ", largest offset " << a.largest_offset_m
              << " m; with open_doors " << opened.doors_opened << " doors opened, IoU " << ao.iou
              << "\n";
    ++floors;
  }
  EXPECT_EQ(floors, 2);
}

}  // namespace
}  // namespace floorcast::maptools
