// The tracker on `dvm render`'s own faces: the start finds both lips, a wide-open mouth's
// stretched lower lip is measured, a thin gap showing teeth reads open, a narrow gap's
// edges are not read into the lips (nor a rounded mouth's), the corner line splits the
// lips where they meet, a resting mouth reads the same width either side of a syllable,
// a fast-opening 40 px mouth takes in its dark cavity, and frames where the face or mouth is
// not found are tracked backwards from where it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "media/video_reader.h"
#include "render/face_scene.h"
#include "tracking/drawn_mouth.h"
#include "tracking/lip_tracker.h"
#include "tracking/track_video.h"
#include "tracking/video_fixtures.h"

namespace dvm::tracking {
namespace {

// The plain synthetic face around a mouth of MW0 `mw0` px, as the bench frames it.
render::SceneOptions PlainScene(double mw0, double blur_sigma_px) {
  render::SceneOptions scene;
  scene.mouth_width_px = mw0;
  scene.width_px = static_cast<int>(2.4 * mw0) & ~1;
  scene.height_px = static_cast<int>(1.8 * mw0) & ~1;
  scene.blur_sigma_px = blur_sigma_px;
  return scene;
}

// PlainScene with speaker `speaker`'s look and noise of 2 grey levels.
render::SceneOptions SpeakerScene(double mw0, double blur_sigma_px, std::uint64_t speaker) {
  render::SceneOptions scene = PlainScene(mw0, blur_sigma_px);
  scene.speaker_seed = speaker;
  scene.noise_sigma = 2.0;
  return scene;
}

// Tracker options searching the mouth around where the renderer put it.
TrackerOptions AroundTheMouth(const render::FrameTruth& truth, double mw0) {
  TrackerOptions options;
  options.roi = testing::MouthRoi({truth.pose.centre_x_px, truth.pose.centre_y_px}, mw0);
  return options;
}

cv::Mat Image(media::VideoFrame& frame) { return cv::Mat(frame.height, frame.width, CV_8UC3, frame.pixels.data()); }

// `frames` through H.264 (CRF 23) and `dvm track` as a user runs it (the face found by the
// cascade), with `hold_bytes` for the frames held while the mouth is not found (0: the default).
TrackVideoResult TrackThroughH264(const std::vector<cv::Mat>& frames, size_t hold_bytes = 0) {
  testing::ScratchDir dir;
  TrackVideoOptions options;
  options.input = (dir.path() / "clip.mp4").string();
  testing::WriteVideo(options.input, frames, 23);
  if (hold_bytes > 0) options.hold_bytes = hold_bytes;
  return TrackVideo(options);
}

// The photo face at 320×240 around a 60 px mouth, noise of 2 grey levels: the sample
// corpus' framing (dvm render-corpus --face … --mouth-width-px 60 --noise 2).
render::SceneOptions PhotoScene(double blur_sigma_px) {
  render::SceneOptions scene;
  scene.face_path = render::kSampleFacePhoto;
  scene.mouth_width_px = 60.0;
  scene.width_px = 320;
  scene.height_px = 240;
  scene.blur_sigma_px = blur_sigma_px;
  scene.noise_sigma = 2.0;
  return scene;
}

// The tests on `dvm render`'s photo face (the sample corpus' face), skipped where the
// photo's package is not installed.
class RenderedPhotoFace : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(render::kSampleFacePhoto)) {
      GTEST_SKIP() << "no face photo " << render::kSampleFacePhoto << " (package facedetect)";
    }
  }
};

// The share f of the way from the resting mouth to `shape`.
render::MouthParametersMw FromRest(const render::MouthParametersMw& shape, double f) {
  const render::MouthParametersMw rest{1.0, 0.0, 0.13, 0.15};
  return {rest.width + f * (shape.width - rest.width), rest.opening + f * (shape.opening - rest.opening),
          rest.upper + f * (shape.upper - rest.upper), rest.lower + f * (shape.lower - rest.lower)};
}

