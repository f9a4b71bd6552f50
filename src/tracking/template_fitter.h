#pragma once
// Fits the lip template to one frame by maximising its energy.
//
// The frame is resampled into a patch aligned with the template's corner line (bilinear,
// one patch pixel per image pixel up to mouths 120 px wide). In the patch every column
// crosses the contours once, so the region terms are column integrals read from prefix
// sums of the colour scores (LipColourModel), with the scores interpolated linearly
// between pixel centres so the energy is smooth at sub-pixel scale:
//
//   E = Σ_columns [ ∫ s dv  from outer upper to outer lower     (lip-coloured lips)
//                 + ∫ t dv  from inner upper to inner lower     (dark or teeth inside)
//                 + λ_edge (∂s/∂v at the outer contours, ∂t/∂v at the inner, signed) ]
//       − λ_prior Σ_k ((p_k − p_k,previous) / σ_k)²               (temporal prior)
//
// Since s is +1 on lips and −1 on skin, each outer boundary settles where s crosses 0, the
// sub-pixel edge; the interior term vanishes with the opening, so a closed mouth fits an
// opening of exactly 0. The outer and inner parts are searched in turn (coordinate search
// with parabolic steps), the patch is recentred when the fit moved (a patch coarser than
// the frame, for a mouth over 120 px, is then rebuilt at the frame's resolution for the
// gap's search and the refinements, and from 1.5 px a patch pixel for the outer contours'
// too), and the four midpoint heights are finally re-measured from the central columns
// alone, so that a mouth whose curves differ from the template family still reads right
// at its middle. A small opening
// (< 3 px) is read from the interior's dark "mass" across the gap, which blur and
// compression preserve, with a closure threshold below which the lips count as closed; it
// counts as open only where its middle is far darker or brighter than lip, or has lost the
// lips' hue (a closed seam's shadow keeps it).

#include <array>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "tracking/lip_colour_model.h"
#include "tracking/lip_template.h"

namespace dvm::tracking {

struct FitOptions {
  double edge_weight = 0.3;   // λ_edge, per column, relative to the region terms
  double prior_weight = 1.0;  // λ_prior; 0 switches the temporal prior off
  int max_passes = 3;         // patch recentrings per frame
  // Openings whose dark mass is below this read as closed lips (px).
  double closure_threshold_px = 0.6;
  // Corners at the lips' tip, extrapolated from how their thickness grows near it (as a
  // renderer's truth measures them), or, false, where the template's lip colour ends (as
  // 68-point landmark annotations place them: on GRID about 1.3 px narrower).
  bool corner_tips = true;

  bool IsValid(std::string* why) const;
};

// What the caller knows of the mouth from the frames before.
struct FitHints {
  // The mouth's half-width unrounded (0: the template's own). What blur and the teeth do
  // to a gap scales with the face, not with a rounded mouth's width, so a narrow gap is
  // narrow against the larger of the two.
  double rest_half_width_px = 0.0;
  // How far to put each tip (left, right) beyond the template's own corner, instead of
  // this frame's measure of it (FitResult::tip_reach_px).
  std::optional<std::array<double, 2>> tip_reach_px;
  // How far to move the reported lower (the outer lower midpoint's height) towards the
  // corner line, px (≤ 0), instead of this frame's measure of it (FitResult::lower_edge_px).
  std::optional<double> lower_edge_px;
};

struct FitResult {
  LipTemplate lips;
  // Where the next frame's fit starts, what its temporal prior holds and where the colour
  // model learns from: `lips` with the template's own corners rather than the tips (fed
  // back, each frame's reach beyond the lip colour added to the last's), its heights
  // re-expressed about that corner line so every contour stays where it was measured.
  LipTemplate next;
  MouthMeasures measures;
  // This frame's measure of how far each tip (left, right) lies beyond the template's own
  // corner, along the corner line; empty when the tips were not measured.
  std::optional<std::array<double, 2>> tip_reach_px;
  // This frame's measure of how far to move the reported lower up to the lower lip's chroma
  // edge (px along the heights, ≤ 0; the shadow under a lower lip passes for lip by the
  // scores; none of it when the two edges lie within 1 px, see template_fitter.cpp); empty
  // when lip and skin are too alike in chroma to tell.
  std::optional<double> lower_edge_px;
  double confidence = 0.0;  // 0..1: how clearly lips sit inside and skin outside the contours
  int energy_evaluations = 0;
};

class TemplateFitter {
 public:
  explicit TemplateFitter(FitOptions options = {});

  // Fits from `start`; `previous` (may be null) anchors the temporal prior.
  FitResult Fit(const cv::Mat& bgr, const LipColourModel& colours, const LipTemplate& start,
                const LipTemplate* previous, const FitHints& hints = {}) const;

  // Lip, skin and interior pixels of `bgr` as the template divides them (boundaries
  // eroded), for LipColourModel::Learn.
  static ColourSamples SampleColours(const cv::Mat& bgr, const LipTemplate& lips);

 private:
  FitOptions options_;
};

}  // namespace dvm::tracking
