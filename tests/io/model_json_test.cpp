#include "io/model_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "temp_dir.h"

namespace dvm::io {
namespace {

using Json = nlohmann::ordered_json;

std::string ErrorOf(const Json& j) {
  try {
    ParseModel(j.dump(2), "m.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Json DefaultJson() { return Json::parse(FormatModel(model::DefaultModel())); }

TEST(ModelJson, DefaultModelRoundTripsExactly) {
  model::VisemeModel m = model::DefaultModel();
  m.exponent_c = 1.0 / 3.0;
  m.visemes["a"].parameters["width"].theta_before = 0.0123456789012345;
  m.visemes["a"].trained = false;
  testing::TempDir dir;
  WriteModel(dir.File("m.json"), m);
  const model::VisemeModel back = ReadModel(dir.File("m.json"));
  EXPECT_EQ(FormatModel(back), FormatModel(m));
  EXPECT_DOUBLE_EQ(back.exponent_c, 1.0 / 3.0);
  EXPECT_FALSE(back.visemes.at("a").trained);
  EXPECT_TRUE(back.visemes.at("o").trained);
}

TEST(ModelJson, FollowsTheSpecLayout) {
  const Json j = DefaultJson();
  EXPECT_EQ(j["format"], "dvm-model");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["parameters"], Json::parse(R"(["width","opening","upper","lower"])"));
  EXPECT_TRUE(j["silence"]["opening"]["left"].contains("offset_ms"));
  EXPECT_TRUE(j["visemes"]["b"]["opening"].contains("theta_before"));
  EXPECT_EQ(j["closure"][0]["viseme"], "b");
  EXPECT_TRUE(j["closure"][0].contains("C"));
}

TEST(ModelJson, TrainingMetadataIsKeptIncludingUnknownKeys) {
  Json j = DefaultJson();
  j["training"] = Json::parse(R"({"solver": "ceres", "rmse_mw": 0.0123,
      "stages": [{"name": "stage1", "rmse_mw": 0.02, "seconds": 1.5}],
      "corpus": {"recordings": 12, "manifest": "x.tsv"}, "dvm_version": "0.1.0",
      "viseme_rmse_mw": {"a": 0.01}, "lab_note": [1, 2, 3]})");
  const model::VisemeModel m = ParseModel(j.dump(), "m.json");
  ASSERT_TRUE(m.training.has_value());
  EXPECT_EQ(m.training->solver, "ceres");
  EXPECT_EQ(m.training->stages.size(), 1u);
  const Json again = Json::parse(FormatModel(m));
  EXPECT_EQ(again["training"]["lab_note"], Json::parse("[1,2,3]"));
  EXPECT_EQ(again["training"]["corpus"]["recordings"], 12);
  EXPECT_DOUBLE_EQ(again["training"]["viseme_rmse_mw"]["a"].get<double>(), 0.01);
}

TEST(ModelJson, InvalidModelsNameTheKey) {
  Json j = DefaultJson();
  j["silence"].erase("upper");
  EXPECT_EQ(ErrorOf(j), "m.json: silence.upper: missing");

  j = DefaultJson();
  j["visemes"]["a"]["width"]["alpha"] = -1.0;
  EXPECT_EQ(ErrorOf(j), "m.json: visemes.a.width.alpha: must be positive");

  j = DefaultJson();
  j["visemes"]["i"]["upper"]["theta_before"] = 0.0;
  EXPECT_EQ(ErrorOf(j), "m.json: visemes.i.upper.theta_before: must be positive");

  j = DefaultJson();
  j["visemes"]["u"].erase("lower");
  EXPECT_EQ(ErrorOf(j), "m.json: visemes.u.lower: missing");

  j = DefaultJson();
  j["closure"][1]["viseme"] = "bb";
  EXPECT_EQ(ErrorOf(j), "m.json: closure[1].viseme: unknown viseme 'bb'");

  j = DefaultJson();
  j["visemes"]["a"]["width"]["alfa"] = 1.0;
  EXPECT_EQ(ErrorOf(j), "m.json: visemes.a.width.alfa: unknown key");

  j = DefaultJson();
  j["colour"] = "red";
  EXPECT_EQ(ErrorOf(j), "m.json: colour: unknown key");

  j = DefaultJson();
  j["version"] = 2;
  EXPECT_EQ(ErrorOf(j), "m.json: version: unsupported version 2 (this dvm reads version 1)");

  j = DefaultJson();
  j["exponent_c"] = "one";
  EXPECT_EQ(ErrorOf(j), "m.json: model.exponent_c: must be a number");
}

TEST(ModelJson, SyntaxErrorNamesTheLine) {
  try {
    ParseModel("{\n  \"format\": \"dvm-model\",\n  \"version\": 1,,\n}", "m.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("m.json:3: not valid JSON", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace dvm::io