// On a 160 px mouth the reddest few per cent of the region are the lower lip's: a lip
// blob of those alone (speaker 122's upper lip, in shadow, fell out of it) started a fit
// that converged to a mouth without its upper lip, at 0.3 confidence, and stayed there.
TEST(TrackerStart, FindsBothLipsOfClosedRenderedMouths) {
  for (const double mw0 : {100.0, 160.0}) {
    for (std::uint64_t speaker = 120; speaker < 126; ++speaker) {
      render::SceneOptions scene = PlainScene(mw0, 1.0);
      scene.speaker_seed = speaker;
      render::FaceScene face(scene);
      media::VideoFrame frame;
      const render::FrameTruth truth = face.Render(0.0, {1.0, 0.0, 0.12, 0.14}, &frame);
      LipTracker tracker(AroundTheMouth(truth, mw0));
      const MouthObservation seen = tracker.Track(Image(frame));
      ASSERT_TRUE(seen.ok) << "MW0 " << mw0 << " speaker " << speaker;
      EXPECT_NEAR(seen.measures.upper_px, truth.shape_px.upper_px, 1.5) << "MW0 " << mw0 << " speaker " << speaker;
      EXPECT_NEAR(seen.measures.lower_px, truth.shape_px.lower_px, 1.5) << "MW0 " << mw0 << " speaker " << speaker;
      EXPECT_NEAR(seen.measures.width_px, truth.shape_px.width_px, 2.0) << "MW0 " << mw0 << " speaker " << speaker;
      EXPECT_EQ(seen.measures.opening_px, 0.0) << "MW0 " << mw0 << " speaker " << speaker;
      EXPECT_GT(seen.confidence, 0.6) << "MW0 " << mw0 << " speaker " << speaker;
    }
  }
}

// The largest opening error (px) once a mouth opened from closed to `open` (MW0 units)
// over 8 frames is held there.
double WideOpenError(double mw0, const render::MouthParametersMw& open) {
  render::SceneOptions scene = PlainScene(mw0, 0.6);
  scene.noise_sigma = 2.0;
  render::FaceScene face(scene);
  media::VideoFrame frame;
  std::optional<LipTracker> tracker;
  double worst = 0.0;
  for (int k = 0; k < 16; ++k) {
    const double f = std::clamp((k - 2) / 8.0, 0.0, 1.0);
    const render::FrameTruth truth = face.Render(
        40.0 * k,
        {1.0 + f * (open.width - 1.0), f * open.opening, 0.13 + f * (open.upper - 0.13),
         0.15 + f * (open.lower - 0.15)},
        &frame);
    if (!tracker) tracker.emplace(AroundTheMouth(truth, mw0));
    const MouthObservation seen = tracker->Track(Image(frame));
    EXPECT_TRUE(seen.ok) << "MW0 " << mw0 << " frame " << k;
    // Its chin near the frame's bottom, the mouth is still scored (ContoursInFrame).
    EXPECT_GT(seen.confidence, 0.5) << "MW0 " << mw0 << " frame " << k;
    if (f == 1.0) worst = std::max(worst, std::abs(seen.measures.opening_px - truth.shape_px.opening_px));
  }
  return worst;
}

// The first frame runs the search for the mouth and says so; the frames fitted from it do
// not (TrackVideo keeps their work apart: the 5 ms live budget is a fitted frame's).
TEST(RenderedMouth, OnlyTheFirstFrameSearchesForTheMouth) {
  render::FaceScene face(PlainScene(60.0, 0.6));
  media::VideoFrame frame;
  std::optional<LipTracker> tracker;
  for (int k = 0; k < 6; ++k) {
    const render::FrameTruth truth = face.Render(40.0 * k, {1.0, 0.1 * (k % 3), 0.13, 0.15}, &frame);
    if (!tracker) tracker.emplace(AroundTheMouth(truth, 60.0));
    const MouthObservation seen = tracker->Track(Image(frame));
    EXPECT_TRUE(seen.ok) << "frame " << k;
    EXPECT_EQ(seen.searched, k == 0) << "frame " << k;
  }
}

// The sample corpus' "a": the jaw wide open stretches the lower lip to 3.5 px of its
// 25 px outer height at 60 px; the inner contour had been kept 0.2 of the outer height
// from the outer one, and the opening read 1.9 px small. Stretched further (a reference
// model whose "a" has upper 0.16 and lower 0.39 about an opening of 0.5), both lips are
// drawn at the renderer's thinnest, 0.025 of the width (1.5 px at 60 px); a limit of 0.08
// of the half-width read that opening 1.8 px small at 60 px and 2.3 px at 100. Opened that
// wide, the lower lip comes within 2 × its height of the frame's bottom, where the fit's
// confidence had been 0 however right the fit (the patch's margins, not the contours,
// were asked to lie in the frame).
TEST(RenderedMouth, WideOpenMouthsStretchedLowerLipIsMeasured) {
  for (const double mw0 : {60.0, 100.0}) {
    EXPECT_LT(WideOpenError(mw0, {0.95, 0.5, 0.18, 0.42}), 0.03 * mw0) << "MW0 " << mw0;
    EXPECT_LT(WideOpenError(mw0, {1.0, 0.5, 0.16, 0.39}), 1.2) << "MW0 " << mw0 << ", thinnest lips";
  }
}

