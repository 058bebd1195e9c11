#include "render/scene_renderer.h"

#include "render/render_test_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <thread>

namespace motive {
namespace {

using ::testing::HasSubstr;

constexpr int kSceneWidth = 640;
constexpr int kSceneHeight = 480;

TriangleMesh CentredBox(const Eigen::Vector3d& size) { return test::BoxMesh(size, -0.5); }

// OpenCV camera at `eye` looking at `target`, world z up.
CameraFrame LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  Eigen::Matrix3d K;
  K << 610.0, 0.0, 318.4, 0.0, 600.0, 243.7, 0.0, 0.0, 1.0;
  return test::LookAt(eye, target, K);
}

// Independent of the renderer: pixel = K · X_CW · p, as cv::projectPoints.
cv::Point2f Project(const CameraFrame& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d uvw = camera.K * (camera.X_CW.rotation() * p_W + camera.X_CW.translation());
  return cv::Point2f(static_cast<float>(uvw.x() / uvw.z()), static_cast<float>(uvw.y() / uvw.z()));
}

Domain OneBoxDomain(int obj_id, const Eigen::Vector3d& size) {
  Domain domain;
  domain.name = "test";
  domain.table_min = Eigen::Vector2d(-0.5, -0.5);
  domain.table_max = Eigen::Vector2d(0.5, 0.5);
  ObjectModel box;
  box.name = "box";
  box.obj_id = obj_id;
  box.mesh = CentredBox(size);
  domain.objects.push_back(box);
  return domain;
}

cv::Vec3b At(const cv::Mat& image, const cv::Point2f& pixel) {
  return image.at<cv::Vec3b>(cvRound(pixel.y), cvRound(pixel.x));
}

// Cosine between two BGR colours: 1 when one is the other scaled.
double ColourCosine(const cv::Vec3b& a, const cv::Scalar& b) {
  const Eigen::Vector3d x(a[0], a[1], a[2]), y(b[0], b[1], b[2]);
  return x.dot(y) / (x.norm() * y.norm());
}

const Eigen::Vector3d kBoxSize(0.16, 0.10, 0.22);

Eigen::Isometry3d BoxPose() {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = (Eigen::AngleAxisd(0.45, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.02, -0.01, 0.11);
  return X_WO;
}

CameraFrame ObliqueCamera() { return LookAt({0.55, -0.45, 0.45}, {0.0, 0.0, 0.08}); }

TEST(SceneRendererTest, SilhouetteOfABoxIsWhereItsProjectedCornersSay) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.objects.push_back({1, BoxPose(), cv::Scalar(255, 255, 255), 1.0});
  const cv::Mat image = renderer.Render(camera, scene);
  ASSERT_EQ(image.type(), CV_8UC3);
  ASSERT_EQ(image.cols, kSceneWidth);
  ASSERT_EQ(image.rows, kSceneHeight);

  cv::Mat gray, mask;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  cv::threshold(gray, mask, 40, 255, cv::THRESH_BINARY);

  std::vector<cv::Point2f> corners;
  for (const auto& v : domain.objects[0].mesh.vertices) corners.push_back(Project(camera, BoxPose() * v));
  std::vector<cv::Point2f> outline;
  cv::convexHull(corners, outline);

  float min_u = 1e9f, max_u = -1e9f, min_v = 1e9f, max_v = -1e9f;
  for (const auto& c : corners) {
    min_u = std::min(min_u, c.x), max_u = std::max(max_u, c.x);
    min_v = std::min(min_v, c.y), max_v = std::max(max_v, c.y);
  }
  std::vector<cv::Point> lit;
  cv::findNonZero(mask, lit);
  ASSERT_FALSE(lit.empty()) << "nothing was drawn";
  const cv::Rect box = cv::boundingRect(lit);
  EXPECT_NEAR(box.x, min_u, 2.0);
  EXPECT_NEAR(box.x + box.width - 1, max_u, 2.0);
  EXPECT_NEAR(box.y, min_v, 2.0);
  EXPECT_NEAR(box.y + box.height - 1, max_v, 2.0);

  // Every pixel more than 2 px inside the projected outline is drawn, and
  // none more than 2 px outside it.
  int missing = 0, extra = 0;
  for (int v = 0; v < kSceneHeight; ++v)
    for (int u = 0; u < kSceneWidth; ++u) {
      const double signed_distance =
          cv::pointPolygonTest(outline, cv::Point2f(static_cast<float>(u), static_cast<float>(v)), true);
      const bool drawn = mask.at<uchar>(v, u) != 0;
      if (signed_distance > 2.0 && !drawn) ++missing;
      if (signed_distance < -2.0 && drawn) ++extra;
    }
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(extra, 0);
}

TEST(SceneRendererTest, ProjectToPixelMatchesTheCameraModel) {
  const CameraFrame camera = ObliqueCamera();
  const Eigen::Vector3d p_W(0.03, 0.02, 0.1);
  const auto pixel = ProjectToPixel(camera, p_W);
  ASSERT_TRUE(pixel.has_value());
  const cv::Point2f expected = Project(camera, p_W);
  EXPECT_NEAR(pixel->x(), expected.x, 1e-4);
  EXPECT_NEAR(pixel->y(), expected.y, 1e-4);
  // Behind the camera: no pixel.
  const Eigen::Vector3d behind = camera.X_CW.inverse() * Eigen::Vector3d(0.0, 0.0, -1.0);
  EXPECT_FALSE(ProjectToPixel(camera, behind).has_value());
}

TEST(SceneRendererTest, ObjectsAreDrawnInTheirPaletteColour) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(5, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.objects.push_back({5, BoxPose()});
  const cv::Mat image = renderer.Render(camera, scene);
  const cv::Vec3b centre = At(image, Project(camera, BoxPose().translation()));
  EXPECT_GT(ColourCosine(centre, ObjectColor(5)), 0.99) << centre;
  EXPECT_NE(ObjectColor(5), ObjectColor(6));
}

TEST(SceneRendererTest, TableAndRegionsAreDrawnBelowTheObjects) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  Domain domain = OneBoxDomain(1, kBoxSize);
  domain.regions.push_back({"storage", {{0.1, 0.1}, {0.4, 0.1}, {0.4, 0.4}, {0.1, 0.4}}});
  domain.regions.push_back({"stove_left", {{-0.4, 0.1}, {-0.1, 0.1}, {-0.25, 0.4}}});
  const CameraFrame camera = LookAt({0.0, -0.9, 1.2}, {0.0, 0.0, 0.0});
  RenderScene scene;
  scene.domain = &domain;
  scene.clear_color = cv::Scalar(0, 0, 0);
  const cv::Mat image = renderer.Render(camera, scene);

