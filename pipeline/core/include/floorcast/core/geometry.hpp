#pragma once
// Grid geometry and 2D vocabulary shared by every stage.
//
// Map frame (per module): x right, y up, metres, origin at the grid's lower-left corner.
// artifacts::Cell (row, col): row counts upward from the bottom edge (y), col rightward (x); cell
// (0, 0) is the lower-left cell. A cell covers the half-open square
//   [origin.x + col*res, origin.x + (col+1)*res) x [origin.y + row*res, origin.y + (row+1)*res)
// and its centre is origin + ((col + 0.5)*res, (row + 0.5)*res). Images are stored top row
// first; converting between image rows and grid rows happens once, at import and export.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace floorcast::core {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2 a, Vec2 b) = default;
};

inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

struct CellIndex {
  int row = 0;
  int col = 0;
  friend bool operator==(CellIndex a, CellIndex b) = default;
};

class GridGeometry {
 public:
  // Largest side accepted anywhere (a 50 km floor at 5 cm); guards allocations from hostile
  // headers before any buffer is sized from them.
  static constexpr int kMaxSide = 1'000'000;
  static constexpr std::size_t kMaxCells = std::size_t{1} << 32;

  // Throws floorcast::core::Error unless rows, cols > 0, rows*cols <= kMaxCells, resolution finite
  // and > 0, origin finite.
  GridGeometry(int rows, int cols, double resolution_m, Vec2 origin_m = {});

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double resolution_m() const { return resolution_m_; }
  Vec2 origin_m() const { return origin_m_; }
  double width_m() const { return cols_ * resolution_m_; }
  double height_m() const { return rows_ * resolution_m_; }
  std::size_t cell_count() const { return std::size_t(rows_) * std::size_t(cols_); }

  bool contains(CellIndex c) const {
    return c.row >= 0 && c.row < rows_ && c.col >= 0 && c.col < cols_;
  }
  // Row-major index, row 0 first: the layout of every per-cell dataset.
  std::size_t linear(CellIndex c) const {
    return std::size_t(c.row) * std::size_t(cols_) + std::size_t(c.col);
  }
  CellIndex cell_at(std::size_t linear_index) const {
    return {int(linear_index / std::size_t(cols_)), int(linear_index % std::size_t(cols_))};
  }

  Vec2 cell_center(CellIndex c) const {
    return {origin_m_.x + (c.col + 0.5) * resolution_m_,
            origin_m_.y + (c.row + 0.5) * resolution_m_};
  }
  Vec2 cell_lower_left(CellIndex c) const {
    return {origin_m_.x + c.col * resolution_m_, origin_m_.y + c.row * resolution_m_};
  }
  // The cell whose half-open square holds p; may lie outside the grid (see contains()).
  CellIndex cell_of(Vec2 p) const {
    return {int(std::floor((p.y - origin_m_.y) / resolution_m_)),
            int(std::floor((p.x - origin_m_.x) / resolution_m_))};
  }
  std::optional<CellIndex> cell_containing(Vec2 p) const {
    const double fr = std::floor((p.y - origin_m_.y) / resolution_m_);
    const double fc = std::floor((p.x - origin_m_.x) / resolution_m_);
    if (!(fr >= 0 && fr < rows_ && fc >= 0 && fc < cols_)) return std::nullopt;
    return CellIndex{int(fr), int(fc)};
  }

  friend bool operator==(const GridGeometry&, const GridGeometry&) = default;

 private:
  int rows_;
  int cols_;
  double resolution_m_;
  Vec2 origin_m_;
};

}  // namespace floorcast::core
