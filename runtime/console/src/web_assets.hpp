#pragma once
// The page's files (runtime/console/web/), compiled into the binary by cmake/embed.cmake so
// nothing is installed beside it.
#include <span>
#include <string_view>

namespace floorcast::console::web {

struct Asset {
  std::string_view path;          // URL path, e.g. "/console.js"
  std::string_view content_type;  // e.g. "text/javascript; charset=utf-8"
  std::string_view body;
};
std::span<const Asset> assets();

}  // namespace floorcast::console::web
