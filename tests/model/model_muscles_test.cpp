// lib/model/model_muscles: a model's muscles as EHTMs, from the source's three
// fields and Table 1, with the overrides file's defaults and per-muscle fields.

#include "model/model_muscles.h"

#include <gtest/gtest.h>

#include "model/osim_reader.h"
#include "muscle/muscle_file.h"
#include "test_support.h"

namespace ehtm {
namespace {

const MultibodyModel& arm26() {
  static const MultibodyModel m =
      readOsim(test::sourcePath("models/opensim/arm26.osim")).model;
  return m;
}

TEST(ModelMuscles, TakeTheSourcesThreeFieldsAndTableOneForTheRest) {
  const std::vector<MuscleParameters> p = ehtmMuscles(arm26(), nlohmann::json(), "none");
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(arm26().muscles[0].name, "TRIlong");
  EXPECT_EQ(muscleParametersToJson(p[0]),
            muscleParametersToJson(withTable1Defaults(798.52, 0.134, 0.143)));
}

TEST(ModelMuscles, OverridesSetDefaultsAndOneMusclesFields) {
  const nlohmann::json o = nlohmann::json::parse(R"({
    "defaults": {"activation": {"model": "zajac"}, "dW_des": 0.4},
    "muscles": {"BRA": {"F_max": 1000, "dW_des": 0.5}}})");
  const std::vector<MuscleParameters> p = ehtmMuscles(arm26(), o, "arm26.ehtm.json");
  for (const MuscleParameters& m : p)
    EXPECT_EQ(m.activation.model, ActivationModel::kZajac);
  EXPECT_EQ(p[0].dW_des, 0.4);
  EXPECT_EQ(p[5].F_max, 1000.0);
  EXPECT_EQ(p[5].dW_des, 0.5);
  EXPECT_EQ(p[5].dF_SEE0, 400.0);  // Eq. 2 from the overridden F_max
}

TEST(ModelMuscles, BadOverridesNameTheFileTheMuscleAndTheField) {
  const auto message = [](const char* text) {
    try {
      ehtmMuscles(arm26(), nlohmann::json::parse(text), "arm26.ehtm.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"muscles": {"SUP": {}}})").find("'SUP' is no muscle of arm26"),
            std::string::npos);
  const std::string range = message(R"({"muscles": {"BRA": {"F_max": -3}}})");
  EXPECT_NE(range.find("arm26.ehtm.json: muscle 'BRA'"), std::string::npos) << range;
  EXPECT_NE(range.find("F_max"), std::string::npos) << range;
  EXPECT_NE(message(R"({"muscle": {}})").find("unknown field 'muscle'"),
            std::string::npos);
  EXPECT_EQ(muscleOverridesPath("a/b/arm26.osim"), "a/b/arm26.ehtm.json");
}

}  // namespace
}  // namespace ehtm
