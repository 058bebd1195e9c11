// Off-screen drawing of a scene (table, regions, object meshes, and overlay
// layers: polylines, translucent hulls, markers, a background video frame)
// through a pinhole camera, read back as an OpenCV image. GL stays inside
// render/: callers fill a RenderScene and get a cv::Mat.
//
// Usage:
//   motive::Renderer renderer({/*width=*/640, /*height=*/480});
//   motive::RenderScene scene;
//   scene.domain = &domain;                        // table, regions, meshes
//   scene.objects.push_back({obj_id, X_WO});      // colour from ObjectColor
//   motive::Polyline3 path;                        // an overlay layer
//   path.points_W = trajectory_W;
//   path.color = ObjectColor(obj_id);
//   scene.lines.push_back(path);
//   cv::Mat bgr = renderer.Render(camera, scene);  // CV_8UC3, top row first
//   if (auto uv = ProjectToPixel(camera, p_W)) cv::putText(bgr, "bowl", ...);
//
// For a video, keep one Renderer and one cv::Mat and call
// Render(camera, scene, frame) per frame (no mesh upload, no allocation).
// For an overlay on a video frame set scene.background = &video_frame and
// usually draw_table = draw_regions = false. Cost grows with triangles, not
// objects: about 6 ms per 640×480 frame with 4× MSAA on llvmpipe for the
// kitchen (a few thousand triangles); a 60k-triangle scene takes ~50-80 ms.
//
// The camera is a CameraFrame (K and X_CW, OpenCV convention): a point p_W
// lands at pixel K·(X_CW·p_W) with the same pixel-centre convention as
// cv::projectPoints. One Renderer owns one EGL context: use it from one
// thread (make one per thread). Object meshes are uploaded once per obj_id
// and re-uploaded only when the mesh changes.
#pragma once

#include "render/egl_context.h"
#include "reasoning/types.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// The colour of an object in every picture (BGR, 0..255, as cv::putText
/// takes it): a fixed palette indexed by obj_id.
cv::Scalar ObjectColor(int obj_id);

/// The colour of a region on the table, by its kind read from its name
/// (stove, storage, workspace; any other name gets a neutral colour).
cv::Scalar RegionColor(const std::string& region_name);

/// Where p_W projects in the image (OpenCV pixel coordinates: the centre of
/// the top-left pixel is (0, 0)); nullopt when p_W is not in front of the camera.
std::optional<Eigen::Vector2d> ProjectToPixel(const CameraFrame& camera, const Eigen::Vector3d& p_W);

/// One object of the domain at a pose. alpha < 1 draws it translucent
/// (e.g. a ghost at the segment's start pose).
struct ObjectDraw {
  ObjectDraw() = default;
  ObjectDraw(int obj_id, const Eigen::Isometry3d& X_WO, std::optional<cv::Scalar> color = std::nullopt,
             double alpha = 1.0)
      : obj_id(obj_id), X_WO(X_WO), color(color), alpha(alpha) {}

  int obj_id = 0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::optional<cv::Scalar> color;  ///< BGR; ObjectColor(obj_id) when unset
  double alpha = 1.0;
};

/// A polyline in the world, drawn as a screen-space band `width_px` wide
/// with mitred joints (GL ES has no wide lines).
struct Polyline3 {
  std::vector<Eigen::Vector3d> points_W;
  cv::Scalar color = cv::Scalar(255, 255, 255);  ///< BGR
  double alpha = 1.0;
  double width_px = 3.0;
  bool depth_test = true;  ///< false: drawn over everything
};

/// A triangle mesh in world coordinates (e.g. a convex hull of a swept
/// volume), lit and alpha-blended; it does not hide what is behind it.
struct TranslucentMesh {
  TriangleMesh mesh_W;
  cv::Scalar color = cv::Scalar(255, 255, 255);  ///< BGR
  double alpha = 0.35;
};

/// A disc of `radius_px` pixels at a world point.
struct Marker3 {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  cv::Scalar color = cv::Scalar(255, 255, 255);  ///< BGR
  double alpha = 1.0;
  double radius_px = 4.0;
  bool depth_test = false;
};

/// Everything one picture shows. Layers are drawn in this order: background,
/// table, regions, opaque objects, translucent objects and hulls, lines,
/// markers.
struct RenderScene {
  const Domain* domain = nullptr;  ///< table, regions and object meshes; may be null
  bool draw_table = true;          ///< the quad table_min..table_max at z = 0
  bool draw_regions = true;        ///< filled region polygons just above the table
  std::vector<ObjectDraw> objects; ///< need `domain` for their meshes
  std::vector<TranslucentMesh> hulls;
  std::vector<Polyline3> lines;
  std::vector<Marker3> markers;
  /// A video frame (CV_8UC3 BGR, or CV_8UC1) drawn first, stretched to the
  /// image size; the 3-D layers are drawn over it. Null: `clear_color`.
  const cv::Mat* background = nullptr;
  cv::Scalar clear_color = cv::Scalar(0, 0, 0);  ///< BGR
};

struct RendererOptions {
  int width = 640;
  int height = 480;
  int msaa_samples = 4;  ///< clamped to what the driver offers; 0 or 1: none
  double near_m = 0.05;
  double far_m = 10.0;
};

class Renderer {
 public:
  /// Creates the EGL context, shaders and framebuffer; throws RenderError.
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` through `camera` into `image_bgr` (CV_8UC3, width×height,
  /// reallocated only when its size differs). Throws RenderError, e.g. for
  /// an object whose obj_id is not in the domain.
  void Render(const CameraFrame& camera, const RenderScene& scene, cv::Mat& image_bgr);
  /// The scene over a transparent background, as premultiplied BGRA
  /// (CV_8UC4): what it adds to a picture and how much of it it covers
  /// (alpha accumulates as GL blends), ready to composite. `clear_color` is
  /// not used; a `background` is drawn as in Render.
  void RenderPremultiplied(const CameraFrame& camera, const RenderScene& scene, cv::Mat& image_bgra);
  cv::Mat Render(const CameraFrame& camera, const RenderScene& scene);

  int width() const { return options_.width; }
  int height() const { return options_.height; }
  /// Samples per pixel actually used (1 without multisampling).
  int msaa_samples() const;
  /// Draws a small translucent mesh and throws the picture away: llvmpipe
  /// compiles its shader variants on first use, so a renderer started in
  /// the background pays that there rather than at its first real frame.
  void WarmUp();
  /// Unbinds the GL context from the calling thread, so that the renderer
  /// can be handed to another (each Render binds it to its caller).
  void ReleaseContext();
  /// The EGL platform and GL renderer, for logs.
  std::string description() const;

 private:
  struct Gl;
  void Draw(const CameraFrame& camera, const RenderScene& scene, bool transparent);
  RendererOptions options_;
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace motive
