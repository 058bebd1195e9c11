// ParseSceneCamera's BOP-layout rules (SceneCameraRules, `import --split`):
// im_ids listed sparsely, a static camera listed per image, a moving one
// held between listed frames, and the camera pose the table frame needs.
#include "exporters/bundle_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace motive {
namespace {

const char* const kK = R"("cam_K": [600, 0, 320, 0, 600, 240, 0, 0, 1])";

std::string Entry(double tx) {
  return std::string("{") + kK + R"(, "cam_R_w2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_w2c": [)" +
         std::to_string(tx) + ", 0, 1000]}";
}

std::string RulesError(const std::string& text, int num_frames, const SceneCameraRules& rules) {
  try {
    (void)ParseSceneCamera(text, "test/000001/scene_camera.json", num_frames, rules);
  } catch (const BundleError& e) {
    return e.what();
  }
  return {};
}

SceneCameraRules Sparse(std::vector<bool>* listed = nullptr) {
  SceneCameraRules rules;
  rules.sparse = true;
  rules.listed = listed;
  return rules;
}

TEST(SceneCameraRules, BundleRulesRefuseSparseFrames) {
  const std::string text = R"({"1": )" + Entry(0) + R"(, "3": )" + Entry(0) + "}";
  EXPECT_EQ(RulesError(text, 4, SceneCameraRules()),
            "test/000001/scene_camera.json: frame \"0\" is missing (list frame \"0\" only for a static camera, or every "
            "frame)");
  EXPECT_EQ(RulesError(text, 4, Sparse()), "");
}

TEST(SceneCameraRules, AStaticCameraListedPerImageIsOneCamera) {
  const std::string text = R"({"1": )" + Entry(5) + R"(, "4": )" + Entry(5) + R"(, "7": )" + Entry(5) + "}";
  const DemoCamera camera = ParseSceneCamera(text, "scene_camera.json", 8, Sparse());
  ASSERT_EQ(camera.frames.size(), 1u);
  EXPECT_DOUBLE_EQ(camera.At(0).X_CW.translation().x(), 0.005);
}

TEST(SceneCameraRules, AMovingCameraIsHeldBetweenListedFrames) {
  std::vector<bool> listed;
  const std::string text = R"({"1": )" + Entry(10) + R"(, "3": )" + Entry(30) + "}";
  const DemoCamera camera = ParseSceneCamera(text, "scene_camera.json", 5, Sparse(&listed));
  ASSERT_EQ(camera.frames.size(), 5u);
  const std::vector<double> x = {0.01, 0.01, 0.01, 0.03, 0.03};  // frame 0 has the first listed camera
  for (int f = 0; f < 5; ++f) EXPECT_DOUBLE_EQ(camera.At(f).X_CW.translation().x(), x[f]) << f;
  EXPECT_EQ(listed, (std::vector<bool>{false, true, false, true, false}));
}

TEST(SceneCameraRules, TheTableFrameComesFromTheFileOrFromDemosJson) {
  const std::string bare = R"({"0": {)" + std::string(kK) + R"(}, "1": {)" + kK + "}}";
  EXPECT_EQ(RulesError(bare, 2, Sparse()),
            "test/000001/scene_camera.json: frame \"0\": no cam_R_w2c/cam_t_w2c, so the camera's pose in the table "
            "frame is unknown (give the scene a static camera pose, cam_R_w2c and cam_t_w2c, in demos.json)");
  SceneCameraRules given = Sparse();
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
  X_CW.translation() = Eigen::Vector3d(0.1, 0.2, 1.5);
  given.static_X_CW = X_CW;
  given.static_from = "demos.json: scene \"1\"";
  const DemoCamera camera = ParseSceneCamera(bare, "scene_camera.json", 2, given);
  ASSERT_EQ(camera.frames.size(), 1u);
  EXPECT_TRUE(camera.At(1).X_CW.isApprox(X_CW));
  const std::string own = R"({"0": )" + Entry(0) + R"(, "1": {)" + kK + "}}";
  EXPECT_EQ(RulesError(own, 2, given),
            "test/000001/scene_camera.json: frame \"0\": has cam_R_w2c/cam_t_w2c, and demos.json: scene \"1\" gives "
            "the scene a static camera pose too (give the camera pose in one place)");
  // Half a pose is named as such.
  const std::string half = R"({"0": {)" + std::string(kK) + R"(, "cam_t_w2c": [0, 0, 1000]}})";
  EXPECT_EQ(RulesError(half, 1, Sparse()),
            "test/000001/scene_camera.json: frame \"0\": missing required field \"cam_R_w2c\"");
}

}  // namespace
}  // namespace motive
