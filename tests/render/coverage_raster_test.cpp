#include "render/coverage_raster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dvm::render {
namespace {

double CoverageSum(const CoverageRaster& r) {
  double sum = 0.0;
  for (int j = 0; j < r.height(); ++j) {
    for (int i = 0; i < r.width(); ++i) sum += r.Coverage(i, j);
  }
  return sum;
}

double ShoelaceArea(const std::vector<Point2>& p) {
  double twice = 0.0;
  for (size_t k = 0; k < p.size(); ++k) {
    const Point2& a = p[k];
    const Point2& b = p[(k + 1) % p.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return std::abs(twice) / 2.0;
}

bool InsideConvex(const std::vector<Point2>& p, double x, double y) {
  int sign = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const Point2& a = p[k];
    const Point2& b = p[(k + 1) % p.size()];
    const double cross = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
    const int s = cross > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

TEST(CoverageRaster, RectangleCoversExactFractions) {
  CoverageRaster r;
  r.Reset(5, 2, 24, 12);
  // x from 10.3 to 20.6, y from 5.25 to 8.75 (pixel i spans [i - 0.5, i + 0.5]).
  r.AddPolygon({{10.3, 5.25}, {20.6, 5.25}, {20.6, 8.75}, {10.3, 8.75}});
  r.Resolve();
  auto at = [&](int x, int y) { return r.Coverage(x - r.x0(), y - r.y0()); };
  EXPECT_NEAR(at(10, 6), 0.2, 1e-6);
  EXPECT_NEAR(at(15, 6), 1.0, 1e-6);
  EXPECT_NEAR(at(21, 6), 0.1, 1e-6);
  EXPECT_NEAR(at(15, 5), 0.25, 1e-6);
  EXPECT_NEAR(at(15, 9), 0.25, 1e-6);
  EXPECT_NEAR(at(10, 5), 0.05, 1e-6);
  EXPECT_NEAR(at(9, 6), 0.0, 1e-6);
  EXPECT_NEAR(at(15, 10), 0.0, 1e-6);
  EXPECT_NEAR(CoverageSum(r), 10.3 * 3.5, 1e-4);
}

TEST(CoverageRaster, TriangleMatchesDenseSupersampling) {
  const std::vector<Point2> triangle = {{3.2, 1.7}, {17.9, 6.35}, {6.6, 12.15}};
  CoverageRaster r;
  r.Reset(0, 0, 20, 15);
  r.AddPolygon(triangle);
  r.Resolve();
  constexpr int kSub = 64;
  double worst = 0.0;
  for (int y = 0; y < 15; ++y) {
    for (int x = 0; x < 20; ++x) {
      int inside = 0;
      for (int sy = 0; sy < kSub; ++sy) {
        for (int sx = 0; sx < kSub; ++sx) {
          inside += InsideConvex(triangle, x - 0.5 + (sx + 0.5) / kSub, y - 0.5 + (sy + 0.5) / kSub);
        }
      }
      worst = std::max(worst, std::abs(r.Coverage(x, y) - inside / double(kSub * kSub)));
    }
  }
  EXPECT_LT(worst, 0.02);  // the supersampling's own error is about 1/64
  EXPECT_NEAR(CoverageSum(r), ShoelaceArea(triangle), 1e-4);
}

TEST(CoverageRaster, OrientationDoesNotMatterAndAreaIsKept) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(3.0, 9.0);
  std::vector<Point2> polygon;
  for (int k = 0; k < 40; ++k) {  // a star-shaped, non-convex polygon
    const double a = 2.0 * M_PI * k / 40.0;
    const double r = radius(rng);
    polygon.push_back({15.3 + r * std::cos(a), 12.7 + r * std::sin(a)});
  }
  CoverageRaster forward, backward;
  forward.Reset(0, 0, 32, 28);
  backward.Reset(0, 0, 32, 28);
  forward.AddPolygon(polygon);
  backward.AddPolygon(std::vector<Point2>(polygon.rbegin(), polygon.rend()));
  forward.Resolve();
  backward.Resolve();
  for (int y = 0; y < 28; ++y) {
    for (int x = 0; x < 32; ++x) EXPECT_NEAR(forward.Coverage(x, y), backward.Coverage(x, y), 1e-6);
  }
  EXPECT_NEAR(CoverageSum(forward), ShoelaceArea(polygon), 1e-3);
}

TEST(CoverageRaster, VertexOutsideTheGridIsRejected) {
  CoverageRaster r;
  r.Reset(0, 0, 10, 10);
  EXPECT_THROW(r.AddPolygon({{1, 1}, {12, 1}, {1, 5}}), std::invalid_argument);
  EXPECT_THROW(r.Reset(0, 0, 0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::render
