#pragma once
#include <filesystem>
#include <string>

namespace floorcast::artifacts {

// Opens any floorcast artifact (grid.h5, rays.h5, navmesh.h5), validates it fully with its
// reader, and returns a human-readable description of its metadata. Throws floorcast::core::Error
// naming the file and the problem.
std::string describe_artifact(const std::filesystem::path& path);

}  // namespace floorcast::artifacts
