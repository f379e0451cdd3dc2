#pragma once
// Uniform grids that make one indoor step cost about O(N) instead of O(N^2) (5.2.4):
// - SpatialGrid buckets agent positions in square cells; with cell >= d_s every agent within d_s
//   of an agent lies in its 3 x 3 block of cells, so neighbour queries touch O(1) agents at a
//   bounded density.
// - WallGrid registers each wall in every cell its segment passes through, so a line-of-sight or
//   nearest-wall query looks only at walls near the query.
// Both are exact: callers still test the true distance; the grid only prunes candidates that cannot
// qualify. Property tests check them against brute force (tests/sim/sensing_test.cpp).
#include "swarmnav/sim/geometry.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmnav::sim {

namespace detail {
/// clamp(floor(v), 0, hi) for hi >= 0, without a call to floor (not inlined without SSE4.1): for
/// 0 <= v < hi truncation is floor; below 0 (or NaN) it is 0, at or above hi it is hi.
inline long clamped_floor(double v, long hi) {
  if (!(v >= 0.0)) return 0;
  if (v >= static_cast<double>(hi)) return hi;
  return static_cast<long>(v);
}
}  // namespace detail

class SpatialGrid {
 public:
  /// cell_size in m, > 0 and finite (throws std::invalid_argument).
  explicit SpatialGrid(double cell_size);

  /// Buckets points[i] for every i with active == nullptr or (*active)[i] != 0; non-finite points
  /// are left out. The cell actually used is >= cell_size (it grows if the points are so spread out
  /// that the grid would have more than ~4 cells per point). Keeps a pointer to `points`: the
  /// vector must stay alive and unchanged while the grid is queried.
  void build(const std::vector<Vec2>& points, const std::vector<char>* active = nullptr);

  double cell_size() const { return cell_; }
  /// Indices of the bucketed points q with |q - p| <= radius, ascending. Any radius.
  std::vector<std::size_t> query(const Vec2& p, double radius) const;
  /// Calls f(i, j, squared distance) once for every unordered pair i < j of bucketed points with
  /// |p_i - p_j| <= radius; radius <= cell_size() (throws std::invalid_argument otherwise).
  template <class F>
  void for_each_pair(double radius, F&& f) const;
  /// Calls f(j) for every bucketed point j in the 3 x 3 block of cells around the cell of p (p
  /// finite): a superset of the points within cell_size() of p, each once, in no useful order.
  template <class F>
  void for_each_near(const Vec2& p, F&& f) const {
    for_each_block(p, 1, f);
  }
  /// Calls f(j) for every bucketed point j in the (2 reach + 1)^2 block of cells around the cell of
  /// p (p finite, reach >= 0): with reach >= radius / cell_size() (and a little margin for
  /// rounding), a superset of the points within radius of p, each once, in no useful order.
  template <class F>
  void for_each_block(const Vec2& p, long reach, F&& f) const;
  /// The same points as for_each_block, as f(j, x_j, y_j) with the point's coordinates read from a
  /// copy kept in cell order (contiguous along each row of cells, no lookup of points[j]).
  template <class F>
  void for_each_block_xy(const Vec2& p, long reach, F&& f) const;
  /// Number of points for_each_block(p, reach, ...) visits.
  std::size_t block_count(const Vec2& p, long reach) const;

 private:
  std::size_t cell_index(long cx, long cy) const { return static_cast<std::size_t>(cy * nx_ + cx); }
  long cx_of(double x) const { return detail::clamped_floor((x - origin_.x()) / cell_, nx_ - 1); }
  long cy_of(double y) const { return detail::clamped_floor((y - origin_.y()) / cell_, ny_ - 1); }
  [[noreturn]] static void throw_radius(double radius);
  // The cells (clamped to the grid) within `reach` cells of p's cell in x and in y.
  struct Block {
    long x0, x1, y0, y1;
  };
  Block block_of(const Vec2& p, long reach) const {
    const long cx = cx_of(p.x()), cy = cy_of(p.y());
    return {cx > reach ? cx - reach : 0, cx + reach < nx_ ? cx + reach : nx_ - 1, cy > reach ? cy - reach : 0,
            cy + reach < ny_ ? cy + reach : ny_ - 1};
  }

  double base_cell_;
  double cell_;
  Vec2 origin_ = Vec2::Zero();
  long nx_ = 0, ny_ = 0;
  const std::vector<Vec2>* points_ = nullptr;
  std::vector<std::uint32_t> start_;  // CSR: cell c holds items_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> items_;
  std::vector<double> xs_, ys_;                // coordinates of items_[u], same order
  std::vector<std::uint32_t> cell_of_, fill_;  // build() scratch, kept so a rebuild allocates nothing
};

class WallGrid {
 public:
  /// Grid over the walls' bounding box with square cells of cell_size m (> 0, finite; grows if
  /// the grid would exceed 4e6 cells). Keeps a copy of the walls.
  WallGrid(std::vector<Segment> walls, double cell_size);

