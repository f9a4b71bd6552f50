#include "model/curve_blender.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/fast_math.h"
#include "model/pinyin.h"
#include "model/synthesis.h"

namespace dvm::model {
namespace {

// Random speech with every inventory viseme, closures, touching phones and pauses of all
// lengths, and a model with c != 1 and unequal decay rates.
Timeline RandomTimeline(unsigned seed, size_t phones) {
  std::mt19937 rng(seed);
  const auto& initials = InitialVisemes();
  const auto& finals = FinalVisemes();
  std::uniform_real_distribution<double> dur(30, 300), pause(5, 2500);
  Timeline t;
  double at = 100;
  for (size_t i = 0; i < phones; ++i) {
    const auto& pool = i % 2 ? finals : initials;
    const double d = dur(rng);
    t.phones.push_back({at, at + d, pool[rng() % pool.size()]});
    at += d;
    if (rng() % 5 == 0) at += pause(rng);
  }
  return t;
}

VisemeModel SkewedModel(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  VisemeModel m = DefaultModel();
  m.exponent_c = 1.17;
  for (auto& [name, entry] : m.visemes) {
    for (auto& [p, d] : entry.parameters) {
      d.alpha *= u(rng);
      d.theta_before *= 0.3 * u(rng);
      d.theta_after *= 0.3 * u(rng);
      d.offset_ms = 20 * (u(rng) - 1.25);
    }
  }
  return m;
}

TEST(CurveBlender, AgreesWithTheReferenceBlender) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Timeline t = RandomTimeline(seed, 120);
    const VisemeModel m = SkewedModel(seed);
    const auto times = RegularTimes(0, TimelineEndMs(t) + 500, 4.0);
    const CompiledUtterance c = CompileUtterance(m, t);
    for (const std::string& parameter : m.parameters) {
      const auto terms = TermsForParameter(m, c.slot_visemes, parameter);
      std::vector<double> curve;
      BlendCurve(c.layout, terms, times, &curve);
      Blender<double> reference(c.layout, terms);
      for (size_t i = 0; i < times.size(); ++i) {
        ASSERT_NEAR(curve[i], reference.At(times[i]), 1e-12)
            << "seed " << seed << " " << parameter << " t = " << times[i];
      }
    }
  }
}

TEST(CurveBlender, RejectsDecreasingTimes) {
  const Timeline t{{}, {{0, 100, "a"}}};
  const VisemeModel m = DefaultModel();
  const CompiledUtterance c = CompileUtterance(m, t);
  std::vector<double> out;
  EXPECT_THROW(BlendCurve(c.layout, TermsForParameter(m, c.slot_visemes, "width"), {10, 5}, &out),
               std::invalid_argument);
}

TEST(FastMath, ExpAndPowMatchTheStandardLibrary) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-700, 700), tau(-3000, 3000), c(0.5, 2.0);
  std::vector<double> v(4096), ref(4096);
  for (size_t i = 0; i < v.size(); ++i) {
    v[i] = x(rng);
    ref[i] = std::exp(v[i]);
  }
  fast::ExpInPlace(v.data(), v.size());
  for (size_t i = 0; i < v.size(); ++i) ASSERT_NEAR(v[i] / ref[i], 1.0, 4e-16) << i;
  for (int i = 0; i < 4096; ++i) {
    const double a = tau(rng), e = c(rng);
    ASSERT_NEAR(fast::PowAbs(a, e) / std::pow(std::fabs(a), e), 1.0, 2e-15);
  }
  EXPECT_EQ(fast::PowAbs(0.0, 1.3), 0.0);
  double below = -800;
  fast::ExpInPlace(&below, 1);
  EXPECT_EQ(below, 0.0);
}

}  // namespace
}  // namespace dvm::model
