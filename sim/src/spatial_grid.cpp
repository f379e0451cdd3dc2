#include "swarmnav/sim/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {

void check_cell(double c, const char* who) {
  if (!std::isfinite(c) || !(c > 0.0))
    throw std::invalid_argument(std::string(who) + " cell_size: must be > 0 and finite (got " + std::to_string(c) +
                                ")");
}

}  // namespace

SpatialGrid::SpatialGrid(double cell_size) : base_cell_(cell_size), cell_(cell_size) {
  check_cell(cell_size, "SpatialGrid");
}

void SpatialGrid::throw_radius(double radius) {
  throw std::invalid_argument("SpatialGrid::for_each_pair radius: must be <= cell size (got " + std::to_string(radius) +
                              ")");
}

void SpatialGrid::build(const std::vector<Vec2>& points, const std::vector<char>* active) {
  points_ = &points;
  nx_ = ny_ = 0;
  start_.clear();
  items_.clear();
  std::size_t count = 0;
  Vec2 lo = Vec2::Constant(0.0), hi = Vec2::Constant(0.0);
  auto used = [&](std::size_t i) {
    return (!active || (*active)[i]) && std::isfinite(points[i].x()) && std::isfinite(points[i].y());
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!used(i)) continue;
    if (count == 0) {
      lo = hi = points[i];
    } else {
      lo = lo.cwiseMin(points[i]);
      hi = hi.cwiseMax(points[i]);
    }
    ++count;
  }
  if (count == 0) return;
  // Grow the cell if the points are so spread out that the dense grid would be mostly empty.
  cell_ = base_cell_;
  const double max_cells = 4.0 * static_cast<double>(count) + 1024.0;
  for (;;) {
    const double nx = std::floor((hi.x() - lo.x()) / cell_) + 1.0;
    const double ny = std::floor((hi.y() - lo.y()) / cell_) + 1.0;
    if (nx * ny <= max_cells) {
      nx_ = static_cast<long>(nx);
      ny_ = static_cast<long>(ny);
      break;
    }
    cell_ *= 2.0;
  }
  origin_ = lo;
  // Counting sort of the points into cells (CSR layout); within a cell, ascending index.
  const std::size_t ncells = static_cast<std::size_t>(nx_ * ny_);
  start_.assign(ncells + 1, 0);
  cell_of_.assign(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!used(i)) continue;
    cell_of_[i] = static_cast<std::uint32_t>(cell_index(cx_of(points[i].x()), cy_of(points[i].y())));
    ++start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  items_.resize(count);
  fill_.assign(start_.begin(), start_.end() - 1);
  xs_.resize(count);
  ys_.resize(count);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (used(i)) {
      const std::uint32_t u = fill_[cell_of_[i]]++;
      items_[u] = static_cast<std::uint32_t>(i);
      xs_[u] = points[i].x();
      ys_[u] = points[i].y();
    }
}

std::vector<std::size_t> SpatialGrid::query(const Vec2& p, double radius) const {
  std::vector<std::size_t> out;
  if (!points_ || nx_ == 0 || !(radius >= 0.0) || !std::isfinite(p.x()) || !std::isfinite(p.y())) return out;
  const auto& pts = *points_;
  const double r2 = radius * radius;
  const long x0 = cx_of(p.x() - radius), x1 = cx_of(p.x() + radius);
  const long y0 = cy_of(p.y() - radius), y1 = cy_of(p.y() + radius);
  for (long cy = y0; cy <= y1; ++cy)
    for (long cx = x0; cx <= x1; ++cx) {
      const std::size_t c = cell_index(cx, cy);
      for (std::uint32_t u = start_[c]; u < start_[c + 1]; ++u)
        if ((pts[items_[u]] - p).squaredNorm() <= r2) out.push_back(items_[u]);
    }
  std::sort(out.begin(), out.end());
  return out;
}

WallGrid::WallGrid(std::vector<Segment> walls, double cell_size) : walls_(std::move(walls)), cell_(cell_size) {
  check_cell(cell_size, "WallGrid");
  if (walls_.empty()) return;
  Box b = bounding_box(walls_[0]);
  for (const auto& s : walls_) {
    const Box sb = bounding_box(s);
    b.min = b.min.cwiseMin(sb.min);
    b.max = b.max.cwiseMax(sb.max);
  }
  for (;;) {
    const double nx = std::floor((b.max.x() - b.min.x()) / cell_) + 1.0;
    const double ny = std::floor((b.max.y() - b.min.y()) / cell_) + 1.0;
    if (nx * ny <= 4e6) {
      nx_ = static_cast<long>(nx);
      ny_ = static_cast<long>(ny);
      break;
    }
    cell_ *= 2.0;
  }
  origin_ = b.min;
  // Register each wall in every cell whose (slightly enlarged) closed box it meets, so that a
  // query computed with floor() never misses a wall lying on a cell border.
  const double eps = 1e-9 * cell_ + 1e-12;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_ * ny_));
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Box sb = bounding_box(walls_[w]);
    const long x0 = std::clamp(static_cast<long>(std::floor((sb.min.x() - origin_.x()) / cell_)) - 1, 0L, nx_ - 1);
    const long x1 = std::clamp(static_cast<long>(std::floor((sb.max.x() - origin_.x()) / cell_)) + 1, 0L, nx_ - 1);
    const long y0 = std::clamp(static_cast<long>(std::floor((sb.min.y() - origin_.y()) / cell_)) - 1, 0L, ny_ - 1);
    const long y1 = std::clamp(static_cast<long>(std::floor((sb.max.y() - origin_.y()) / cell_)) + 1, 0L, ny_ - 1);
    for (long cy = y0; cy <= y1; ++cy)
      for (long cx = x0; cx <= x1; ++cx) {
        const Box cb{Vec2(origin_.x() + cx * cell_ - eps, origin_.y() + cy * cell_ - eps),
                     Vec2(origin_.x() + (cx + 1) * cell_ + eps, origin_.y() + (cy + 1) * cell_ + eps)};
        if (segment_meets_box(walls_[w], cb))
          cells[static_cast<std::size_t>(cy * nx_ + cx)].push_back(static_cast<std::uint32_t>(w));
      }
  }
  start_.assign(cells.size() + 1, 0);
  for (std::size_t c = 0; c < cells.size(); ++c)
    start_[c + 1] = start_[c] + static_cast<std::uint32_t>(cells[c].size());
  items_.reserve(start_.back());
  for (const auto& c : cells) items_.insert(items_.end(), c.begin(), c.end());
}

}  // namespace swarmnav::sim