// A mouth opening in one frame from closed to a gap of 2.3–2.6 px shows the upper teeth,
// shaded by the lip above them to about the lip's own brightness: no darker or brighter
// than lip by half the contrast, so the darkness test alone read it as closed lips (the
// largest opening errors of the bench's 100 px renders; here 4 of these 16 speakers). Its
// teeth are far less red than lip, which shading is not. The closed frames before it must
// still read closed.
TEST(RenderedMouth, ThinGapShowingTeethReadsOpen) {
  const double mw0 = 100.0;
  for (std::uint64_t speaker = 120; speaker < 136; ++speaker) {
    render::FaceScene face(SpeakerScene(mw0, 1.0, speaker));
    media::VideoFrame frame;
    std::optional<LipTracker> tracker;
    for (int k = 0; k < 5; ++k) {
      const double opening = k < 4 ? 0.0 : 0.025;
      const render::FrameTruth truth = face.Render(40.0 * k, {1.0, opening, 0.12, 0.14}, &frame);
      if (!tracker) tracker.emplace(AroundTheMouth(truth, mw0));
      const MouthObservation seen = tracker->Track(Image(frame));
      ASSERT_TRUE(seen.ok) << "speaker " << speaker << " frame " << k;
      EXPECT_NEAR(seen.measures.opening_px, truth.shape_px.opening_px, 1.0)
          << "speaker " << speaker << " frame " << k;
    }
  }
}

// Gaps of 4–8 px show the upper teeth, the dark below them and lips shaded towards the
// gap, all blurred together. The scores and the colour-edge read put the lower edge 1–2 px
// into the lower lip: openings read 1.4–2.0 px too wide at 100 px (blur 1.0) and 1.1–2.2
// px at 160 px (blur 1.2), the largest errors of the bench's moving renders. Fitted as one
// blurred model of the whole gap, they read within a few tenths of a px.
TEST(RenderedMouth, NarrowGapIsMeasuredAcrossTheWholeGap) {
  struct Case {
    double mw0, blur, opening_mw;
  };
  for (const Case& c : {Case{100, 1.0, 0.04}, Case{100, 1.0, 0.05}, Case{100, 1.0, 0.065}, Case{160, 1.2, 0.03},
                        Case{160, 1.2, 0.04}, Case{160, 1.2, 0.05}}) {
    double signed_sum = 0.0, absolute_sum = 0.0;
    int count = 0;
    for (std::uint64_t speaker = 120; speaker < 126; ++speaker) {
      render::FaceScene face(SpeakerScene(c.mw0, c.blur, speaker));
      media::VideoFrame frame;
      std::optional<LipTracker> tracker;
      for (int k = 0; k < 7; ++k) {
        const double f = std::min(1.0, k / 4.0);
        const render::FrameTruth truth = face.Render(40.0 * k, {1.0, f * c.opening_mw, 0.13, 0.16}, &frame);
        if (!tracker) tracker.emplace(AroundTheMouth(truth, c.mw0));
        const MouthObservation seen = tracker->Track(Image(frame));
        ASSERT_TRUE(seen.ok) << "MW0 " << c.mw0 << " speaker " << speaker << " frame " << k;
        if (k < 5) continue;
        const double error = seen.measures.opening_px - truth.shape_px.opening_px;
        signed_sum += error;
        absolute_sum += std::abs(error);
        ++count;
      }
    }
    EXPECT_LT(std::abs(signed_sum / count), 0.5) << "MW0 " << c.mw0 << ", opening " << c.opening_mw << " MW0";
    EXPECT_LT(absolute_sum / count, 0.6) << "MW0 " << c.mw0 << ", opening " << c.opening_mw << " MW0";
  }
}

// Renders `shapes` in turn (40 ms apart) on speaker `speaker`'s plain face around a mouth of
// MW0 `mw0` (blur 1 px, noise 2) and tracks them, from a tracker started on the first;
// `check(k, truth, seen)` looks at each frame, which must be tracked.
template <typename Check>
void TrackRenderedShapes(double mw0, std::uint64_t speaker, const std::vector<render::MouthParametersMw>& shapes,
                         const Check& check) {
  render::FaceScene face(SpeakerScene(mw0, 1.0, speaker));
  media::VideoFrame frame;
  std::optional<LipTracker> tracker;
  for (size_t k = 0; k < shapes.size(); ++k) {
    const render::FrameTruth truth = face.Render(40.0 * static_cast<double>(k), shapes[k], &frame);
    if (!tracker) tracker.emplace(AroundTheMouth(truth, mw0));
    const MouthObservation seen = tracker->Track(Image(frame));
    ASSERT_TRUE(seen.ok) << "speaker " << speaker << " frame " << k;
    check(static_cast<int>(k), truth, seen);
  }
}

