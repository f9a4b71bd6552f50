#include "render/coverage_raster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dvm::render {

void CoverageRaster::Reset(int x0, int y0, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("coverage grid must not be empty");
  x0_ = x0;
  y0_ = y0;
  width_ = width;
  height_ = height;
  stride_ = width + 2;  // an edge may deposit one cell past the last pixel
  cells_.assign(static_cast<size_t>(stride_) * height, 0.0f);
}

void CoverageRaster::AddPolygon(const std::vector<Point2>& polygon) {
  if (polygon.size() < 3) return;
  // Grid coordinates: pixel i spans [i, i + 1].
  const double ox = x0_ - 0.5;
  const double oy = y0_ - 0.5;
  for (const Point2& p : polygon) {
    const double gx = p.x - ox;
    const double gy = p.y - oy;
    if (!(gx >= 0.0 && gx <= width_ && gy >= 0.0 && gy <= height_)) {
      throw std::invalid_argument("polygon vertex outside the coverage grid");
    }
  }
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Point2& a = polygon[k];
    const Point2& b = polygon[(k + 1) % polygon.size()];
    AddEdge(a.x - ox, a.y - oy, b.x - ox, b.y - oy);
  }
}

// One edge's signed area, row by row: within a row the edge runs from x to x_next; the
// cells it crosses get the area to the right of it (trapezoids and the triangles at its
// ends), the first cell past it gets the rest, so that a running sum along the row is
// the covered fraction of every cell.
void CoverageRaster::AddEdge(double ax, double ay, double bx, double by) {
  if (ay == by) return;
  double dir = 1.0;
  if (ay > by) {
    std::swap(ax, bx);
    std::swap(ay, by);
    dir = -1.0;
  }
  const double dxdy = (bx - ax) / (by - ay);
  double x = ax;
  const int row_first = static_cast<int>(ay);
  const int row_end = std::min(height_, static_cast<int>(std::ceil(by)));
  for (int row = row_first; row < row_end; ++row) {
    float* line = cells_.data() + static_cast<size_t>(row) * stride_;
    const double dy = std::min(static_cast<double>(row + 1), by) - std::max(static_cast<double>(row), ay);
    const double x_next = x + dxdy * dy;
    const double d = dy * dir;
    const double x_lo = std::min(x, x_next);
    const double x_hi = std::max(x, x_next);
    const double lo_floor = std::floor(x_lo);
    const int lo = static_cast<int>(lo_floor);
    const int hi = static_cast<int>(std::ceil(x_hi));
    if (hi <= lo + 1) {
      const double mid = 0.5 * (x + x_next) - lo_floor;
      line[lo] += static_cast<float>(d - d * mid);
      line[lo + 1] += static_cast<float>(d * mid);
    } else {
      const double s = 1.0 / (x_hi - x_lo);
      const double lo_frac = x_lo - lo_floor;
      const double a0 = 0.5 * s * (1.0 - lo_frac) * (1.0 - lo_frac);
      const double hi_frac = x_hi - hi + 1.0;
      const double am = 0.5 * s * hi_frac * hi_frac;
      line[lo] += static_cast<float>(d * a0);
      if (hi == lo + 2) {
        line[lo + 1] += static_cast<float>(d * (1.0 - a0 - am));
      } else {
        const double a1 = s * (1.5 - lo_frac);
        line[lo + 1] += static_cast<float>(d * (a1 - a0));
        for (int c = lo + 2; c < hi - 1; ++c) line[c] += static_cast<float>(d * s);
        const double a2 = a1 + (hi - lo - 3) * s;
        line[hi - 1] += static_cast<float>(d * (1.0 - a2 - am));
      }
      line[hi] += static_cast<float>(d * am);
    }
    x = x_next;
  }
}

void CoverageRaster::Resolve() {
  for (int row = 0; row < height_; ++row) {
    float* line = cells_.data() + static_cast<size_t>(row) * stride_;
    double sum = 0.0;
    for (int c = 0; c < stride_; ++c) {
      sum += line[c];
      line[c] = static_cast<float>(std::min(1.0, std::abs(sum)));
    }
  }
}

}  // namespace dvm::render