  const cv::Vec3b storage = At(image, Project(camera, {0.25, 0.25, 0.0}));
  const cv::Vec3b stove = At(image, Project(camera, {-0.25, 0.2, 0.0}));
  const cv::Vec3b table = At(image, Project(camera, {0.25, -0.3, 0.0}));
  EXPECT_GT(ColourCosine(storage, RegionColor("storage")), 0.995) << storage;
  EXPECT_GT(ColourCosine(stove, RegionColor("stove_left")), 0.995) << stove;
  EXPECT_GT(ColourCosine(table, cv::Scalar(165, 190, 210)), 0.995) << table;
  EXPECT_EQ(At(image, Project(camera, {0.0, 0.9, 0.0})), cv::Vec3b(0, 0, 0)) << "beyond the table";
}

TEST(SceneRendererTest, NonConvexRegionWithARepeatedClosingPointIsFilledExactly) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  Domain domain = OneBoxDomain(1, kBoxSize);
  // An L: the square [-0.4, 0.4]² without its top-right quarter, starting
  // where a triangle fan would cover the notch.
  domain.regions.push_back({"workspace",
                            {{0.4, 0.0}, {0.0, 0.0}, {0.0, 0.4}, {-0.4, 0.4}, {-0.4, -0.4}, {0.4, -0.4}, {0.4, 0.0}}});
  const CameraFrame camera = LookAt({0.0, -0.9, 1.2}, {0.0, 0.0, 0.0});
  RenderScene scene;
  scene.domain = &domain;
  const cv::Mat image = renderer.Render(camera, scene);
  for (const Eigen::Vector3d& inside : {Eigen::Vector3d(-0.2, 0.2, 0), Eigen::Vector3d(0.2, -0.2, 0), Eigen::Vector3d(-0.2, -0.2, 0)})
    EXPECT_GT(ColourCosine(At(image, Project(camera, inside)), RegionColor("workspace")), 0.995) << inside.transpose();
  const cv::Vec3b notch = At(image, Project(camera, {0.2, 0.2, 0.0}));
  EXPECT_GT(ColourCosine(notch, cv::Scalar(165, 190, 210)), 0.995) << "the notch is table: " << notch;
}

