// models/models_info.json: diameters and the BOP symmetries
// (symmetries_continuous, symmetries_discrete) into ObjectModel::symmetries,
// in metres; every malformed declaration is a BundleError naming the file,
// the obj_id and what is wrong, and no JSON shape escapes as anything else.
#include "exporters/bundle_reader.h"

#include "common/three_objects.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motive {
namespace {

using nlohmann::json;
using testing::ThreeObjects;

const char* const kFile = "models/models_info.json";

std::string ModelsInfoError(const std::string& text) {
  try {
    (void)ParseModelsInfo(text, kFile, ThreeObjects());
  } catch (const BundleError& e) {
    return e.what();
  }
  return "<accepted>";
}

TEST(ModelsInfo, ReadsDiametersAndSymmetriesInMetres) {
  const json info = {
      {"2", {{"diameter", 270.0}, {"symmetries_discrete", {{-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                                            {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 210, 0, 0, 0, 1}}}}},
      {"4", {{"diameter", 120.0}, {"symmetries_continuous", {{{"axis", {0, 0, 2}}, {"offset", {0, 0, 50.5}}}}}}},
      {"13", {{"symmetries_continuous", {{{"axis", {0, 0, 1}}}}}}},
      {"99", {{"symmetries_continuous", "not even an array: another dataset's model"}}}};
  const auto models = ParseModelsInfo(info.dump(), kFile, ThreeObjects());
  ASSERT_EQ(models.size(), 3u);  // obj_id 99 is not in the domain: skipped

  const ModelInfo& box = models.at(2);
  ASSERT_TRUE(box.diameter.has_value());
  EXPECT_NEAR(*box.diameter, 0.27, 1e-12);
  EXPECT_TRUE(box.symmetries.continuous.empty());
  ASSERT_EQ(box.symmetries.discrete.size(), 2u);
  EXPECT_TRUE(box.symmetries.discrete[0].linear().isApprox(
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_TRUE(box.symmetries.discrete[0].translation().isZero(1e-15));
  EXPECT_TRUE(box.symmetries.discrete[1].translation().isApprox(Eigen::Vector3d(0, 0, 0.21), 1e-12));

  const ModelInfo& can = models.at(4);
  ASSERT_EQ(can.symmetries.continuous.size(), 1u);
  EXPECT_TRUE(can.symmetries.continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));  // normalized
  EXPECT_TRUE(can.symmetries.continuous[0].offset.isApprox(Eigen::Vector3d(0, 0, 0.0505), 1e-12));

  const ModelInfo& bowl = models.at(13);
  EXPECT_FALSE(bowl.diameter.has_value());
  ASSERT_EQ(bowl.symmetries.continuous.size(), 1u);
  EXPECT_TRUE(bowl.symmetries.continuous[0].offset.isZero());  // offset optional
}

TEST(ModelsInfo, TheIdentityIsNoSymmetryAndARotationWithinToleranceIsMadeExact) {
  const double e = 4e-4;  // within the 1e-3 a rotation may be off
  const json info = {{"2", {{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                                     {-1 + e, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}}}};
  const auto models = ParseModelsInfo(info.dump(), kFile, ThreeObjects());
  const auto& discrete = models.at(2).symmetries.discrete;
  ASSERT_EQ(discrete.size(), 1u);
  const Eigen::Matrix3d R = discrete[0].linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(ModelsInfo, EveryMalformedDeclarationNamesTheFileTheObjIdAndTheProblem) {
  const std::vector<std::pair<json, std::string>> cases = {
      {{{"13", {{"symmetries_continuous", {{{"axis", {0, 0, 0}}}}}}}},
       "models/models_info.json: obj_id 13: symmetries_continuous[0].axis is zero"},
      {{{"13", {{"symmetries_continuous", {{{"axis", {0, 1}}}}}}}},
       "obj_id 13: symmetries_continuous[0].axis has 2 numbers, expected 3"},
      {{{"13", {{"symmetries_continuous", {{{"axis", {0, "z", 1}}}}}}}},
       "obj_id 13: symmetries_continuous[0].axis[1] must be a number, found string"},
      {{{"13", {{"symmetries_continuous", {{{"offset", {0, 0, 1}}}}}}}},
       "obj_id 13: symmetries_continuous[0]: missing required field \"axis\""},
      {{{"13", {{"symmetries_continuous", {{{"axis", {0, 0, 1}}, {"offset", {0, 0}}}}}}}},
       "obj_id 13: symmetries_continuous[0].offset has 2 numbers, expected 3"},
      {{{"13", {{"symmetries_continuous", {{"axis", {0, 0, 1}}}}}}},
       "obj_id 13: symmetries_continuous must be an array"},
      {{{"13", {{"symmetries_continuous", {1, 2}}}}}, "obj_id 13: symmetries_continuous[0] must be an object"},
      {{{"2", {{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0}}}}}},
       "obj_id 2: symmetries_discrete[0] has 15 numbers, expected 16"},
      {{{"2", {{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                         {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}}}},
       "obj_id 2: symmetries_discrete[1] (its 3×3 part) is not a rotation"},
      {{{"2", {{"symmetries_discrete", {{-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}}}},
       "obj_id 2: symmetries_discrete[0] (its 3×3 part) is a reflection"},
      {{{"2", {{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1e-3, 1}}}}}},
       "obj_id 2: symmetries_discrete[0]: the last row is 0 0 0.001 1, expected 0 0 0 1"},
      {{{"2", {{"symmetries_discrete", "none"}}}}, "obj_id 2: symmetries_discrete must be an array"},
      {{{"2", {{"symmetries_discrete", {{{"matrix", 1}}}}}}},
       "obj_id 2: symmetries_discrete[0] must be an array of 16 numbers, found object"},
      {{{"2", {1, 2, 3}}}, "obj_id 2: expected an object of model info, found array"},
      {{{"2", {{"diameter", -3}}}}, "obj_id 2: diameter must be positive"},
      {{{"two", {{"diameter", 3}}}}, "key \"two\" is not an obj_id"},
      {json::array({1, 2}), "models/models_info.json: expected an object of obj_id → model info, found array"},
  };
  for (const auto& [info, expected] : cases) {
    const std::string error = ModelsInfoError(info.dump());
    EXPECT_NE(error.find(expected), std::string::npos) << "want \"" << expected << "\" in: " << error;
    EXPECT_EQ(error.rfind(kFile, 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(ModelsInfo, AnObjIdBeyondIntIsAnotherDatasetsModelNotNarrowed) {
  // 4294967298 narrowed to int would be obj_id 2, the cracker box.
  const json info = {{"4294967298", {{"symmetries_continuous", {{{"axis", {0, 0, 0}}}}}}}};
  const auto models = ParseModelsInfo(info.dump(), kFile, ThreeObjects());
  EXPECT_TRUE(models.empty());
  // A key with a sign is no obj_id at all.
  EXPECT_THROW((void)ParseModelsInfo(json{{"-2", json::object()}}.dump(), kFile, ThreeObjects()), BundleError);
}

/// Random JSON of every shape, at the places the reader looks.
json RandomJson(std::mt19937_64& rng, int depth) {
  std::uniform_int_distribution<int> kind(0, depth > 3 ? 4 : 7);
  switch (kind(rng)) {
    case 0: return nullptr;
    case 1: return std::uniform_int_distribution<int>(0, 1)(rng) == 1;
    case 2: return std::uniform_real_distribution<double>(-2, 2)(rng);
    case 3: return static_cast<int64_t>(std::uniform_int_distribution<int64_t>(-3, 1LL << 40)(rng));
    case 4: return "x";
    case 5: {
      json a = json::array();
      const int n = std::uniform_int_distribution<int>(0, 17)(rng);
      for (int i = 0; i < n; ++i) a.push_back(RandomJson(rng, depth + 1));
      return a;
    }
    default: {
      static const std::vector<std::string> keys = {"axis", "offset", "symmetries_continuous", "symmetries_discrete",
                                                    "diameter", "2", "13", "4"};
      json o = json::object();
      const int n = std::uniform_int_distribution<int>(0, 4)(rng);
      for (int i = 0; i < n; ++i)
        o[keys[std::uniform_int_distribution<size_t>(0, keys.size() - 1)(rng)]] = RandomJson(rng, depth + 1);
      return o;
    }
  }
}

TEST(ModelsInfo, AnyJsonShapeIsReadOrRefusedWithABundleError) {
  std::mt19937_64 rng(14);
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    json info = json::object();
    for (const char* id : {"2", "13"}) {
      json entry = json::object();
      if (rng() % 2) entry["symmetries_continuous"] = rng() % 3 ? json::array({RandomJson(rng, 2)}) : RandomJson(rng, 1);
      if (rng() % 2) entry["symmetries_discrete"] = rng() % 3 ? json::array({RandomJson(rng, 2)}) : RandomJson(rng, 1);
      if (rng() % 4 == 0) entry = RandomJson(rng, 1);
      info[id] = entry;
    }
    try {
      const auto models = ParseModelsInfo(info.dump(), kFile, ThreeObjects());
      ++accepted;
      for (const auto& [id, model] : models)
        for (const auto& c : model.symmetries.continuous) EXPECT_NEAR(c.axis.norm(), 1.0, 1e-12) << info.dump();
    } catch (const BundleError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << info.dump() << ": " << typeid(e).name() << ": " << e.what();
    }
  }
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace motive
