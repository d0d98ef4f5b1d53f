#include "floorcast/rosmap/ros_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/rosmap/image_decode.hpp"
#include "floorcast/rosmap/image_header.hpp"

namespace floorcast::rosmap {

const char* to_string(RosMapMode m) {
  switch (m) {
    case RosMapMode::Trinary:
      return "trinary";
    case RosMapMode::Scale:
      return "scale";
    case RosMapMode::Raw:
      return "raw";
  }
  return "?";
}

RosMapMode ros_map_mode_from_string(const std::string& s, const std::string& what) {
  if (s == "trinary") return RosMapMode::Trinary;
  if (s == "scale") return RosMapMode::Scale;
  if (s == "raw") return RosMapMode::Raw;
  core::fail(what, ": mode '", s, "' is not one of trinary, scale, raw");
}

void RosMapMetadata::validate(const std::string& where) const {
  core::limits::kCellSize.check(resolution_m, core::str_cat(where, ": resolution"));
  core::limits::kCoordinate.check(origin_x_m, core::str_cat(where, ": origin x"));
  core::limits::kCoordinate.check(origin_y_m, core::str_cat(where, ": origin y"));
  if (!std::isfinite(origin_yaw_rad)) core::fail(where, ": origin yaw must be finite");
  if (!(free_thresh >= 0 && free_thresh <= 1) || !(occupied_thresh >= 0 && occupied_thresh <= 1))
    core::fail(where, ": occupied_thresh ", occupied_thresh, " and free_thresh ", free_thresh,
               " must lie in [0, 1]");
  if (free_thresh > occupied_thresh)
    core::fail(where, ": free_thresh ", free_thresh, " is above occupied_thresh ", occupied_thresh);
}

namespace {

std::string at_line(const std::filesystem::path& file, const YAML::Node& n) {
  return core::str_cat(file.string(), ":", n.Mark().line + 1);
}

double yaml_double(const std::filesystem::path& file, const YAML::Node& n, const char* key) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) core::fail(at_line(file, n), ": ", key, " is not finite");
    return v;
  } catch (const YAML::Exception&) {
    core::fail(at_line(file, n), ": ", key, " must be a number, got '", n.Scalar(), "'");
  }
}

}  // namespace

RosMapMetadata read_ros_map_yaml(const std::filesystem::path& yaml_path) {
  {
    // The image given where its YAML is expected (`--from-ros map.pgm`): say so, with a minimal
    // YAML, instead of a YAML parse error on a raw byte (or a size error on a large image).
    std::ifstream f(yaml_path, std::ios::binary);
    char head[8] = {};
    f.read(head, sizeof head);
    const std::string h(head, std::size_t(f.gcount()));
    const bool image = h.rfind("P5", 0) == 0 || h.rfind("P2", 0) == 0 ||
                       h.rfind("\x89PNG", 0) == 0 || h.rfind("BM", 0) == 0 ||
                       h.find('\0') != std::string::npos;
    if (image)
      core::fail(yaml_path.string(),
                 ": this is an image, not a map_server YAML: give the map's YAML, which names "
                 "the image; a minimal one (docs/ros-maps.md):\n  image: ",
                 yaml_path.filename().string(),
                 "\n  resolution: 0.05\n  origin: [0.0, 0.0, 0.0]\n  negate: 0\n"
                 "  occupied_thresh: 0.65\n  free_thresh: 0.196");
  }
  const std::string text = core::read_file(yaml_path, std::size_t{1} << 20);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    core::fail(yaml_path.string(), ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  if (!root.IsMap()) core::fail(yaml_path.string(), ": expected a mapping of map_server keys");
  static const std::set<std::string> kKnown = {"image",           "resolution",  "origin", "negate",
                                               "occupied_thresh", "free_thresh", "mode"};
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (!kKnown.count(key))
      core::fail(
          at_line(yaml_path, kv.first), ": unknown key '", key,
          "' (expected image, resolution, origin, negate, occupied_thresh, free_thresh, mode)");
  }
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    if (!root[key]) core::fail(yaml_path.string(), ": missing required key '", key, "'");

  RosMapMetadata m;
  const YAML::Node image = root["image"];
  if (!image.IsScalar() || image.Scalar().empty())
    core::fail(at_line(yaml_path, image), ": image must be a file name");
  m.image = image.Scalar();
  if (m.image.is_relative()) m.image = yaml_path.parent_path() / m.image;
  m.resolution_m = yaml_double(yaml_path, root["resolution"], "resolution");
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3)
    core::fail(at_line(yaml_path, origin), ": origin must be a list [x, y, yaw]");
  m.origin_x_m = yaml_double(yaml_path, origin[0], "origin x");
  m.origin_y_m = yaml_double(yaml_path, origin[1], "origin y");
  m.origin_yaw_rad = yaml_double(yaml_path, origin[2], "origin yaw");
  // map_server reads negate as an int; accept true/false too.
  const YAML::Node negate = root["negate"];
  const std::string& ns = negate.Scalar();
  if (ns == "0" || ns == "false")
    m.negate = false;
  else if (ns == "1" || ns == "true")
    m.negate = true;
  else
    core::fail(at_line(yaml_path, negate), ": negate must be 0 or 1, got '", ns, "'");
  m.occupied_thresh = yaml_double(yaml_path, root["occupied_thresh"], "occupied_thresh");
  m.free_thresh = yaml_double(yaml_path, root["free_thresh"], "free_thresh");
  if (root["mode"])
    m.mode = ros_map_mode_from_string(root["mode"].Scalar(), at_line(yaml_path, root["mode"]));
  m.validate(yaml_path.string());
  return m;
}