TEST(SceneRendererTest, MeshWithAnOutOfRangeIndexIsAnError) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  TranslucentMesh hull;
  hull.mesh_W = CentredBox(kBoxSize);
  hull.mesh_W.triangles.emplace_back(0, 1, 8);
  RenderScene scene;
  scene.hulls.push_back(hull);
  EXPECT_THROW(renderer.Render(ObliqueCamera(), scene), RenderError);
}

TEST(SceneRendererTest, TranslucentHullBlendsWithWhatIsBehindIt) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const CameraFrame camera = ObliqueCamera();
  TranslucentMesh hull;
  hull.mesh_W = CentredBox(kBoxSize);
  for (auto& v : hull.mesh_W.vertices) v = BoxPose() * v;
  hull.color = cv::Scalar(230, 0, 0);  // blue
  hull.alpha = 0.4;
  RenderScene scene;
  scene.clear_color = cv::Scalar(0, 0, 200);  // red
  scene.hulls.push_back(hull);
  const cv::Mat image = renderer.Render(camera, scene);

  const cv::Vec3b inside = At(image, Project(camera, BoxPose().translation()));
  EXPECT_GT(inside[0], 30) << "the hull's colour is missing: " << inside;
  EXPECT_LT(inside[0], 230) << inside;
  EXPECT_GT(inside[2], 30) << "the background does not show through: " << inside;
  EXPECT_LT(inside[2], 190) << inside;
  EXPECT_EQ(image.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 0, 200));
}

// Over a transparent background the render is the scene's premultiplied
// colour and coverage: laid over a background colour it is what Render
// draws over that colour, and an opaque object covers wholly.
TEST(SceneRendererTest, PremultipliedRenderIsWhatIsLaidOverTheBackground) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  TranslucentMesh hull;
  hull.mesh_W = CentredBox(kBoxSize);
  for (auto& v : hull.mesh_W.vertices) v = BoxPose() * v;
  hull.color = cv::Scalar(230, 40, 0);
  hull.alpha = 0.4;
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.draw_regions = false;
  scene.clear_color = cv::Scalar(30, 90, 200);
  scene.hulls.push_back(hull);
  const cv::Mat over_colour = renderer.Render(camera, scene);
  cv::Mat layer;
  renderer.RenderPremultiplied(camera, scene, layer);
  ASSERT_EQ(layer.type(), CV_8UC4);
  ASSERT_EQ(layer.size(), over_colour.size());
  EXPECT_EQ(layer.at<cv::Vec4b>(2, 2), cv::Vec4b(0, 0, 0, 0));
  const cv::Point2f centre = Project(camera, BoxPose().translation());
  const cv::Vec4b covered = layer.at<cv::Vec4b>(cvRound(centre.y), cvRound(centre.x));
  EXPECT_GT(covered[3], 0.4 * 255 - 3) << covered;  // two faces of 0.4 each: 0.64
  EXPECT_LT(covered[3], 0.7 * 255) << covered;
  double worst = 0;
  for (int y = 0; y < layer.rows; ++y)
    for (int x = 0; x < layer.cols; ++x) {
      const cv::Vec4b q = layer.at<cv::Vec4b>(y, x);
      for (int c = 0; c < 3; ++c) {
        EXPECT_LE(q[c], q[3]) << "not premultiplied at " << x << "," << y;
        const double composited = scene.clear_color[c] * (1 - q[3] / 255.0) + q[c];
        worst = std::max(worst, std::abs(composited - over_colour.at<cv::Vec3b>(y, x)[c]));
      }
    }
  EXPECT_LE(worst, 2.0);

  scene.hulls.clear();
  scene.objects.push_back({1, BoxPose(), cv::Scalar(0, 0, 255), 1.0});
  renderer.RenderPremultiplied(camera, scene, layer);
  EXPECT_EQ(layer.at<cv::Vec4b>(cvRound(centre.y), cvRound(centre.x))[3], 255);
}

