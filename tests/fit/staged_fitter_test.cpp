// The staged learning on small seeded corpora whose answer is known.
#include "fit/staged_fitter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fit/model_evaluation.h"
#include "io/model_json.h"
#include "synthetic_corpus.h"

namespace dvm::fit {
namespace {

double TargetError(const model::VisemeModel& learned, const model::VisemeModel& reference,
                   const std::vector<std::string>& visemes, std::string* worst = nullptr) {
  double max = 0.0;
  for (const std::string& v : visemes) {
    for (const std::string& p : reference.parameters) {
      const double d = std::fabs(learned.visemes.at(v).parameters.at(p).target -
                                 reference.visemes.at(v).parameters.at(p).target);
      if (d > max) {
        max = d;
        if (worst) *worst = v + "." + p;
      }
    }
  }
  return max;
}

// The model file without its wall-clock times, which are the only thing allowed to differ
// between two runs.
std::string WithoutSeconds(model::VisemeModel m) {
  for (model::StageReport& s : m.training->stages) s.seconds = 0.0;
  return io::FormatModel(m);
}

TEST(FitModel, FinalsAloneAreRecoveredAndTheRestStaysUntrained) {
  const model::VisemeModel reference = testing::ReferenceModel(7);
  testing::SyntheticOptions options;
  options.seed = 71;
  const auto training = testing::MakeSyntheticRecordings(reference, testing::Repeat(testing::FinalLines(), 3), options);
  options.seed = 72;
  options.noise_mw = 0.0;
  const auto held = testing::MakeSyntheticRecordings(reference, testing::FinalLines(), options);

  const FitResult r = FitModel(testing::ToCorpus(training, reference.parameters), model::DefaultModel(), {});
  std::string worst;
  EXPECT_LT(TargetError(r.model, reference, {"a", "o", "e", "i", "u", "v", "er"}, &worst), 0.03) << worst;
  EXPECT_LT(testing::TruthRmse(r.model, held), 0.005);
  EXPECT_LT(r.rmse_mw, 0.0045);  // noise 0.003 MW0

  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_EQ(r.stages[0].name, "stage1.finals");
  EXPECT_EQ(r.stages[1].name, "stage1.silence");
  EXPECT_GE(r.rounds, 2);
  EXPECT_EQ(r.trained.size(), 7u);
  EXPECT_FALSE(r.model.visemes.at("b").trained);
  EXPECT_FALSE(r.model.visemes.at("ii").trained);
  EXPECT_TRUE(r.model.visemes.at("a").trained);
  const model::VisemeModel d = model::DefaultModel();
  EXPECT_EQ(r.model.visemes.at("b").parameters.at("opening").target,
            d.visemes.at("b").parameters.at("opening").target);

  ASSERT_TRUE(r.model.training.has_value());
  const model::TrainingInfo& t = *r.model.training;
  EXPECT_EQ(t.solver, "ceres");
  EXPECT_EQ(t.rmse_mw, r.rmse_mw);
  EXPECT_EQ(t.stages.size(), 2u);
  EXPECT_EQ(t.viseme_rmse_mw.size(), 7u);
  EXPECT_NE(t.corpus_json.find("\"recordings\": 21"), std::string::npos) << t.corpus_json;
  EXPECT_FALSE(t.dvm_version.empty());
  // The model file holds all of it and reads back.
  const model::VisemeModel back = io::ParseModel(io::FormatModel(r.model), "fitted");
  EXPECT_FALSE(back.visemes.at("b").trained);
  EXPECT_EQ(back.training->stages[1].name, "stage1.silence");
}

TEST(FitModel, InitialsAndTheApicalVowelLearnInStageTwo) {
  const model::VisemeModel reference = testing::ReferenceModel(21);
  testing::SyntheticOptions options;
  options.seed = 211;
  std::vector<std::string> lines = testing::Repeat(testing::FinalLines(), 2);
  for (const char* s : {"ba1", "bu4", "da1", "du4", "zhi1", "shi4", "ma1", "mu4"}) {
    lines.insert(lines.end(), 3, s);
  }
  const auto training = testing::MakeSyntheticRecordings(reference, lines, options);
  options.seed = 212;
  options.noise_mw = 0.0;
  const auto held = testing::MakeSyntheticRecordings(reference, {"da1", "du4", "zhi1", "shi4", "mu4", "da1 zhi1"}, options);

  FitOptions fit;
  fit.joint = true;
  const FitResult r = FitModel(testing::ToCorpus(training, reference.parameters), model::DefaultModel(), fit);
  ASSERT_EQ(r.stages.size(), 4u);
  EXPECT_EQ(r.stages[2].name, "stage2.initials");
  EXPECT_EQ(r.stages[3].name, "joint");
  EXPECT_LE(r.rmse_mw, r.staged_rmse_mw + 1e-12);  // the joint pass never loses
  EXPECT_TRUE(r.model.visemes.at("ii").trained);   // never alone: learned with zh and sh
  EXPECT_TRUE(r.model.visemes.at("d").trained);
  EXPECT_FALSE(r.model.visemes.at("g").trained);
  std::string worst;
  EXPECT_LT(TargetError(r.model, reference, {"a", "i", "u", "d", "ii", "zh", "sh"}, &worst), 0.03) << worst;
  EXPECT_LT(testing::TruthRmse(r.model, held), 0.005);
  EXPECT_NE(r.model.training->extra_json.count("staged"), 0u);
}

TEST(FitModel, CompoundFinalsTrainTheirVisemes) {
  const model::VisemeModel reference = testing::ReferenceModel(5);
  testing::SyntheticOptions options;
  options.seed = 51;
  const auto training = testing::MakeSyntheticRecordings(
      reference, testing::Repeat({"ai4", "ao3", "ou1", "ya1", "ye3", "wa1", "wo3", "a1"}, 2), options);
  options.seed = 52;
  options.noise_mw = 0.0;
  const auto held = testing::MakeSyntheticRecordings(reference, {"ai2", "ou4", "ya1", "wa3"}, options);
  const FitResult r = FitModel(testing::ToCorpus(training, reference.parameters), model::DefaultModel(), {});
  for (const char* v : {"a", "i", "o", "u", "e"}) EXPECT_TRUE(r.model.visemes.at(v).trained) << v;
  EXPECT_LT(testing::TruthRmse(r.model, held), 0.005);
  EXPECT_LT(TargetError(r.model, reference, {"a", "o"}), 0.03);
}

TEST(FitModel, TheResultDoesNotDependOnTheThreadCount) {
  const model::VisemeModel reference = testing::ReferenceModel(9);
  const auto training = testing::MakeSyntheticRecordings(reference, {"a1", "yi1", "wu3", "ba1", "di4", "gu1"}, {});
  const Corpus corpus = testing::ToCorpus(training, reference.parameters);
  FitOptions options;
  options.joint = true;
  options.max_iterations = 20;
  options.threads = 1;
  const FitResult one = FitModel(corpus, model::DefaultModel(), options);
  options.threads = 3;
  const FitResult three = FitModel(corpus, model::DefaultModel(), options);
  EXPECT_EQ(WithoutSeconds(one.model), WithoutSeconds(three.model));
}

TEST(FitModel, GradientDescentIsTheSameLossFromTheSameStart) {
  const model::VisemeModel reference = testing::ReferenceModel(9);
  const auto training = testing::MakeSyntheticRecordings(reference, {"a1", "yi1", "a4"}, {});
  const Corpus corpus = testing::ToCorpus(training, reference.parameters);
  FitOptions options;
  options.solver = Solver::kGradientDescent;
  options.max_rounds = 2;
  options.gradient_descent.max_iterations = 150;
  const FitResult gd = FitModel(corpus, model::DefaultModel(), options);
  EXPECT_EQ(gd.model.training->solver, "gd");
  options.solver = Solver::kCeres;
  const FitResult ceres = FitModel(corpus, model::DefaultModel(), options);
  // The start model itself, untouched, on the same frames.
  const double start_rmse =
      ModelSquaredError(model::DefaultModel(), CompiledCorpus(corpus, model::DefaultModel()), {0, 1, 2})
          .Rmse();
  EXPECT_LT(gd.rmse_mw, 0.5 * start_rmse);  // the baseline does descend
  EXPECT_LT(ceres.rmse_mw, gd.rmse_mw);
}

TEST(FitModel, RejectsBadOptionsAndEmptyCorpora) {
  FitOptions options;
  options.threads = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos);
  Corpus empty;
  empty.parameters = model::DefaultParameters();
  EXPECT_THROW(FitModel(empty, model::DefaultModel(), {}), std::invalid_argument);
  const auto training = testing::MakeSyntheticRecordings(testing::ReferenceModel(1), {"a1"}, {});
  EXPECT_THROW(FitModel(testing::ToCorpus(training, model::DefaultParameters()), model::DefaultModel(), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace dvm::fit
