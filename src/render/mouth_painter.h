#pragma once
// Paints a mouth outline into a BGR frame: lips (shaded, darker toward the seam and the
// corners, a highlight on the lower lip), the dark interior with a tongue toward the lower
// lip (behind a band of shadow, so the lip's inner edge stays visible), and the upper
// teeth, each weighted by its exact area coverage (CoverageRaster), so edges are
// anti-aliased at sub-pixel precision and the drawn edges are the outline's.
//
// The regions nest (teeth ⊂ opening ⊂ outer lips), so a pixel is the mix
//   skin · (1 − c_outer) + lip · (c_outer − c_inner) + interior · (c_inner − c_teeth)
//        + teeth · c_teeth
// with no halo where two edges coincide. Parts outside the frame are skipped.
//
//   dvm::render::MouthPainter painter;
//   painter.Paint(outline, style, dvm::render::MouthColours{}, &frame);
//
// Shading works in the mouth frame of the outline's own corners (see mouth_geometry.h).

#include <vector>

#include "media/video_reader.h"
#include "render/coverage_raster.h"
#include "render/mouth_geometry.h"

namespace dvm::render {

struct Bgr {
  float b = 0.0f, g = 0.0f, r = 0.0f;
};

struct MouthColours {
  Bgr lip{88.0f, 82.0f, 168.0f};
  Bgr interior{32.0f, 24.0f, 52.0f};
  Bgr tongue{70.0f, 62.0f, 140.0f};
  Bgr teeth{196.0f, 210.0f, 222.0f};
};

// Holds the coverage grids between calls, so painting allocates nothing per frame.
class MouthPainter {
 public:
  // `frame` must be BGR. Throws std::invalid_argument otherwise.
  void Paint(const MouthOutline& outline, const MouthStyle& style, const MouthColours& colours,
             media::VideoFrame* frame);

 private:
  CoverageRaster outer_, inner_, teeth_;
  std::vector<MouthProfile> profile_;  // the profile across the mouth, for shading
};

}  // namespace dvm::render
