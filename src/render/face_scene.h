#pragma once
// One frame of a synthetic talking mouth, with its truth: a face (a plain skin-coloured
// face region, or a photograph with its own mouth painted out), the drawn mouth, and the
// seeded perturbations of a real camera.
//
// Size. `mouth_width_px` is MW0, the neutral mouth width: a mouth parameter of 1.0 (MW0
// units, as curves from a model are) is that many px at the head's rest scale.
//
// Perturbations, all reproducible from `seed` (the same seeds give the same frames):
//   motion        head translation (±motion_shift_mw · MW0 px), rotation (±motion_turn_deg)
//                 and scale (±motion_scale), each a sum of two slow sinusoids; the face
//                 and the mouth move together;
//   light_drift   global illumination gain 1 ± light_drift with a slight colour shift;
//   blur_sigma_px Gaussian camera blur;
//   noise_sigma   Gaussian sensor noise, grey levels, fresh every frame.
// `speaker_seed` varies the speaker's look a little (skin and lip tones, skin grain, lip
// asymmetry, Cupid's bow, a tilt of the corner line of up to ±1.2°): one speaker, many
// takes, is one speaker_seed with several seeds.
//
// Truth. Every frame's truth is measured on the drawn contour (MeasureMouth), before blur
// and noise: parameters in px, and in MW0 as px / (MW0 · head scale); the mouth centre in
// px and the corner line's angle.
//
//   dvm::render::SceneOptions options;          // 640×480, MW0 = 120 px, plain skin
//   dvm::render::FaceScene scene(options);
//   dvm::media::VideoFrame frame;
//   dvm::render::FrameTruth truth = scene.Render(40.0, {1.0, 0.3, 0.15, 0.3}, &frame);

#include <cstdint>
#include <memory>
#include <string>

#include "media/video_reader.h"
#include "render/mouth_geometry.h"

namespace dvm::render {

// Debian's facedetect sample photo (package facedetect), the face SceneOptions' mouth
// defaults are measured on; tests and benches render on it when it is installed.
inline constexpr const char* kSampleFacePhoto = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";

// The four SPEC parameters in MW0 units.
struct MouthParametersMw {
  double width = 1.0;
  double opening = 0.0;
  double upper = 0.12;
  double lower = 0.14;
};

struct SceneOptions {
  int width_px = 640;
  int height_px = 480;
  double mouth_width_px = 120.0;  // MW0
  // A face photograph (any image libavformat reads) instead of the plain skin region,
  // and where its own mouth is: centre and corner-to-corner width in the photo's px.
  // Negative values take the defaults, measured on Debian's facedetect sample
  // grace_hopper_512x512.jpg: centre at (0.523, 0.511) of the photo's size, width 0.15 of
  // its width.
  std::string face_path;
  double face_mouth_x_px = -1.0;
  double face_mouth_y_px = -1.0;
  double face_mouth_width_px = -1.0;

  bool motion = false;
  double motion_shift_mw = 0.1;
  double motion_turn_deg = 3.0;
  double motion_scale = 0.03;
  double light_drift = 0.0;
  double blur_sigma_px = 0.0;
  double noise_sigma = 0.0;
  std::uint64_t seed = 1;          // perturbations
  std::uint64_t speaker_seed = 1;  // the look

  bool IsValid(std::string* why) const;
};

struct FrameTruth {
  MouthShape shape_px;
  MouthParametersMw shape_mw;
  MouthPose pose;       // measured: corner midpoint and corner-line angle
  double mw0_px = 0.0;  // MW0 at this frame's head scale: shape_px = shape_mw · mw0_px
  bool clamped = false; // the requested shape could not be drawn (see BuildMouthOutline)
};

class FaceScene {
 public:
  // Builds the face; reads and prepares the photograph when one is given. Throws
  // std::invalid_argument for bad options, std::runtime_error when the photo cannot be read.
  explicit FaceScene(const SceneOptions& options);
  ~FaceScene();
  FaceScene(const FaceScene&) = delete;
  FaceScene& operator=(const FaceScene&) = delete;

  // Draws the frame at time_ms with the given mouth into `frame` (resized as needed, BGR)
  // and returns its truth. Frames may be drawn in any order: only the noise depends on
  // the order of calls.
  FrameTruth Render(double time_ms, const MouthParametersMw& mouth, media::VideoFrame* frame);

  const MouthStyle& style() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dvm::render
