#pragma once
// Draws a fitted lip template on a frame for a person to check: outer contour green,
// inner contour yellow, corners and centre marked; a lost frame gets a red box where the
// mouth was last seen. Anti-aliased, drawn at sub-pixel positions. Given the measures
// reported, a lower lip reported above the template's lower contour (the lip's chroma
// edge over the shadow under it, see template_fitter.cpp) is marked by a white tick
// across the middle, where the reported `lower` puts it.

#include <opencv2/core.hpp>

#include "tracking/lip_template.h"

namespace dvm::tracking {

void DrawTemplate(const LipTemplate& lips, bool ok, cv::Mat* bgr, const MouthMeasures* measures = nullptr);

}  // namespace dvm::tracking