// Mouths over 120 px wide are searched on a patch coarser than the frame (2.5 px a patch
// pixel at 300 px), where a 5 px gap is two rows and the corners' tip model had too few
// columns to run: this 5.4 px gap read 6.6–6.7 px and the width 2.6 px narrow. The gap and
// the corners are now measured at the frame's own resolution.
TEST(RenderedMouth, LargeMouthsGapAndCornersAreMeasuredAtFullResolution) {
  // Closed for 3 frames, then a gap of 0.018 MW0 (5.4 px).
  std::vector<render::MouthParametersMw> shapes(3, {1.0, 0.0, 0.13, 0.16});
  shapes.resize(8, {1.0, 0.018, 0.13, 0.16});
  for (std::uint64_t speaker = 120; speaker < 123; ++speaker) {
    TrackRenderedShapes(300.0, speaker, shapes,
                        [speaker](int k, const render::FrameTruth& truth, const MouthObservation& seen) {
                          if (k < 4) return;
                          EXPECT_NEAR(seen.measures.opening_px, truth.shape_px.opening_px, 0.8)
                              << "speaker " << speaker << " frame " << k;
                          EXPECT_NEAR(seen.measures.width_px, truth.shape_px.width_px, 1.2)
                              << "speaker " << speaker << " frame " << k;
                        });
  }
}

// What blur hides beyond a tip is the same number of px at any size; what the lips' shape
// does there grows with the mouth. Averaged over the frames, a 300 px mouth's tip reach
// lagged behind a spread that followed a rounding: still 4.3–6.4 px narrow two to four
// frames after it. Past 200 px each frame's own reach is used, and the corners are
// searched again at the frame's resolution: within 2.0 px two frames after, 1.3 four
// frames after (the search still catches up over a few frames).
TEST(RenderedMouth, LargeMouthsWidthFollowsASpreadAfterARounding) {
  // Resting for 4 frames, rounded by frame 7, held, spread again by frame 11, held.
  std::vector<render::MouthParametersMw> shapes;
  for (int k = 0; k < 16; ++k) {
    const double f = k < 4 ? 0.0 : k < 7 ? (k - 3) / 3.0 : k < 9 ? 1.0 : k < 11 ? (11 - k) / 2.0 : 0.0;
    shapes.push_back(FromRest({0.65, 0.04, 0.15, 0.18}, f));
  }
  for (std::uint64_t speaker = 120; speaker < 123; ++speaker) {
    TrackRenderedShapes(300.0, speaker, shapes,
                        [speaker](int k, const render::FrameTruth& truth, const MouthObservation& seen) {
                          if (k < 13) return;
                          EXPECT_NEAR(seen.measures.width_px, truth.shape_px.width_px, k < 15 ? 2.5 : 1.5)
                              << "speaker " << speaker << " frame " << k;
                        });
  }
}

// The corner line splits the outer height into upper and lower. On the photo face at 60 px
// (the sample corpus' framing) the shaded upper lip scores less lip-like than the lower one,
// and the tips' v, then taken from each column's cover-weighted centroid, put the line
// 0.1–1.1 px low on open vowels (0.49 on average over these five): the upper read that much
// too large (the learned "u" upper was 0.036 MW0 off). Halfway between the ½-cover
// crossings, it is within 0.27 px on each. (The lower edge of "o" itself reads 0.5 px out
// either way.)
// A close-up's face runs off the frame (here its forehead, above the top edge), and the
// cascade's windows must hold the whole face: on the photo face at 640×360 with a 100 px
// mouth and head motion it found no face on 9 of these 16 frames (0–4 among them), and
// `dvm track` on such a render began its track on frame 15. (At 1920×1080 with a 300 px
// mouth the frames held until then passed the 64 MB of TrackVideoOptions::hold_bytes, and
// the first 5 stayed lost.) FindFace tries a frame again with its edges replicated outwards.
TEST_F(RenderedPhotoFace, FindsTheFaceOfACloseUpThatRunsOffTheFrame) {
  render::SceneOptions scene = PhotoScene(0.0);
  scene.mouth_width_px = 100.0;
  scene.width_px = 640;
  scene.height_px = 360;
  scene.noise_sigma = 0.0;
  scene.motion = true;
  render::FaceScene face(scene);
  MouthFinder finder;
  for (int k = 0; k < 16; ++k) {
    media::VideoFrame frame;
    const render::FrameTruth truth = face.Render(40.0 * k, {1.0, 0.0, 0.13, 0.15}, &frame);
    cv::Mat gray;
    cv::cvtColor(Image(frame), gray, cv::COLOR_BGR2GRAY);
    const std::optional<cv::Rect> found = finder.FindFace(gray);
    ASSERT_TRUE(found) << "frame " << k;
    const cv::Rect mouth = MouthFinder::MouthRegion(*found, gray.size());
    EXPECT_TRUE(mouth.contains(cv::Point(static_cast<int>(truth.pose.centre_x_px),
                                         static_cast<int>(truth.pose.centre_y_px))))
        << "frame " << k << ": mouth region " << mouth << ", mouth at (" << truth.pose.centre_x_px << ", "
        << truth.pose.centre_y_px << ")";
  }
}