RosMap load_ros_map_image(const RosMapMetadata& meta) {
  const std::string name = meta.image.string();
  meta.validate(name);
  const std::string bytes = core::read_file(meta.image, std::size_t{1} << 30);
  DecodedImage decoded = decode_image_checked(bytes, name);
  // A view of the decoder's buffer (decode_image_checked returns 8 or 16 bit samples only).
  cv::Mat img(decoded.height(), decoded.width(),
              CV_MAKETYPE(decoded.bytes_per_sample() == 2 ? CV_16U : CV_8U, decoded.channels()),
              decoded.row(0), decoded.row_bytes());
  if (img.depth() == CV_16U)
    img.convertTo(img, CV_8U, 1.0 / 256.0);  // keep the high byte, as SDL_image

  const int channels = img.channels();
  // Colour channels averaged; the alpha channel (2 and 4 channel images) is not a colour.
  const int colour_channels = (channels == 2 || channels == 4) ? channels - 1 : channels;
  const bool has_alpha = colour_channels != channels;

  RosMap map;
  map.meta = meta;
  map.width = img.cols;
  map.height = img.rows;
  map.data.resize(std::size_t(map.width) * std::size_t(map.height));
  for (int j = 0; j < img.rows; ++j) {
    const std::uint8_t* p = img.ptr<std::uint8_t>(j);
    // Image row j (top first) is map row height - 1 - j: map cell (0, 0) is the bottom-left pixel.
    std::int8_t* out = map.data.data() + std::size_t(map.height - 1 - j) * std::size_t(map.width);
    for (int i = 0; i < img.cols; ++i, p += channels) {
      // The arithmetic follows image_loader.cpp exactly (double mean, then the comparisons),
      // so threshold ties fall the same way as in map_server.
      int color_sum = 0;
      for (int k = 0; k < colour_channels; ++k) color_sum += p[k];
      double color_avg = color_sum / double(colour_channels);
      const int alpha = has_alpha ? p[channels - 1] : 255;
      if (meta.negate) color_avg = 255 - color_avg;
      int value;
      if (meta.mode == RosMapMode::Raw) {
        value = int(color_avg);  // map_server assigns the double to an unsigned char
      } else {
        const double occ = (255 - color_avg) / 255.0;
        if (occ > meta.occupied_thresh)
          value = 100;
        else if (occ < meta.free_thresh)
          value = 0;
        else if (meta.mode == RosMapMode::Trinary || alpha < 1.0)
          value = -1;
        else
          value =
              int(1 + 98 * (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh));
      }
      out[i] = std::int8_t(std::uint8_t(value & 0xff));
    }
  }
  return map;
}

