// Standard errors of learned targets on seeded corpora whose answer is known.
#include "fit/target_uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fit/staged_fitter.h"
#include "io/model_json.h"
#include "synthetic_corpus.h"

namespace dvm::fit {
namespace {

const std::vector<std::string> kFinals = {"a", "o", "e", "i", "u", "v", "er"};

FitResult FitFinals(const model::VisemeModel& reference, int copies, double noise_mw, uint32_t seed) {
  testing::SyntheticOptions synthetic;
  synthetic.seed = seed;
  synthetic.noise_mw = noise_mw;
  const auto recordings =
      testing::MakeSyntheticRecordings(reference, testing::Repeat(testing::FinalLines(), copies), synthetic);
  FitOptions options;
  options.joint = true;
  return FitModel(testing::ToCorpus(recordings, reference.parameters), model::DefaultModel(), options);
}

double MeanError(const FitResult& r) {
  double sum = 0.0;
  int n = 0;
  for (const std::string& v : kFinals) {
    for (double se : r.uncertainty.target_se_mw.at(v)) {
      sum += se;
      ++n;
    }
  }
  return sum / n;
}

// The errors say how far the learned targets are from the truth: across seeds, about 95 %
// lie within two standard errors and about 68 % within one, as they would if the errors
// were right (too large, and nearly all would lie within one). c too: 1.8, 0.01 and 0.09
// of its error off in these three fits.
TEST(TargetStandardErrors, DescribeHowFarNoisyFitsFallFromTheTruth) {
  int within = 0, within_one = 0, total = 0;
  for (uint32_t seed : {3u, 4u, 5u}) {
    const model::VisemeModel reference = testing::ReferenceModel(seed);
    const FitResult r = FitFinals(reference, 3, 0.006, 40 + seed);
    const double c_se = r.uncertainty.exponent_c_se;
    ASSERT_TRUE(std::isfinite(c_se) && c_se > 0.0) << "seed " << seed;
    EXPECT_LE(std::fabs(r.model.exponent_c - reference.exponent_c), 2.5 * c_se)
        << "seed " << seed << ": c " << r.model.exponent_c << " against " << reference.exponent_c
        << ", se " << c_se;
    for (const std::string& v : kFinals) {
      const std::vector<double>& se = r.uncertainty.target_se_mw.at(v);
      for (size_t p = 0; p < reference.parameters.size(); ++p) {
        const std::string& name = reference.parameters[p];
        ASSERT_TRUE(std::isfinite(se[p]) && se[p] > 0.0) << v << "." << name;
        EXPECT_LT(se[p], 0.02) << v << "." << name;
        const double error = r.model.visemes.at(v).parameters.at(name).target -
                             reference.visemes.at(v).parameters.at(name).target;
        within += std::fabs(error) <= 2.0 * se[p];
        within_one += std::fabs(error) <= se[p];
        ++total;
      }
    }
  }
  EXPECT_GE(within, 0.85 * total) << within << " of " << total;
  EXPECT_GE(within_one, 0.5 * total) << within_one << " of " << total;
  EXPECT_LE(within_one, 0.85 * total) << within_one << " of " << total;
}

// Twice the noise, twice the error; four times the recordings, half the error.
TEST(TargetStandardErrors, ScaleWithNoiseAndCorpusSize) {
  const model::VisemeModel reference = testing::ReferenceModel(9);
  const double base = MeanError(FitFinals(reference, 3, 0.003, 90));
  const double noisier = MeanError(FitFinals(reference, 3, 0.006, 90));
  const double larger = MeanError(FitFinals(reference, 12, 0.003, 90));
  EXPECT_NEAR(noisier / base, 2.0, 0.4);
  EXPECT_NEAR(base / larger, 2.0, 0.5);
}

TEST(TargetStandardErrors, AreWrittenWithTheModelAndOnlyForTrainedVisemes) {
  const model::VisemeModel reference = testing::ReferenceModel(7);
  const FitResult r = FitFinals(reference, 2, 0.003, 70);
  EXPECT_EQ(r.uncertainty.target_se_mw.size(), kFinals.size());
  EXPECT_EQ(r.uncertainty.target_se_mw.count("b"), 0u);
  const std::string text = io::FormatModel(r.model);
  EXPECT_NE(text.find("\"target_se_mw\""), std::string::npos);
  const model::VisemeModel back = io::ParseModel(text, "fitted");
  ASSERT_TRUE(back.training.has_value());
  EXPECT_EQ(back.training->extra_json.count("target_se_mw"), 1u);
  EXPECT_EQ(back.training->extra_json.count("exponent_c_se"), 1u);
  EXPECT_EQ(io::FormatModel(back), text);
}

}  // namespace
}  // namespace dvm::fit