TEST_F(RenderedPhotoFace, CornerLineSplitsTheLipsOnThePhotoFace) {
  constexpr double kMw0 = 60.0;
  struct Vowel {
    const char* name;
    render::MouthParametersMw shape;
  };
  // The sample reference model's targets for a, o, u, e and i.
  const Vowel vowels[] = {{"a", {0.95, 0.5, 0.18, 0.42}}, {"o", {0.7, 0.33, 0.17, 0.32}},
                          {"u", {0.6, 0.08, 0.16, 0.2}},  {"e", {0.98, 0.25, 0.15, 0.28}},
                          {"i", {1.1, 0.08, 0.12, 0.18}}};
  double line_sum = 0.0, upper_sum = 0.0;
  int count = 0;
  for (const Vowel& vowel : vowels) {
    render::FaceScene face(PhotoScene(0.6));
    media::VideoFrame frame;
    std::optional<LipTracker> tracker;
    double line = 0.0, upper = 0.0;
    int held = 0;
    for (int k = 0; k < 12; ++k) {
      const double f = std::clamp((k - 2) / 6.0, 0.0, 1.0);
      const render::FrameTruth truth = face.Render(40.0 * k, FromRest(vowel.shape, f), &frame);
      if (!tracker) tracker.emplace(AroundTheMouth(truth, kMw0));
      const MouthObservation seen = tracker->Track(Image(frame));
      ASSERT_TRUE(seen.ok) << vowel.name << " frame " << k;
      if (f < 1.0) continue;
      // How far below the truth's corner line the tracked one passes through its centre.
      const double nx = -std::sin(truth.pose.angle_rad), ny = std::cos(truth.pose.angle_rad);
      line += (seen.lips.centre_x_px - truth.pose.centre_x_px) * nx +
              (seen.lips.centre_y_px - truth.pose.centre_y_px) * ny;
      upper += seen.measures.upper_px - truth.shape_px.upper_px;
      ++held;
    }
    line /= held;
    upper /= held;
    EXPECT_LT(std::abs(line), 0.4) << vowel.name;
    EXPECT_LT(std::abs(upper), 0.5) << vowel.name;
    line_sum += line;
    upper_sum += upper;
    ++count;
  }
  EXPECT_LT(std::abs(line_sum / count), 0.2);
  EXPECT_LT(std::abs(upper_sum / count), 0.2);
}

// A rounded mouth's gap: "u" and "ü" narrow the mouth to 0.6 of its width, but leave the
// teeth and the blur as they were, so a gap of 3.5–8 px is as narrow as on the unrounded
// mouth. Judged against the rounded width (0.12 of it: 4.3 px at 60 px), it took the
// colour-edge read, which put the lower edge into the lower lip: the sample corpus' "ü"
// read 5.2 px for 3.5, and its "l" opening was learned 0.033 MW0 large. Judged against
// the widest width seen since the start, the whole-gap model measures it (within 0.3 px
// on average here).
TEST(RenderedMouth, RoundedMouthsNarrowGapIsMeasuredAcrossTheWholeGap) {
  struct Case {
    double mw0;
    render::MouthParametersMw shape;
  };
  // The sample reference model's "u" and "ü", and a "u" opened a little further.
  const Case cases[] = {{60, {0.6, 0.08, 0.16, 0.2}},   {60, {0.64, 0.06, 0.15, 0.18}},
                        {100, {0.6, 0.08, 0.16, 0.2}},  {100, {0.64, 0.06, 0.15, 0.18}},
                        {100, {0.6, 0.1, 0.16, 0.2}}};
  for (const Case& c : cases) {
    double signed_sum = 0.0;
    int count = 0;
    for (std::uint64_t speaker = 120; speaker < 124; ++speaker) {
      render::FaceScene face(SpeakerScene(c.mw0, 0.6, speaker));
      media::VideoFrame frame;
      std::optional<LipTracker> tracker;
      for (int k = 0; k < 12; ++k) {
        const double f = std::clamp((k - 2) / 6.0, 0.0, 1.0);
        const render::FrameTruth truth = face.Render(40.0 * k, FromRest(c.shape, f), &frame);
        if (!tracker) tracker.emplace(AroundTheMouth(truth, c.mw0));
        const MouthObservation seen = tracker->Track(Image(frame));
        ASSERT_TRUE(seen.ok) << "MW0 " << c.mw0 << " speaker " << speaker << " frame " << k;
        if (f < 1.0) continue;
        signed_sum += seen.measures.opening_px - truth.shape_px.opening_px;
        ++count;
      }
    }
    // 0.45–0.88 px large on the first three, judged against the rounded width.
    EXPECT_LT(std::abs(signed_sum / count), 0.4) << "MW0 " << c.mw0 << " width " << c.shape.width << " opening "
                                                 << c.shape.opening;
  }
}

