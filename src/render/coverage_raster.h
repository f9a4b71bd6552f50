#pragma once
// Exact anti-aliasing: the fraction of each pixel's area that a polygon covers.
//
// The accumulation method of font rasterisers (font-rs, stb_truetype 2): every edge adds
// its signed area, row by row, to an accumulation buffer; a running sum along each row
// then gives the winding-weighted coverage, clamped to [0, 1]. Sub-pixel vertex positions
// are kept exactly (no supersampling grid), so an edge at x = 10.3 covers 70 % of the
// pixel whose centre is 10, and a straight edge's 50 % point lies exactly on it.
//
// The grid: pixel (x0 + i, y0 + j) is the square of side 1 centred there (pixel centres on
// integer coordinates, as in OpenCV). Polygons must lie inside the grid.
//
//   dvm::render::CoverageRaster raster;
//   raster.Reset(100, 200, 64, 32);
//   raster.AddPolygon(points);               // closed implicitly, any orientation
//   float c = raster.Coverage(3, 5);         // pixel (103, 205)

#include <vector>

#include "render/mouth_geometry.h"

namespace dvm::render {

class CoverageRaster {
 public:
  // Clears and sizes the grid. Width and height must be positive.
  void Reset(int x0, int y0, int width, int height);

  // Adds a closed polygon (non-zero winding with earlier polygons of the same sign).
  // Throws std::invalid_argument when a vertex lies outside the grid.
  void AddPolygon(const std::vector<Point2>& polygon);

  // Turns the accumulated areas into coverage; call once after the last AddPolygon.
  void Resolve();

  // Coverage of grid pixel (i, j), 0..1, after Resolve().
  float Coverage(int i, int j) const { return cells_[static_cast<size_t>(j) * stride_ + i]; }
  const float* Row(int j) const { return cells_.data() + static_cast<size_t>(j) * stride_; }

  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void AddEdge(double ax, double ay, double bx, double by);

  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
  int stride_ = 0;
  std::vector<float> cells_;
};

}  // namespace dvm::render
