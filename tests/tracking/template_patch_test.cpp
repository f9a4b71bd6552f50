#include "tracking/template_patch.h"

#include <gtest/gtest.h>

#include <vector>

namespace dvm::tracking::detail {
namespace {

// The fitter's batched column crossings are the per-column ones, for every curve, with
// and without the shape terms, tilted either way and beyond the corners.
TEST(TemplatePatch, ColumnRowsAgreeWithColumnV) {
  Patch patch;
  patch.cols = 57;
  patch.rows = 40;
  patch.step = 1.25;
  patch.ci = 28.0;
  patch.cj = 17.5;
  cv::RNG rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    Params x{};
    x[kLeftU] = rng.uniform(-30.0, -15.0);
    x[kRightU] = rng.uniform(15.0, 30.0);
    x[kLeftV] = rng.uniform(-3.0, 3.0);
    x[kRightV] = rng.uniform(-3.0, 3.0);
    x[kTopV] = rng.uniform(-12.0, -4.0);
    x[kBottomV] = rng.uniform(4.0, 14.0);
    x[kUpperQ] = rng.uniform(-0.6, 0.24);
    x[kLowerQ] = rng.uniform(-0.6, 0.24);
    x[kBow] = trial % 2 == 0 ? 0.0 : rng.uniform(-0.2, 1.0);
    x[kBlunt] = trial % 3 == 0 ? 0.0 : rng.uniform(0.0, 1.0);
    x[kSkew] = rng.uniform(-0.3, 0.3);
    x[kInnerMid] = rng.uniform(-1.0, 1.0);
    x[kOpening] = rng.uniform(0.0, 8.0);
    x[kInnerHalf] = rng.uniform(8.0, 14.0);
    x[kInnerQ] = rng.uniform(-0.6, 0.24);
    const Geometry g = FromParams(x);
    for (Curve curve : {Curve::kUpper, Curve::kLower, Curve::kInnerUpper, Curve::kInnerLower}) {
      const int first = 2, last = patch.cols - 3;
      std::vector<double> rows(static_cast<size_t>(last - first + 1)), local(rows.size());
      ColumnRows(g, curve, patch, first, last, rows.data(), local.data());
      for (int i = first; i <= last; ++i) {
        double local_u = 0.0;
        const double v = ColumnV(g, curve, patch.U(i), &local_u);
        ASSERT_NEAR(rows[static_cast<size_t>(i - first)], patch.Row(v), 1e-9) << "column " << i;
        ASSERT_NEAR(local[static_cast<size_t>(i - first)], local_u, 1e-9) << "column " << i;
      }
    }
  }
}

}  // namespace
}  // namespace dvm::tracking::detail