// A resting mouth reads the same width before a syllable as after it. Each frame's own
// measure of how far the tips reach beyond the lip colour follows the template's state:
// on the photo face at 60 px through H.264 (the sample corpus' framing) the rests after
// these six vowels read 0.2–1.4 px off the rest before them (0.79 on average), and over
// the corpus such differences taught the fitter a "d" 0.045 MW0 narrow. The reach kept as
// a property of camera and face, adapted over the track, leaves 0.07–0.88 (0.57): what
// remains is the template's own, which comes back from a rounded vowel narrow.
TEST_F(RenderedPhotoFace, RestingWidthIsTheSameBeforeAndAfterASyllable) {
  constexpr double kMw0 = 60.0;
  // The sample reference model's a, o, u, e, i and ü.
  const render::MouthParametersMw vowels[] = {{0.95, 0.5, 0.18, 0.42}, {0.7, 0.33, 0.17, 0.32},
                                              {0.6, 0.08, 0.16, 0.2},  {0.98, 0.25, 0.15, 0.28},
                                              {1.1, 0.08, 0.12, 0.18}, {0.64, 0.06, 0.15, 0.18}};
  testing::ScratchDir dir;
  double change_sum = 0.0;
  for (const render::MouthParametersMw& vowel : vowels) {
    render::FaceScene face(PhotoScene(0.0));
    media::VideoFrame frame;
    std::vector<cv::Mat> frames;
    std::vector<render::FrameTruth> truths;
    for (int k = 0; k < 26; ++k) {
      // Rest, 5 frames to the vowel, held 3, 5 back, rest.
      const double f = k < 5 ? 0.0 : k < 10 ? (k - 4) / 5.0 : k < 13 ? 1.0 : k < 18 ? (18 - k) / 5.0 : 0.0;
      truths.push_back(face.Render(40.0 * k, FromRest(vowel, f), &frame));
      frames.push_back(Image(frame).clone());
    }
    const std::string video = (dir.path() / "syllable.mp4").string();
    testing::WriteVideo(video, frames, 23);
    LipTracker tracker(AroundTheMouth(truths[0], kMw0));
    auto source = media::OpenFrameSource(video, {});
    double before = 0.0, after = 0.0;
    int before_n = 0, after_n = 0;
    for (size_t k = 0; source->Next(&frame); ++k) {
      ASSERT_LT(k, truths.size());
      const MouthObservation seen = tracker.Track(Image(frame));
      ASSERT_TRUE(seen.ok) << "frame " << k;
      const double error = seen.measures.width_px - truths[k].shape_px.width_px;
      if (k < 5) {
        before += error;
        ++before_n;
      } else if (k >= 19) {
        after += error;
        ++after_n;
      }
    }
    ASSERT_GT(before_n, 0);
    ASSERT_GT(after_n, 0);
    const double change = std::abs(after / after_n - before / before_n);
    EXPECT_LT(change, 1.0) << "vowel width " << vowel.width << " opening " << vowel.opening;
    change_sum += change;
  }
  EXPECT_LT(change_sum / std::size(vowels), 0.65);
}