TEST(SceneRendererTest, TranslucentObjectLetsTheBackgroundThrough) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.clear_color = cv::Scalar(0, 200, 0);
  scene.objects.push_back({1, BoxPose(), cv::Scalar(0, 0, 255), 0.5});
  const cv::Vec3b inside = At(renderer.Render(camera, scene), Project(camera, BoxPose().translation()));
  EXPECT_GT(inside[1], 30) << inside;
  EXPECT_GT(inside[2], 30) << inside;
}

cv::Mat Pattern(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(u % 256), static_cast<uchar>(v % 256),
                                            static_cast<uchar>((3 * u + 7 * v) % 256));
  return image;
}

TEST(SceneRendererTest, BackgroundImageShowsWhereNothingIsDrawn) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  const cv::Mat background = Pattern(kSceneWidth, kSceneHeight);
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.background = &background;
  scene.objects.push_back({1, BoxPose()});
  const cv::Mat image = renderer.Render(camera, scene);

  cv::Mat difference;
  cv::absdiff(image, background, difference);
  cv::Mat changed;
  cv::cvtColor(difference, changed, cv::COLOR_BGR2GRAY);
  // The object changed pixels in its silhouette only: the image corners
  // and first and last rows (orientation) are the background, exactly.
  EXPECT_EQ(cv::countNonZero(changed.row(0)), 0);
  EXPECT_EQ(cv::countNonZero(changed.row(kSceneHeight - 1)), 0);
  EXPECT_EQ(cv::countNonZero(changed.col(0)), 0);
  const cv::Vec3b centre = At(image, Project(camera, BoxPose().translation()));
  EXPECT_GT(ColourCosine(centre, ObjectColor(1)), 0.99) << "the object is drawn over the background";
  const int object_pixels = cv::countNonZero(changed);
  EXPECT_GT(object_pixels, 1000);
  EXPECT_LT(object_pixels, kSceneWidth * kSceneHeight / 4);
}

TEST(SceneRendererTest, BackgroundOfAnotherSizeIsStretched) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  cv::Mat background(kSceneHeight / 2, kSceneWidth / 2, CV_8UC3, cv::Scalar(10, 20, 30));
  background.rowRange(0, kSceneHeight / 4).setTo(cv::Scalar(200, 100, 50));  // top half
  RenderScene scene;
  scene.background = &background;
  const cv::Mat image = renderer.Render(LookAt({0, -1, 1}, {0, 0, 0}), scene);
  EXPECT_EQ(image.at<cv::Vec3b>(kSceneHeight / 4, kSceneWidth / 2), cv::Vec3b(200, 100, 50));
  EXPECT_EQ(image.at<cv::Vec3b>(3 * kSceneHeight / 4, kSceneWidth / 2), cv::Vec3b(10, 20, 30));
}

TEST(SceneRendererTest, PolylineIsABandOfTheRequestedWidthAlongTheProjectedPoints) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const CameraFrame camera = ObliqueCamera();
  Polyline3 line;
  line.points_W = {{-0.15, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.15, 0.05}};
  line.color = cv::Scalar(0, 255, 0);
  line.width_px = 6.0;
  RenderScene scene;
  scene.lines.push_back(line);
  const cv::Mat image = renderer.Render(camera, scene);

  const cv::Point2f a = Project(camera, line.points_W[0]);
  const cv::Point2f b = Project(camera, line.points_W[1]);
  const cv::Point2f middle = 0.5f * (a + b);
  EXPECT_EQ(At(image, middle), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(At(image, b), cv::Vec3b(0, 255, 0)) << "the joint is covered";
  cv::Point2f normal(-(b - a).y, (b - a).x);
  normal *= 1.0f / static_cast<float>(cv::norm(normal));
  EXPECT_EQ(At(image, middle + 1.5f * normal), cv::Vec3b(0, 255, 0)) << "inside the band";
  EXPECT_EQ(At(image, middle + 6.0f * normal), cv::Vec3b(0, 0, 0)) << "outside the band";
  EXPECT_EQ(At(image, middle - 6.0f * normal), cv::Vec3b(0, 0, 0)) << "outside the band";
  const cv::Point2f beyond_start = a + 8.0f * (a - b) * (1.0f / static_cast<float>(cv::norm(a - b)));
  EXPECT_EQ(At(image, beyond_start), cv::Vec3b(0, 0, 0));
}

