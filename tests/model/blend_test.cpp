#include <gtest/gtest.h>

#include <cmath>

#include "model/synthesis.h"
#include "test_model_builders.h"

namespace dvm::model {
namespace {

using testing::HandModel;
using testing::Synth1;

// Silence 0–200, a 200–400 (centre 300), silence to 600.
Timeline SingleA() { return {{}, {{0, 200, "sil"}, {200, 400, "a"}, {400, 600, "sil"}}}; }

TEST(Blend, SingleVisemeBetweenSilencesFollowsEquation5) {
  const VisemeModel m = HandModel();
  // At the centre: D_a = 1, D_L = e^{-0.02·160}, D_R = e^{-0.02·160}.
  const double dl = std::exp(-0.02 * 160), dr = dl;
  EXPECT_NEAR(Synth1(m, SingleA(), 300), 0.45 / (1 + dl + dr), 1e-12);
  // At t = 250: τ_a = 50 (before the peak), τ_L = 140 − 250 = −110 (after its centre),
  // τ_R = 460 − 250 = 210 (before its centre).
  const double da = std::exp(-0.03 * 50);
  const double dl2 = std::exp(-0.02 * 110), dr2 = std::exp(-0.02 * 210);
  EXPECT_NEAR(Synth1(m, SingleA(), 250), 0.45 * da / (da + dl2 + dr2), 1e-12);
  // Long before the onset the left silence grows: τ_L = 140 − 0 = 140 > 0, D_L = e^{+2.8}.
  const double da0 = std::exp(-0.03 * 300), dl0 = std::exp(0.02 * 140), dr0 = std::exp(-0.02 * 460);
  EXPECT_NEAR(Synth1(m, SingleA(), 0), 0.45 * da0 / (da0 + dl0 + dr0), 1e-12);
}

TEST(Blend, ConsonantVowelSyllableBlendsBothWithClosure) {
  VisemeModel m = HandModel();
  // b 200–260 (centre 230), a 260–460 (centre 360); no closure rule yet.
  const Timeline t{{}, {{200, 260, "b"}, {260, 460, "a"}}};
  const double t_ms = 300;
  const double db = std::exp(-0.05 * 70);          // after b's peak
  const double da = std::exp(-0.03 * 60);          // before a's peak
  const double dl = std::exp(-0.02 * (300 - 140));  // after the left centre
  const double dr = std::exp(-0.02 * (520 - 300));  // before the right centre
  EXPECT_NEAR(Synth1(m, t, t_ms), (0.45 * da) / (db + da + dl + dr), 1e-12);

  // With b designated on opening (C 30, W 40), at t = 250 (|τ| = 20 < W, after the peak):
  m.closure.push_back({"b", "opening", 30.0, 40.0});
  const double u = 1 - 20.0 / 40.0;
  const double da2 = std::exp(-0.03 * 110), dl2 = std::exp(-0.02 * 110), dr2 = std::exp(-0.02 * 270);
  const double others = da2 + dl2 + dr2;
  const double d0 = std::exp(-0.05 * 40);
  const double db2 = d0 + (30.0 * others - d0) * u;
  EXPECT_NEAR(Synth1(m, t, 250), (0.45 * da2) / (db2 + others), 1e-12);
}

TEST(Blend, ShortPauseOpensPartlyLongPauseReturnsToRest) {
  const VisemeModel m = HandModel();
  // Two 80 ms a's with a pause between them; the value at the middle of the pause.
  auto pause_mid_value = [&](double pause_ms) {
    const Timeline t{{}, {{0, 80, "a"}, {80 + pause_ms, 160 + pause_ms, "a"}}};
    return Synth1(m, t, 80 + pause_ms / 2);
  };
  const double touching = pause_mid_value(0.0);
  const double short_pause = pause_mid_value(20.0);
  const double medium_pause = pause_mid_value(200.0);
  const double long_pause = pause_mid_value(2000.0);
  // Touching phones have no pause term: phones at 40 ms, silences e^{-0.02·140}.
  EXPECT_NEAR(touching, 0.45 / (1 + std::exp(-1.6)), 1e-12);
  // 20 ms pause, t = 90: phones at 50 ms; the pause is min(D_R, D_L) = e^{-0.02·50};
  // leading and trailing silence e^{-0.02·150}.
  const double dp = 2 * std::exp(-0.03 * 50);
  EXPECT_NEAR(short_pause, 0.45 * dp / (dp + std::exp(-1.0) + 2 * std::exp(-3.0)), 1e-12);
  EXPECT_GT(short_pause, 0.5 * touching);  // a short pause only partly returns to rest
  EXPECT_LT(medium_pause, short_pause);
  EXPECT_LT(long_pause, medium_pause);
  EXPECT_NEAR(long_pause, 0.0, 1e-9);      // a long one comes all the way back
}

TEST(Blend, BilabialPeakWeightIsRatioOverOnePlusRatioWhateverTheNeighbours) {
  VisemeModel m = HandModel();
  m.closure.push_back({"b", "opening", 30.0, 40.0});
  for (const char* neighbour : {"a", "i"}) {
    for (double b_ms : {30.0, 60.0, 120.0}) {
      const Timeline t{{}, {{0, 150, neighbour}, {150, 150 + b_ms, "b"}, {150 + b_ms, 400, neighbour}}};
      const double peak = 150 + b_ms / 2;
      const double target_n = m.visemes.at(neighbour).parameters.at("opening").target;
      std::vector<TermWeight> weights;
      const CompiledUtterance c = CompileUtterance(m, t);
      const auto terms = TermsForParameter(m, c.slot_visemes, "opening");
      Blender<double> blend(c.layout, terms);
      const double value = blend.At(peak, &weights);
      double b_weight = 0;
      for (const auto& w : weights) {
        if (w.id.kind == TermKind::kPhone && w.id.index == 1) b_weight = w.weight;
      }
      EXPECT_NEAR(b_weight, 30.0 / 31.0, 1e-12) << neighbour << " " << b_ms;
      // b's target is 0, so what is left is the neighbours' and silence's share.
      EXPECT_LE(value, target_n / 31.0 + 1e-12);
    }
  }
}

TEST(Blend, ClosureDominanceIsContinuousAtTheWindowEdge) {
  VisemeModel m = HandModel();
  m.closure.push_back({"b", "opening", 30.0, 40.0});
  const Timeline t{{}, {{0, 200, "a"}, {200, 260, "b"}, {260, 460, "a"}}};
  const double peak = 230;
  for (double side : {-1.0, 1.0}) {
    const double edge = peak + side * 40.0;
    const double inside = Synth1(m, t, edge - side * 1e-7);
    const double outside = Synth1(m, t, edge + side * 1e-7);
    EXPECT_NEAR(inside, outside, 1e-7) << "side " << side;
  }
}

TEST(Blend, LongPausesAndHugeExponentsStayFinite) {
  VisemeModel m = HandModel();
  m.exponent_c = 1.3;
  m.visemes["a"].parameters["opening"].theta_before = 5.0;
  m.visemes["a"].parameters["opening"].theta_after = 5.0;
  // Ten minutes of pause between two syllables: θ|τ|^c reaches 0.02 · 600000^1.3 ≈ 6e5.
  const Timeline t{{}, {{0, 200, "a"}, {600200, 600400, "a"}}};
  const auto curves = Synthesize(m, t, RegularTimes(-5000, 610000, 997));
  for (double v : curves.values[0]) {
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_GE(v, -1e-12);
    EXPECT_LE(v, 0.45 + 1e-12);
  }
  EXPECT_NEAR(Synth1(m, t, 300100), 0.0, 1e-12);  // the middle of the pause is at rest
}

TEST(Blend, PruningChangesNothingThatDoubleCanSee) {
  VisemeModel m = HandModel();
  m.exponent_c = 1.15;
  m.closure.push_back({"b", "opening", 25.0, 50.0});
  Timeline t;
  double at = 100;
  const char* seq[] = {"b", "a", "i", "a", "b", "i", "a", "a", "b"};
  for (int k = 0; k < 40; ++k) {
    const double d = 60 + 17 * (k % 5);
    t.phones.push_back({at, at + d, seq[k % 9]});
    at += d + (k % 7 == 6 ? 150 : 0);
  }
  const auto times = RegularTimes(0, at + 200, 3.3);
  const auto pruned = Synthesize(m, t, times);
  BlendOptions exhaustive;
  exhaustive.prune_nats = 1e300;
  const auto full = Synthesize(m, t, times, exhaustive);
  for (size_t i = 0; i < times.size(); ++i) {
    ASSERT_NEAR(pruned.values[0][i], full.values[0][i], 1e-13) << "t = " << times[i];
  }
}

TEST(Blend, OrderOfQueriesDoesNotMatter) {
  const VisemeModel m = HandModel();
  const Timeline t{{}, {{100, 160, "b"}, {160, 400, "a"}, {700, 800, "i"}}};
  const CompiledUtterance c = CompileUtterance(m, t);
  const auto terms = TermsForParameter(m, c.slot_visemes, "opening");
  Blender<double> forward(c.layout, terms), backward(c.layout, terms);
  std::vector<double> times = RegularTimes(0, 900, 7);
  std::vector<double> f, b(times.size());
  for (double x : times) f.push_back(forward.At(x));
  for (size_t i = times.size(); i-- > 0;) b[i] = backward.At(times[i]);
  for (size_t i = 0; i < times.size(); ++i) EXPECT_DOUBLE_EQ(f[i], b[i]);
}

TEST(Blend, EmptyTimelineGivesRest) {
  const VisemeModel m = HandModel();
  EXPECT_DOUBLE_EQ(Synth1(m, Timeline{}, 100), 0.0);
  EXPECT_DOUBLE_EQ(Synth1(m, Timeline{{}, {{0, 500, "sil"}}}, 100), 0.0);
}

}  // namespace
}  // namespace dvm::model