// A 40 px mouth on the photo face (GRID's size) opening fast from rest to "a": its dark
// cavity's colour scored as skin, so the outer contour stopped at the teeth and frames of
// 14–17 px open read 3–4 (bench/landmarks/calibrate.py's still case, frames 8–10).
TEST_F(RenderedPhotoFace, FastOpeningFortyPixelMouthTakesInItsCavity) {
  render::SceneOptions scene = PhotoScene(0.6);
  scene.mouth_width_px = 40.0;
  scene.width_px = 360;
  scene.height_px = 288;
  render::FaceScene face(scene);
  media::VideoFrame frame;
  std::vector<cv::Mat> frames;
  std::vector<render::FrameTruth> truths;
  // dvm render's "ba1" from its built-in model, as calibrate.py renders it (MW0 units).
  const render::MouthParametersMw shapes[] = {
      {1.000, 0.000, 0.120, 0.140},
      {1.000, 0.000, 0.120, 0.140},
      {1.000, 0.000, 0.120, 0.140},
      {1.000, 0.001, 0.120, 0.140},
      {0.999, 0.004, 0.121, 0.143},
      {0.992, 0.007, 0.122, 0.150},
      {0.981, 0.004, 0.123, 0.152},
      {0.972, 0.180, 0.144, 0.252},
      {0.957, 0.378, 0.170, 0.375},
      {0.953, 0.421, 0.176, 0.402},
      {0.961, 0.347, 0.166, 0.356},
      {0.982, 0.165, 0.142, 0.243},
      {0.996, 0.040, 0.125, 0.165},
      {0.999, 0.007, 0.121, 0.144},
      {1.000, 0.001, 0.120, 0.141},
      {1.000, 0.000, 0.120, 0.140},
  };
  for (size_t k = 0; k < std::size(shapes); ++k) {
    truths.push_back(face.Render(40.0 * k, shapes[k], &frame));
    frames.push_back(Image(frame).clone());
  }
  const TrackVideoResult result = TrackThroughH264(frames);
  ASSERT_EQ(result.track.frames.size(), truths.size());
  int wide_open = 0;
  for (size_t k = 0; k < truths.size(); ++k) {
    const io::TrackFrame& row = result.track.frames[k];
    ASSERT_TRUE(row.ok) << "frame " << k;
    if (truths[k].shape_px.opening_px < 10.0) continue;
    ++wide_open;
    // Before: 3.1–5.0 px open, 27.6–31.3 px wide; now within 0.3 and 1.7 px.
    EXPECT_NEAR(row.values[1], truths[k].shape_px.opening_px, 1.0) << "frame " << k;
    EXPECT_NEAR(row.values[0], truths[k].shape_px.width_px, 2.5) << "frame " << k;
  }
  EXPECT_EQ(wide_open, 3);
}

// GRID's size on the photo face, as bench_tracking renders it (its drawn-mouth sequence in
// MW0 units, still), eight speakers: the lips' last 1.5–2 px towards each corner show only
// in luma once H.264 has halved the chroma, and read by the lip/skin scores alone the width
// came out 0.7–2.0 px narrow on these speakers, 1.35 px MAE on average. Unmixing colours at
// the tips (RefineCorner) reads them: 0.71–1.48, 0.90 on average (over speakers 11–26:
// 1.42 → 0.92, four still above 1 px).
TEST_F(RenderedPhotoFace, FortyPixelMouthsMeetTheWidthTarget) {
  double pooled = 0.0;
  constexpr unsigned kFirst = 11, kLast = 18;
  for (unsigned seed = kFirst; seed <= kLast; ++seed) {
    render::SceneOptions scene = PhotoScene(0.6);
    scene.mouth_width_px = 40.0;
    scene.seed = seed;
    scene.speaker_seed = seed + 100;
    render::FaceScene face(scene);
    std::vector<double> widths;
    std::vector<cv::Mat> frames;
    media::VideoFrame frame;
    for (const testing::DrawnMouth& m : testing::MouthSequence(150, 1.0, cv::Point2d(0, 0), seed)) {
      const render::MouthParametersMw shape{m.width_px, m.opening_px, m.upper_px, m.lower_px};
      widths.push_back(face.Render(40.0 * static_cast<double>(frames.size()), shape, &frame).shape_px.width_px);
      frames.push_back(Image(frame).clone());
    }
    const TrackVideoResult result = TrackThroughH264(frames);
    ASSERT_EQ(result.track.frames.size(), widths.size());
    double error_sum = 0.0;
    for (size_t k = 0; k < widths.size(); ++k) {
      ASSERT_TRUE(result.track.frames[k].ok) << "speaker " << seed << ", frame " << k;
      error_sum += std::abs(result.track.frames[k].values[0] - widths[k]);
    }
    const double mae = error_sum / static_cast<double>(widths.size());
    EXPECT_LE(mae, 1.6) << "speaker " << seed;
    pooled += mae / (kLast - kFirst + 1);
  }
  EXPECT_LE(pooled, 1.0);
}