TEST(SceneRendererTest, PolylineAlphaBlendsAndDepthTestHidesItBehindObjects) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  // A line through the box's centre: inside the box, hence hidden by it.
  Polyline3 line;
  line.points_W = {BoxPose().translation() - Eigen::Vector3d(0.4, 0, 0),
                   BoxPose().translation() + Eigen::Vector3d(0.4, 0, 0)};
  line.color = cv::Scalar(255, 255, 255);
  line.alpha = 0.5;
  line.width_px = 5.0;
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.clear_color = cv::Scalar(0, 0, 200);
  scene.objects.push_back({1, BoxPose(), cv::Scalar(0, 0, 0), 1.0});
  scene.lines.push_back(line);

  const cv::Point2f centre = Project(camera, BoxPose().translation());
  const cv::Point2f free_end = Project(camera, line.points_W[1]);
  const cv::Point2f outside = centre + 0.9f * (free_end - centre);
  cv::Mat image = renderer.Render(camera, scene);
  EXPECT_EQ(At(image, centre), cv::Vec3b(0, 0, 0)) << "hidden inside the box";
  const cv::Vec3b blended = At(image, outside);
  EXPECT_NEAR(blended[0], 128, 3);
  EXPECT_NEAR(blended[2], 228, 3);

  scene.lines[0].depth_test = false;
  image = renderer.Render(camera, scene);
  EXPECT_NEAR(At(image, centre)[0], 128, 3) << "drawn over the box";
}

TEST(SceneRendererTest, PolylinePassingBehindTheCameraKeepsItsVisiblePart) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const CameraFrame camera = ObliqueCamera();
  const Eigen::Isometry3d X_WC = camera.X_CW.inverse();
  Polyline3 line;
  line.points_W = {Eigen::Vector3d(0.0, 0.0, 0.05), X_WC * Eigen::Vector3d(0.05, 0.0, -0.5)};
  line.color = cv::Scalar(255, 0, 255);
  RenderScene scene;
  scene.lines.push_back(line);
  const cv::Mat image = renderer.Render(camera, scene);
  // A point of the visible part, a little way from the start.
  const Eigen::Vector3d p_W = line.points_W[0] + 0.1 * (line.points_W[1] - line.points_W[0]);
  EXPECT_EQ(At(image, Project(camera, p_W)), cv::Vec3b(255, 0, 255));
}

TEST(SceneRendererTest, MarkerIsADiscAtTheProjectedPoint) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const CameraFrame camera = ObliqueCamera();
  Marker3 marker;
  marker.p_W = Eigen::Vector3d(0.05, 0.02, 0.1);
  marker.color = cv::Scalar(0, 200, 255);
  marker.radius_px = 5.0;
  RenderScene scene;
  scene.markers.push_back(marker);
  const cv::Mat image = renderer.Render(camera, scene);
  const cv::Point2f pixel = Project(camera, marker.p_W);
  EXPECT_EQ(At(image, pixel), cv::Vec3b(0, 200, 255));
  EXPECT_EQ(At(image, pixel + cv::Point2f(3, 0)), cv::Vec3b(0, 200, 255));
  EXPECT_EQ(At(image, pixel + cv::Point2f(0, 8)), cv::Vec3b(0, 0, 0));
}