RosMap load_ros_map(const std::filesystem::path& yaml_path) {
  return load_ros_map_image(read_ros_map_yaml(yaml_path));
}

artifacts::OccupancyGrid to_occupancy_grid(const RosMap& map, bool ignore_yaw) {
  const std::string name = map.meta.image.string();
  if (map.meta.mode == RosMapMode::Raw)
    core::fail(
        name,
        ": a raw-mode map holds colour values, not occupancy; load it in trinary or scale mode");
  if (map.meta.origin_yaw_rad != 0.0 && !ignore_yaw)
    core::fail(
        name, ": origin yaw is ", map.meta.origin_yaw_rad,
        " rad; floorcast map frames are not rotated against the image (pass --ignore-yaw to take "
        "the "
        "image axes as the map axes)");
  const core::GridGeometry geometry(map.height, map.width, map.meta.resolution_m,
                                    {map.meta.origin_x_m, map.meta.origin_y_m});
  std::vector<std::uint8_t> cells(map.data.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int v = map.data[i];
    cells[i] = std::uint8_t(v == 100 ? artifacts::Cell::Occupied
                            : v == 0 ? artifacts::Cell::Free
                                     : artifacts::Cell::Unknown);
  }
  return artifacts::OccupancyGrid(geometry, std::move(cells));
}

RosMapFiles encode_ros_map(const artifacts::OccupancyGrid& grid,
                           const std::filesystem::path& image_path) {
  const core::GridGeometry& g = grid.geometry();
  // map_saver's trinary values: free 254, occupied 0, unknown 205. With the thresholds below,
  // map_server reads them back as occ = 1/255 < 0.196 (free), 1 > 0.65 (occupied) and
  // 50/255 = 0.19608 in [0.196, 0.65] (unknown).
  cv::Mat img(g.rows(), g.cols(), CV_8UC1);
  for (int r = 0; r < g.rows(); ++r) {
    std::uint8_t* out = img.ptr<std::uint8_t>(g.rows() - 1 - r);
    for (int c = 0; c < g.cols(); ++c) {
      const artifacts::Cell v = grid.at({r, c});
      out[c] = v == artifacts::Cell::Free ? 254 : v == artifacts::Cell::Occupied ? 0 : 205;
    }
  }
  std::string bytes;
  const std::string ext = image_path.extension().string();
  if (ext == ".pgm") {
    char header[160];
    std::snprintf(header, sizeof header, "P5\n# CREATOR: floorcast %.3f m/pix\n%d %d\n255\n",
                  g.resolution_m(), g.cols(), g.rows());
    bytes = header;
    bytes.append(reinterpret_cast<const char*>(img.data), img.total());
  } else if (ext == ".png") {
    std::vector<std::uint8_t> buf;
    if (!cv::imencode(".png", img, buf)) core::fail(image_path.string(), ": PNG encoding failed");
    bytes.assign(buf.begin(), buf.end());
  } else {
    core::fail(image_path.string(), ": ROS map image must end in .pgm or .png");
  }
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "image: %s\nresolution: %.9g\norigin: [%.9g, %.9g, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
                image_path.filename().string().c_str(), g.resolution_m(), g.origin_m().x,
                g.origin_m().y);
  return {std::move(bytes), yaml};
}

void write_ros_map(const artifacts::OccupancyGrid& grid, const std::filesystem::path& image_path,
                   const std::filesystem::path& yaml_path) {
  const RosMapFiles files = encode_ros_map(grid, image_path);
  core::write_file_atomically(image_path, files.image);
  core::write_file_atomically(yaml_path, files.yaml);
}

}  // namespace floorcast::rosmap
