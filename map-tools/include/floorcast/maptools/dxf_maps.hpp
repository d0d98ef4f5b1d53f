#pragma once
// A DXF drawing -> grid and navmesh, from one geometry: the closed outlines of the chosen layers
// (dxf.hpp) go through the navmesh builder's exact polygon stage (navmesh_build.hpp), and the
// grid is those free-space polygons rasterised at the cell size. Both commands run the same
// steps on the same drawing and options, so their free spaces agree by construction (the grid
// loses only the cells an edge passes through). docs/map-preparation.md#dxf-drawings.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/maptools/dxf.hpp"
#include "floorcast/maptools/navmesh_build.hpp"

namespace floorcast::maptools {

struct DxfMapOptions {
  DxfReadOptions read;                   // read.layers is filled from layers + free_layers
  std::vector<std::string> layers;       // obstacles (walls, pillars): closed outlines
  std::vector<std::string> free_layers;  // rooms/zones: free = their union minus the obstacles
  double join_m = 1e-3;                  // pieces whose ends meet this close form one outline
  NavMeshOptions navmesh;                // erosion, boundary, seeds, module, portals, fit
};

struct DxfMaps {
  DxfDrawing drawing;
  NavMeshBuild build;        // build.mesh.free_space: the drawn free space both maps use
  std::size_t outlines = 0;  // closed outlines of the obstacle layers
};

// Reads the drawing and builds the polygons. Throws naming the file, entity, layer and line.
DxfMaps build_dxf_maps(const std::filesystem::path& dxf, const DxfMapOptions& options);

// The free space's cells: a cell is free when it lies wholly inside the polygons (its centre
// inside, no edge through its interior; an edge along a cell's side leaves it free), as a print's
// cell is free only when every pixel under it is. Everything else is occupied.
artifacts::OccupancyGrid rasterize_free_space(const std::vector<artifacts::PolygonWithHoles>& free,
                                              const core::GridGeometry& geometry);
// Cells covering the curves of `layers`, on the lattice of multiples of the cell size.
core::GridGeometry dxf_grid_geometry(const DxfDrawing& drawing,
                                     const std::vector<std::string>& layers, double resolution_m);

struct DxfGridJob {
  std::filesystem::path dxf;
  DxfMapOptions options;
  double resolution_m = 0.05;
  std::filesystem::path out_dir;
  std::vector<std::filesystem::path> inputs;  // other files read (boundary CSV)
};
// `map-tools grid --dxf`: DIR/grid.h5, grid.pgm, grid.yaml, preview.png (write_grid_outputs).
std::string run_dxf_grid_job(const DxfGridJob& job);

struct DxfPolygonsJob {
  std::filesystem::path dxf;
  DxfMapOptions options;
  std::optional<std::filesystem::path> grid;  // compare with (default DIR/grid.h5 if present)
  std::filesystem::path out_dir;
  std::vector<std::filesystem::path> inputs;
};
// `map-tools polygons --dxf`: DIR/navmesh.h5 and navmesh.png, the agreement with the grid.
std::string run_dxf_polygons_job(const DxfPolygonsJob& job);

// `map-tools layers PLAN.dxf`: per layer its entities by type, extent, and a guess of what it
// holds; DIR/layers.png (a contact sheet, one panel per layer that draws curves) when out_dir is
// given. Returns the table as text.
struct DxfLayerGuess {
  std::string layer, guess, why;
};
std::vector<DxfLayerGuess> guess_dxf_layers(const DxfDrawing& drawing);
std::string run_dxf_layers_job(const std::filesystem::path& dxf, std::optional<double> unit_m,
                               const std::optional<std::filesystem::path>& out_dir);

}  // namespace floorcast::maptools
