// libFuzzer target: the artifact readers' attribute and offset validation. Raw mutation of an
// HDF5 file ({grid,rays,navmesh}_h5_fuzz) mostly breaks HDF5's own structures, so few inputs get
// as far as our checks; this target keeps the structure intact and changes only values. At start
// it writes the seed artifacts (seed_artifacts.hpp) with the project's writers and locates, in
// each file's bytes, every contiguous dataset (H5Dget_offset/H5Dget_storage_size: ring_offsets,
// triangles, cast_mask, ranges, ...) and every attribute's stored value (rows, resolution_m,
// origin_m, angle0_rad, range_scale_m, module, grid_sha256, ...). An input is
//   [base file] then patches [field][offset within it][1 + length % 8, bytes],
// applied to a copy of that file, which the matching reader then opens with the requirements
// of artifact_checks.hpp.
#include <hdf5.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "artifact_checks.hpp"
#include "fuzz_files.hpp"
#include "seed_artifacts.hpp"

namespace {

namespace fz = floorcast::fuzz;

struct Field {
  std::string name;  // "/mesh/triangles" or "/@resolution_m" (attribute of the root)
  std::size_t offset = 0, size = 0;
};

enum class Kind { Grid, Rays, NavMesh };

struct Base {
  Kind kind;
  std::string file;  // the name it is patched under in the scratch directory
  std::string bytes;
  std::vector<Field> fields;
};

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct Visit {
  const std::string* bytes;
  std::vector<Field>* fields;
  std::string object;
};

herr_t on_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  auto& v = *static_cast<Visit*>(data);
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(a);
  const hsize_t size = H5Aget_storage_size(a);
  // Fixed-size values read with their file type are the file's bytes: find them after the
  // attribute message's name.
  if (size > 0 && H5Tis_variable_str(type) <= 0) {
    std::string value(size, '\0');
    if (H5Aread(a, type, value.data()) >= 0) {
      std::string key(name);
      key.push_back('\0');
      const std::size_t at = v.bytes->find(key);
      if (at != std::string::npos) {
        const std::size_t where = v.bytes->find(value, at + key.size());
        if (where != std::string::npos && where - at < 512)
          v.fields->push_back(
              {std::string(v.object).append("@").append(name), where, std::size_t(size)});
      }
    }
  }
  H5Tclose(type);
  H5Aclose(a);
  return 0;
}

herr_t on_object(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto& v = *static_cast<Visit*>(data);
  const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
  std::string object(1, '/');
  if (std::string_view(name) != ".") object.append(name);
  v.object = std::move(object);
  if (info->type == H5O_TYPE_DATASET) {
    const haddr_t off = H5Dget_offset(obj);
    const hsize_t size = H5Dget_storage_size(obj);
    if (off != HADDR_UNDEF && size > 0 && off + size <= v.bytes->size())
      v.fields->push_back({v.object, std::size_t(off), std::size_t(size)});
  }
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, on_attribute, data);
  H5Oclose(obj);
  return 0;
}

Base load(Kind kind, const std::filesystem::path& path, std::string file) {
  Base b{kind, std::move(file), read_all(path), {}};
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) std::abort();
  Visit v{&b.bytes, &b.fields, ""};
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, on_object, &v, H5O_INFO_BASIC);
  H5Fclose(f);
  if (b.fields.empty()) std::abort();
  return b;
}

const std::vector<Base>& bases() {
  static const std::vector<Base> all = [] {
    const auto dir = fz::scratch() / "seeds";
    fz::write_seed_artifacts(dir);
    std::vector<Base> v;
    v.push_back(load(Kind::Grid, dir / "grid" / "small.h5", "grid.h5"));
    v.push_back(load(Kind::Rays, dir / "rays" / "u16.h5", "rays.h5"));
    v.push_back(load(Kind::Rays, dir / "rays" / "u8.h5", "rays.h5"));
    v.push_back(load(Kind::NavMesh, dir / "navmesh" / "room.h5", "navmesh.h5"));
    if (const char* list = std::getenv("FLOORCAST_FUZZ_LIST_FIELDS"); list && *list)
      for (std::size_t i = 0; i < v.size(); ++i)
        for (std::size_t k = 0; k < v[i].fields.size(); ++k)
          std::fprintf(stderr, "base %zu field %zu: %s at %zu, %zu bytes\n", i, k,
                       v[i].fields[k].name.c_str(), v[i].fields[k].offset, v[i].fields[k].size);
    return v;
  }();
  return all;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Base& base = bases()[data[0] % bases().size()];
  std::string bytes = base.bytes;
  for (std::size_t i = 1; i + 3 <= size;) {
    const Field& f = base.fields[data[i] % base.fields.size()];
    const std::size_t at = data[i + 1] % f.size;
    const std::size_t n = std::min<std::size_t>({1u + data[i + 2] % 8u, f.size - at, size - i - 3});
    std::copy_n(data + i + 3, n, bytes.begin() + std::ptrdiff_t(f.offset + at));
    i += 3 + n;
  }
  const auto path = fz::write_scratch(base.file, bytes);
  switch (base.kind) {
    case Kind::Grid:
      fz::check_grid_file(path);
      break;
    case Kind::Rays:
      fz::check_ray_table(path);
      break;
    case Kind::NavMesh:
      fz::check_navmesh_file(path);
      break;
  }
  return 0;
}
