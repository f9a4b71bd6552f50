#pragma once
// Internal to dvm_tracking: measurements that refine a fitted template from the columns
// near one part of it (corners, midpoints, a thin gap), and the fit's confidence.

#include <opencv2/core.hpp>

#include "tracking/template_fitter.h"
#include "tracking/template_patch.h"

namespace dvm::tracking::detail {

// Sub-pixel v offset (rows) that best places one contour over the central columns alone.
double RefineCentre(const Patch& patch, const Geometry& g, Curve curve, const FitOptions& options);

// The v shift (rows, down positive) that puts an inner contour's midpoint on the colour
// edge between lip and interior, found from colour alone; false when the edge has too
// little contrast to read. See contour_refinement.cpp.
bool RefineGapEdge(const Patch& patch, const Geometry& g, Curve curve, double* rows_shift);

// The v shift (rows, down positive) that puts the outer lower contour's midpoint on the
// chroma edge between the lower lip and the skin below it; false when the two are too alike
// in chroma to read. See contour_refinement.cpp.
bool LowerLipChromaEdge(const Patch& patch, const Geometry& g, double* rows_shift);

// The v shifts (px, down positive) of the inner upper and lower contours' midpoints that
// fit a blurred model of the central columns' colours across a gap a few px tall; false
// when the gap or the pixels are too few to fit. See contour_refinement.cpp.
bool FitNarrowGap(const Patch& patch, const Geometry& g, double* upper_shift_px, double* lower_shift_px);

// A corner re-measured from the columns near it alone (side = +1 right, −1 left). See
// contour_refinement.cpp for the thickness model.
struct CornerTip {
  cv::Point2d tip;  // in the patch frame (u, v), from the lip/skin scores
  // How much further out (px along the corner line) the tip lies when the columns are read
  // as mixtures of the tip's own lip colour and the skin beyond it (0 when they cannot be).
  double unmixed_extra_px = 0.0;
};
CornerTip RefineCorner(const Patch& patch, const Geometry& g, double side);

// What the central columns show of a gap too thin for the template's contours, in a
// window around the template's seam, or, given `reach_px`, around the line within that
// many px of it (in 0.5 px steps) where the lips' redness falls most.
struct ThinGap {
  double mass_px = 0.0;    // the interior's dark (or bright) mass across the gap, px
  double peak = 0.0;       // the most interior-like level there (0 lip, 1 interior)
  double hue_drop = 0.0;   // the largest fall of redness below the lips' own there, as a share of it
  bool hue_known = false;  // the lips are red enough for hue_drop to say anything
  double hue_mass_px = 0.0;  // that fall of redness integrated across the window, px
};
ThinGap ReadThinGap(const Patch& patch, const Geometry& g, double reach_px = 0.0);

// How clearly lip colour lies inside the outer contour and skin outside it, 0 to 1.
double Confidence(const Patch& patch, const Geometry& g);

}  // namespace dvm::tracking::detail