TEST(SceneRendererTest, ChangedMeshIsUploadedAgain) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  RenderScene scene;
  scene.domain = &domain;
  scene.draw_table = false;
  scene.objects.push_back({1, BoxPose(), cv::Scalar(255, 255, 255), 1.0});
  const auto drawn_pixels = [&] {
    cv::Mat gray;
    cv::cvtColor(renderer.Render(camera, scene), gray, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(gray);
  };
  const int before = drawn_pixels();
  EXPECT_EQ(drawn_pixels(), before);
  domain.objects[0].mesh = CentredBox(0.5 * kBoxSize);
  const int after = drawn_pixels();
  EXPECT_NEAR(after, before / 4.0, before * 0.05);
}

TEST(SceneRendererTest, UnknownObjectIsAnErrorNamingIt) {
  Renderer renderer({kSceneWidth, kSceneHeight});
  const Domain domain = OneBoxDomain(1, kBoxSize);
  RenderScene scene;
  scene.domain = &domain;
  scene.objects.push_back({42, BoxPose()});
  try {
    renderer.Render(ObliqueCamera(), scene);
    FAIL() << "an unknown obj_id was drawn";
  } catch (const RenderError& error) {
    EXPECT_THAT(error.what(), HasSubstr("42"));
  }
  scene.domain = nullptr;
  EXPECT_THROW(renderer.Render(ObliqueCamera(), scene), RenderError);
}

TEST(SceneRendererTest, RendersAgainIntoTheSameImage) {
  Renderer renderer({320, 240});
  cv::Mat image;
  RenderScene scene;
  scene.clear_color = cv::Scalar(1, 2, 3);
  renderer.Render(ObliqueCamera(), scene, image);
  const uchar* data = image.data;
  renderer.Render(ObliqueCamera(), scene, image);
  EXPECT_EQ(image.data, data);
  EXPECT_EQ(image.size(), cv::Size(320, 240));
  EXPECT_EQ(image.at<cv::Vec3b>(100, 100), cv::Vec3b(1, 2, 3));
}

TEST(EglContextTest, PlatformCanBeForcedAndABadNameIsAnError) {
  ASSERT_EQ(setenv("MOTIVE_EGL_PLATFORM", "surfaceless-or-not", 1), 0);
  try {
    EglContext context;
    FAIL() << "an unknown platform name was accepted";
  } catch (const RenderError& error) {
    EXPECT_THAT(error.what(), HasSubstr("surfaceless-or-not"));
  }
  ASSERT_EQ(unsetenv("MOTIVE_EGL_PLATFORM"), 0);
  EglContext automatic;
  EXPECT_FALSE(automatic.description().empty());
  ASSERT_EQ(setenv("MOTIVE_EGL_PLATFORM", automatic.platform().c_str(), 1), 0);
  EglContext forced;
  unsetenv("MOTIVE_EGL_PLATFORM");
  EXPECT_EQ(forced.platform(), automatic.platform());
}

TEST(EglContextTest, TwoRenderersLiveSideBySide) {
  Renderer first({64, 48});
  Renderer second({64, 48});
  RenderScene red, blue;
  red.clear_color = cv::Scalar(0, 0, 255);
  blue.clear_color = cv::Scalar(255, 0, 0);
  const CameraFrame camera = ObliqueCamera();
  EXPECT_EQ(first.Render(camera, red).at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(second.Render(camera, blue).at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(first.Render(camera, blue).at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
}

TEST(EglContextTest, OneRendererPerThreadRendersConcurrently) {
  const Domain domain = OneBoxDomain(1, kBoxSize);
  const CameraFrame camera = ObliqueCamera();
  RenderScene scene;
  scene.domain = &domain;
  scene.objects.push_back({1, BoxPose()});
  const cv::Mat expected = Renderer({kSceneWidth, kSceneHeight}).Render(camera, scene);

  std::vector<cv::Mat> results(2);
  std::vector<std::string> errors(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      try {
        Renderer renderer({kSceneWidth, kSceneHeight});
        for (int frame = 0; frame < 3; ++frame) renderer.Render(camera, scene, results[t]);
      } catch (const std::exception& error) {
        errors[t] = error.what();
      }
    });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < 2; ++t) {
    ASSERT_EQ(errors[t], "");
    EXPECT_EQ(cv::norm(results[t], expected, cv::NORM_INF), 0.0) << "thread " << t;
  }
}

}  // namespace
}  // namespace motive