// The photo face speaking "a a a", 40 frames, with `hide` deciding which frames have their
// eyes (everything above half-way from the nose's tip to the mouth) or their mouth covered.
struct CoveredClip {
  std::vector<render::FrameTruth> truths;
  TrackVideoResult result;
};
enum class Cover { kNone, kEyes, kMouth };
CoveredClip TrackCovered(const std::function<Cover(int)>& hide, size_t hold_frames = 1000) {
  render::FaceScene face(PhotoScene(0.6));
  media::VideoFrame frame;
  std::vector<cv::Mat> frames;
  CoveredClip clip;
  for (int k = 0; k < 40; ++k) {
    const double f = std::clamp(1.0 - std::abs(k % 13 - 6) / 6.0, 0.0, 1.0);
    clip.truths.push_back(face.Render(40.0 * k, FromRest({0.95, 0.5, 0.18, 0.42}, f), &frame));
    const render::FrameTruth& truth = clip.truths.back();
    cv::Mat image = Image(frame).clone();
    const int nose = static_cast<int>(truth.pose.centre_y_px - 0.5 * truth.mw0_px);
    if (hide(k) == Cover::kEyes) {
      cv::rectangle(image, cv::Rect(0, 0, image.cols, nose), cv::Scalar(40, 40, 40), cv::FILLED);
    } else if (hide(k) == Cover::kMouth) {
      cv::rectangle(image, cv::Rect(0, nose, image.cols, image.rows - nose), cv::Scalar(40, 40, 40), cv::FILLED);
    }
    frames.push_back(image);
  }
  clip.result = TrackThroughH264(frames, hold_frames * frames.front().total() * 3);
  return clip;
}

// Frames where the mouth is not found are tracked backwards from where it is: here the
// eyes are hidden for the first 8 frames, so the cascade finds no face there (without the
// backward pass the first 10 went out lost: the search is every 5th frame).
TEST_F(RenderedPhotoFace, FramesBeforeTheFaceIsFoundAreTrackedBackwards) {
  const CoveredClip clip = TrackCovered([](int k) { return k < 8 ? Cover::kEyes : Cover::kNone; });
  ASSERT_EQ(clip.result.track.frames.size(), clip.truths.size());
  EXPECT_EQ(clip.result.lost_frames, 0);
  EXPECT_EQ(clip.result.backward_frames, 10);
  for (size_t k = 0; k < clip.truths.size(); ++k) {
    const io::TrackFrame& row = clip.result.track.frames[k];
    EXPECT_EQ(row.frame, static_cast<long>(k));
    ASSERT_TRUE(row.ok) << "frame " << k;
    EXPECT_NEAR(row.values[0], clip.truths[k].shape_px.width_px, 2.0) << "frame " << k;
    EXPECT_NEAR(row.values[1], clip.truths[k].shape_px.opening_px, 1.0) << "frame " << k;
  }
}

// No more frames are held than hold_bytes allows: with room for 3, the first 7 of the 10
// frames before the face is found go out lost, in order, and the last 3 are tracked.
TEST_F(RenderedPhotoFace, FramesHeldWhileTheFaceIsNotFoundAreBounded) {
  const CoveredClip clip = TrackCovered([](int k) { return k < 8 ? Cover::kEyes : Cover::kNone; }, 3);
  ASSERT_EQ(clip.result.track.frames.size(), clip.truths.size());
  EXPECT_EQ(clip.result.lost_frames, 7);
  EXPECT_EQ(clip.result.backward_frames, 3);
  for (size_t k = 0; k < clip.truths.size(); ++k) {
    EXPECT_EQ(clip.result.track.frames[k].frame, static_cast<long>(k));
    EXPECT_EQ(clip.result.track.frames[k].ok, k >= 7) << "frame " << k;
  }
}

// After a loss too, but the backward pass stops at its first poor fit: the mouth covered
// on frames 8–19 stays lost, and every frame from its return on is tracked. (Widths within
// 2.5 px: this clip's slightly rounded frames read up to 1.95 px wide before the loss and
// 2.1 after it, on frame 37; the accuracy targets are checked elsewhere.)
TEST_F(RenderedPhotoFace, FramesAfterALossAreTrackedBackwardsToIt) {
  const CoveredClip clip =
      TrackCovered([](int k) { return k >= 8 && k < 20 ? Cover::kMouth : Cover::kNone; });
  ASSERT_EQ(clip.result.track.frames.size(), clip.truths.size());
  for (size_t k = 0; k < clip.truths.size(); ++k) {
    const io::TrackFrame& row = clip.result.track.frames[k];
    if (k >= 8 && k < 20) {
      EXPECT_FALSE(row.ok) << "covered frame " << k;
      continue;
    }
    ASSERT_TRUE(row.ok) << "frame " << k;
    EXPECT_NEAR(row.values[0], clip.truths[k].shape_px.width_px, 2.5) << "frame " << k;
    EXPECT_NEAR(row.values[1], clip.truths[k].shape_px.opening_px, 1.0) << "frame " << k;
  }
}

}  // namespace
}  // namespace dvm::tracking