  const std::vector<Segment>& walls() const { return walls_; }
  double cell_size() const { return cell_; }
  /// Calls f(wall index) for every wall that passes through a cell meeting the box q; a wall may be
  /// reported more than once (queries are "any"/"min", for which repeats are harmless). Every wall
  /// that meets q is reported.
  template <class F>
  void for_each_candidate(const Box& q, F&& f) const;

 private:
  std::vector<Segment> walls_;
  double cell_;
  Vec2 origin_ = Vec2::Zero();
  long nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> items_;
};

// ---- template definitions ----

template <class F>
void SpatialGrid::for_each_pair(double radius, F&& f) const {
  if (!(radius <= cell_)) throw_radius(radius);
  if (!points_ || nx_ == 0) return;
  const auto& pts = *points_;
  const double r2 = radius * radius;
  // Visit each cell with itself and 4 of its 8 neighbours (E, NW, N, NE) so every unordered pair
  // of neighbouring cells is visited once.
  static constexpr long kOff[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (long cy = 0; cy < ny_; ++cy) {
    for (long cx = 0; cx < nx_; ++cx) {
      const std::size_t c = cell_index(cx, cy);
      const std::uint32_t b = start_[c], e = start_[c + 1];
      for (std::uint32_t u = b; u < e; ++u) {
        const std::size_t i = items_[u];
        for (std::uint32_t v = u + 1; v < e; ++v) {
          const std::size_t j = items_[v];
          const double d2 = (pts[i] - pts[j]).squaredNorm();
          if (d2 <= r2) i < j ? f(i, j, d2) : f(j, i, d2);
        }
      }
      for (const auto& o : kOff) {
        const long ox = cx + o[0], oy = cy + o[1];
        if (ox < 0 || ox >= nx_ || oy >= ny_) continue;
        const std::size_t c2 = cell_index(ox, oy);
        for (std::uint32_t u = b; u < e; ++u) {
          const std::size_t i = items_[u];
          for (std::uint32_t v = start_[c2]; v < start_[c2 + 1]; ++v) {
            const std::size_t j = items_[v];
            const double d2 = (pts[i] - pts[j]).squaredNorm();
            if (d2 <= r2) i < j ? f(i, j, d2) : f(j, i, d2);
          }
        }
      }
    }
  }
}

template <class F>
void SpatialGrid::for_each_block(const Vec2& p, long reach, F&& f) const {
  if (!points_ || nx_ == 0) return;
  const Block k = block_of(p, reach);
  const long x0 = k.x0, x1 = k.x1, y0 = k.y0, y1 = k.y1;
  for (long y = y0; y <= y1; ++y) {
    // The cells x0..x1 of one row are contiguous in the CSR layout.
    const std::uint32_t b = start_[cell_index(x0, y)], e = start_[cell_index(x1, y) + 1];
    for (std::uint32_t u = b; u < e; ++u) f(static_cast<std::size_t>(items_[u]));
  }
}

template <class F>
void SpatialGrid::for_each_block_xy(const Vec2& p, long reach, F&& f) const {
  if (!points_ || nx_ == 0) return;
  const Block k = block_of(p, reach);
  const long x0 = k.x0, x1 = k.x1, y0 = k.y0, y1 = k.y1;
  const std::uint32_t* items = items_.data();
  const double* xs = xs_.data();
  const double* ys = ys_.data();
  for (long y = y0; y <= y1; ++y) {
    const std::uint32_t b = start_[cell_index(x0, y)], e = start_[cell_index(x1, y) + 1];
    for (std::uint32_t u = b; u < e; ++u) f(static_cast<std::size_t>(items[u]), xs[u], ys[u]);
  }
}

inline std::size_t SpatialGrid::block_count(const Vec2& p, long reach) const {
  if (!points_ || nx_ == 0) return 0;
  const Block k = block_of(p, reach);
  const long x0 = k.x0, x1 = k.x1, y0 = k.y0, y1 = k.y1;
  std::size_t n = 0;
  for (long y = y0; y <= y1; ++y) n += start_[cell_index(x1, y) + 1] - start_[cell_index(x0, y)];
  return n;
}

template <class F>
void WallGrid::for_each_candidate(const Box& q, F&& f) const {
  if (nx_ == 0) return;
  const double inv = 1.0 / cell_;
  if (q.max.x() < origin_.x() || q.max.y() < origin_.y() || q.min.x() > origin_.x() + nx_ * cell_ ||
      q.min.y() > origin_.y() + ny_ * cell_)
    return;  // the query is off the grid: no wall there
  const long x0 = detail::clamped_floor((q.min.x() - origin_.x()) * inv, nx_ - 1);
  const long x1 = detail::clamped_floor((q.max.x() - origin_.x()) * inv, nx_ - 1);
  const long y0 = detail::clamped_floor((q.min.y() - origin_.y()) * inv, ny_ - 1);
  const long y1 = detail::clamped_floor((q.max.y() - origin_.y()) * inv, ny_ - 1);
  for (long cy = y0; cy <= y1; ++cy)
    for (long cx = x0; cx <= x1; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy * nx_ + cx);
      for (std::uint32_t u = start_[c]; u < start_[c + 1]; ++u) f(static_cast<std::size_t>(items_[u]));
    }
}

}  // namespace swarmnav::sim
