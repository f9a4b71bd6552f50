#pragma once
// Draws a fitted lip template on a frame for a person to check: outer contour green,
// inner contour yellow, corners and centre marked; a lost frame gets a red box where the
// mouth was last seen. Anti-aliased, drawn at sub-pixel positions.

#include <opencv2/core.hpp>

#include "tracking/lip_template.h"

namespace dvm::tracking {

void DrawTemplate(const LipTemplate& lips, bool ok, cv::Mat* bgr);

}  // namespace dvm::tracking
