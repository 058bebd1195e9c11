#include "render/overlay.h"

#include "render/overlay_layer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <future>
#include <iomanip>
#include <optional>
#include <pthread.h>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace motive {

const std::vector<std::string>& OverlayLayers::Names() {
  static const std::vector<std::string> names = {"regions", "trajectories", "hulls",  "paths",
                                                 "poses",   "rejected",     "labels", "timeline"};
  return names;
}

namespace {

bool* LayerFlag(OverlayLayers& layers, const std::string& name) {
  if (name == "regions") return &layers.regions;
  if (name == "trajectories") return &layers.trajectories;
  if (name == "hulls") return &layers.hulls;
  if (name == "paths") return &layers.paths;
  if (name == "poses") return &layers.poses;
  if (name == "rejected") return &layers.rejected;
  if (name == "labels") return &layers.labels;
  if (name == "timeline") return &layers.timeline;
  return nullptr;
}

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

}  // namespace

OverlayLayers OverlayLayers::None() {
  OverlayLayers layers;
  for (const auto& name : Names()) *LayerFlag(layers, name) = false;
  return layers;
}

OverlayLayers OverlayLayers::Parse(const std::string& comma_separated) {
  const std::string whole = Trim(comma_separated);
  if (whole == "all") return OverlayLayers{};
  OverlayLayers layers = None();
  if (whole == "none") return layers;
  std::stringstream stream(comma_separated);
  std::string item;
  bool any = false;
  while (std::getline(stream, item, ',')) {
    item = Trim(item);
    if (item.empty()) continue;
    bool* flag = LayerFlag(layers, item);
    if (flag == nullptr) {
      std::string known;
      for (const auto& name : Names()) known += (known.empty() ? "" : ", ") + name;
      throw std::invalid_argument("unknown overlay layer \"" + item + "\" (known: " + known + ", all, none)");
    }
    *flag = true;
    any = true;
  }
  if (!any) throw std::invalid_argument("no overlay layer named (use \"none\" for none)");
  return layers;
}

std::string OverlayLayers::ToString() const {
  std::string out;
  OverlayLayers copy = *this;
  for (const auto& name : Names())
    if (*LayerFlag(copy, name)) out += (out.empty() ? "" : ",") + name;
  return out.empty() ? "none" : out;
}

cv::Scalar DecisionColor(const std::string& decision) {
  if (decision == "task") return cv::Scalar(80, 190, 60);     // green: intended
  if (decision == "motion") return cv::Scalar(0, 140, 255);   // orange: out of the way
  if (decision == "none") return cv::Scalar(150, 150, 150);
  return cv::Scalar(90, 90, 90);                              // no decision in this run
}

cv::Scalar HypothesisColor(HypothesisKind kind) {
  return kind == HypothesisKind::kTask ? cv::Scalar(60, 230, 60) : cv::Scalar(255, 60, 230);
}

// Brighter and purer than the palette's red (an object's colour): the ×
// shape and the dashed line say the rest.
cv::Scalar RejectedColor() { return cv::Scalar(30, 30, 255); }

namespace {

constexpr double kOutlineHeight = 0.003;  // metres above the table: clear of the region fills
constexpr int kAlphaLevels = 8;           // fading trajectories are drawn in this many bands

std::string Number(double value, int digits = 2) {
  if (std::isnan(value)) return "n/a";
  if (!std::isfinite(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

struct TrajectoryPoint {
  int frame = 0;
  Eigen::Vector3d p_W;
  bool starts_run = false;  ///< the track was unknown just before it: do not join to the previous point
};

// Douglas-Peucker on points[first..last]: keeps the points farther than
// `tolerance` from the chord.
void KeepFarPoints(const std::vector<TrajectoryPoint>& points, size_t first, size_t last, double tolerance,
                   std::vector<bool>& keep) {
  if (last <= first + 1) return;
  const Eigen::Vector3d a = points[first].p_W, b = points[last].p_W;
  const Eigen::Vector3d chord = b - a;
  const double length2 = chord.squaredNorm();
  double farthest = -1.0;
  size_t index = first;
  for (size_t i = first + 1; i < last; ++i) {
    const Eigen::Vector3d v = points[i].p_W - a;
    const double t = length2 > 0 ? std::clamp(v.dot(chord) / length2, 0.0, 1.0) : 0.0;
    const double distance = (v - t * chord).norm();
    if (distance > farthest) {
      farthest = distance;
      index = i;
    }
  }
  if (farthest <= tolerance) return;
  keep[index] = true;
  KeepFarPoints(points, first, index, tolerance, keep);
  KeepFarPoints(points, index, last, tolerance, keep);
}

// The known positions of one track, simplified to within a millimetre or
// two (Douglas-Peucker per run of known frames): an object at rest costs no
// geometry, and a smooth motion a few dozen points.
std::vector<TrajectoryPoint> SimplifiedTrajectory(const ObjectTrack& track) {
  constexpr double kMinStep = 0.002;
  constexpr double kTolerance = 0.0015;
  std::vector<TrajectoryPoint> points;
  bool previous_known = false;
  for (int f = 0; f < static_cast<int>(track.samples.size()); ++f) {
    const PoseSample& sample = track.samples[static_cast<size_t>(f)];
    if (!sample.known()) {
      previous_known = false;
      continue;
    }
    const Eigen::Vector3d p = sample.X_WO.translation();
    const bool starts_run = !previous_known;
    previous_known = true;
    if (!starts_run && !points.empty() && (p - points.back().p_W).norm() < kMinStep) continue;
    points.push_back({f, p, starts_run});
  }
  std::vector<bool> keep(points.size(), false);
  for (size_t first = 0; first < points.size();) {
    size_t last = first;
    while (last + 1 < points.size() && !points[last + 1].starts_run) ++last;
    keep[first] = keep[last] = true;
    KeepFarPoints(points, first, last, kTolerance, keep);
    first = last + 1;
  }
  std::vector<TrajectoryPoint> kept;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) kept.push_back(points[i]);
  return kept;
}

// Text drawn once per string as coverage masks (OpenCV's antialiased
// Hershey strokes are the dearest part of a frame) and blended per frame.
class TextCache {
 public:
  /// Draws `text` with its baseline starting at `origin`, optionally with a
  /// dark outline, as cv::putText with LINE_AA would.
  void Draw(OverlayLayer& layer, const std::string& text, cv::Point origin, double font_scale, const cv::Scalar& color,
            bool outlined) {
    const Sprite& sprite = Get(text, font_scale, outlined, color);
    layer.DrawPremultiplied(sprite.picture.pixels(), origin - sprite.origin);
  }
  /// Draws `text` one cached character at a time: for text that changes
  /// every frame (frame numbers) from a small alphabet.
  int DrawByCharacter(OverlayLayer& layer, const std::string& text, cv::Point origin, double font_scale,
                      const cv::Scalar& color) {
    for (char c : text) {
      const std::string one(1, c);
      Draw(layer, one, origin, font_scale, color, false);
      int baseline = 0;
      origin.x += cv::getTextSize(one, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline).width - 1;
    }
    return origin.x;
  }

 private:
  struct Sprite {
    OverlayLayer picture;  ///< the text in its colour, premultiplied
    cv::Point origin;      ///< the text origin inside the sprite
  };
  const Sprite& Get(const std::string& text, double font_scale, bool outlined, const cv::Scalar& color) {
    const std::string key = text + '\x1f' + std::to_string(font_scale) + (outlined ? "o" : "") + '\x1f' +
                            std::to_string(static_cast<int>(color[0])) + "," +
                            std::to_string(static_cast<int>(color[1])) + "," +
                            std::to_string(static_cast<int>(color[2]));
    auto found = sprites_.find(key);
    if (found != sprites_.end()) return found->second;
    if (sprites_.size() > 4096) sprites_.clear();  // labels of a long demo: keep memory bounded
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, 3, &baseline);
    const int pad = 3;
    Sprite sprite;
    sprite.origin = cv::Point(pad, pad + size.height);
    const cv::Size canvas(size.width + 2 * pad, size.height + baseline + 2 * pad);
    sprite.picture.Reset(canvas.width, canvas.height);
    // Coverage masks first (OpenCV's antialiased strokes), then blended in
    // colour: the outline under the fill.
    cv::Mat coverage = cv::Mat::zeros(canvas, CV_8UC1);
    if (outlined) {
      cv::putText(coverage, text, sprite.origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(255), 3, cv::LINE_AA);
      sprite.picture.BlendCoverage(coverage, cv::Point(0, 0), cv::Scalar(20, 20, 20));
      coverage.setTo(0);
    }
    cv::putText(coverage, text, sprite.origin, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(255), 1, cv::LINE_AA);
    sprite.picture.BlendCoverage(coverage, cv::Point(0, 0), color);
    return sprites_.emplace(key, std::move(sprite)).first->second;
  }
  std::unordered_map<std::string, Sprite> sprites_;
};

}  // namespace

namespace {

constexpr int kSubpixelBits = 4;  // cv::polylines in 1/16 pixel

// Opaque, for drawing on a layer.
cv::Scalar Opaque(const cv::Scalar& bgr) { return cv::Scalar(bgr[0], bgr[1], bgr[2], 255); }

// A world polyline through the camera, drawn with OpenCV on the layer
// (antialiased, alpha-blended within its bounding box, with a dark edge that
// keeps it visible on any video); split where a point is behind the camera.
// A translucent line is drawn opaque on `translucent` (a clear layer, left
// clear again) and laid over at its opacity.
void DrawWorldPolyline(OverlayLayer& layer, const CameraFrame& camera, const std::vector<Eigen::Vector3d>& points_W,
                       const cv::Scalar& bgr, double alpha, int thickness, std::vector<cv::Point>& scratch,
                       OverlayLayer& translucent, bool edged = true) {
  const cv::Scalar edge_color(25, 25, 25, 255);
  const cv::Scalar color = Opaque(bgr);
  cv::Mat& image = layer.pixels();
  std::vector<std::vector<cv::Point>> runs;
  scratch.clear();
  const auto flush = [&] {
    if (scratch.size() >= 2) runs.push_back(scratch);
    scratch.clear();
  };
  constexpr double kScale = 1 << kSubpixelBits;
  for (const auto& p_W : points_W) {
    const auto uv = ProjectToPixel(camera, p_W);
    if (!uv || std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) {
      flush();
      continue;
    }
    scratch.emplace_back(static_cast<int>(std::lround(uv->x() * kScale)), static_cast<int>(std::lround(uv->y() * kScale)));
  }
  flush();
  if (runs.empty()) return;
  cv::Rect box;
  for (const auto& run : runs)
    for (const auto& q : run) {
      const cv::Rect pixel(q.x >> kSubpixelBits, q.y >> kSubpixelBits, 1, 1);
      box = box.area() == 0 ? pixel : (box | pixel);
    }
  const int margin = thickness + 2;
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        cv::Rect(0, 0, image.cols, image.rows);
  if (box.area() <= 0) return;
  layer.Touch(box);
  if (alpha >= 0.99) {
    if (edged) cv::polylines(image, runs, false, edge_color, thickness + 2, cv::LINE_AA, kSubpixelBits);
    cv::polylines(image, runs, false, color, thickness, cv::LINE_AA, kSubpixelBits);
    return;
  }
  if (translucent.width() != layer.width() || translucent.height() != layer.height())
    translucent.Reset(layer.width(), layer.height());
  translucent.Touch(box);
  if (edged) cv::polylines(translucent.pixels(), runs, false, edge_color, thickness + 2, cv::LINE_AA, kSubpixelBits);
  cv::polylines(translucent.pixels(), runs, false, color, thickness, cv::LINE_AA, kSubpixelBits);
  layer.DrawWithOpacity(translucent, alpha);
  translucent.Clear();
}

cv::Scalar Darker(const cv::Scalar& color, double factor) {
  return cv::Scalar(color[0] * factor, color[1] * factor, color[2] * factor);
}

// The pixel of a world point in front of the camera, near enough to the
// picture to draw at (as DrawWorldPolyline's points).
std::optional<Eigen::Vector2d> DrawablePixel(const CameraFrame& camera, const Eigen::Vector3d& p_W) {
  const auto uv = ProjectToPixel(camera, p_W);
  if (!uv || std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) return std::nullopt;
  return uv;
}

cv::Point Subpixel(const Eigen::Vector2d& uv) {
  constexpr double kScale = 1 << kSubpixelBits;
  return cv::Point(static_cast<int>(std::lround(uv.x() * kScale)), static_cast<int>(std::lround(uv.y() * kScale)));
}

// Strokes in pixels (runs of points in 1/16 pixel) drawn as
// DrawWorldPolyline draws its lines: antialiased, over a dark edge, a
// translucent one opaque on `translucent` (left clear) and laid over.
void DrawStrokes(OverlayLayer& layer, const std::vector<std::vector<cv::Point>>& strokes, const cv::Scalar& bgr,
                 double alpha, int thickness, OverlayLayer& translucent) {
  cv::Rect box;
  for (const auto& run : strokes)
    for (const auto& q : run) {
      const cv::Rect pixel(q.x >> kSubpixelBits, q.y >> kSubpixelBits, 1, 1);
      box = box.area() == 0 ? pixel : (box | pixel);
    }
  const int margin = thickness + 2;
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        cv::Rect(0, 0, layer.width(), layer.height());
  if (strokes.empty() || box.area() <= 0) return;
  layer.Touch(box);
  OverlayLayer* target = &layer;
  if (alpha < 0.99) {
    if (translucent.width() != layer.width() || translucent.height() != layer.height())
      translucent.Reset(layer.width(), layer.height());
    translucent.Touch(box);
    target = &translucent;
  }
  cv::polylines(target->pixels(), strokes, false, cv::Scalar(25, 25, 25, 255), thickness + 2, cv::LINE_AA,
                kSubpixelBits);
  cv::polylines(target->pixels(), strokes, false, Opaque(bgr), thickness, cv::LINE_AA, kSubpixelBits);
  if (target != &layer) {
    layer.DrawWithOpacity(translucent, alpha);
    translucent.Clear();
  }
}

// An × of half-width `half` pixels centred on `uv`.
std::vector<std::vector<cv::Point>> CrossStrokes(const Eigen::Vector2d& uv, double half) {
  return {{Subpixel(uv + Eigen::Vector2d(-half, -half)), Subpixel(uv + Eigen::Vector2d(half, half))},
          {Subpixel(uv + Eigen::Vector2d(-half, half)), Subpixel(uv + Eigen::Vector2d(half, -half))}};
}

// The dashes of the segment a-b within the picture (`size`, widened by
// `margin`), from a: `dash` pixels drawn, `gap` left out.
std::vector<std::vector<cv::Point>> DashStrokes(Eigen::Vector2d a, Eigen::Vector2d b, cv::Size size, double margin,
                                                double dash, double gap) {
  // Liang-Barsky: clip a-b to the widened picture.
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() + margin, size.width - 1 + margin - a.x(), a.y() + margin, size.height - 1 + margin - a.y()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return {};
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return {};
  }
  const double length = d.norm();
  std::vector<std::vector<cv::Point>> strokes;
  if (length <= 0.0) return strokes;
  const Eigen::Vector2d step = d / length;
  const double period = dash + gap;
  // Dashes keep their places along a-b however it is clipped.
  for (double s = std::floor(t0 * length / period) * period; s < t1 * length; s += period) {
    const double begin = std::max(s, t0 * length), end = std::min(s + dash, t1 * length);
    if (end > begin) strokes.push_back({Subpixel(a + begin * step), Subpixel(a + end * step)});
  }
  return strokes;
}

// A reason as the track filter wrote it, without its threshold: "0.21 m
// from the robust fit of its neighbours (allowed 0.05 m)" loses "(allowed ...)".
std::string ShortReason(const std::string& reason) {
  const size_t open = reason.find(" (");
  return open == std::string::npos || open == 0 ? reason : reason.substr(0, open);
}

}  // namespace

// Per frame, only cheap work, all of it on an OverlayLayer (premultiplied
// BGRA, composited over the picture at the end, or straight onto a video's
// decoded Y'CbCr planes by the caller): the 3-D layers that change at most
// at segment boundaries (translucent hulls and ghosts, which need GL's depth
// and shading) are rendered once per change over a transparent background
// and copied in; lines, markers and text are projected through the camera
// and drawn with OpenCV's antialiasing, region outlines once while the
// camera stays put. On llvmpipe a full GL pass per frame would cost several
// times the video's decoding and encoding.
struct OverlayPainter::State {
  OverlayDemo demo;
  OverlayOptions options;
  int width = 0, height = 0;
  double scale = 1.0;  ///< image height / 480: line widths and fonts follow it
  bool moving_camera = false;
  // The renderer is made on a thread of its own (loading the GL driver and
  // compiling shaders is the dearest step before the first frame) while the
  // painter precomputes and draws the frames that need no GL; Gl() waits.
  // When no frame over video needs GL, it starts on the first call (a demo
  // without video).
  RendererOptions renderer_options;
  std::shared_ptr<PendingRenderer> pending_renderer;
  std::unique_ptr<Renderer> renderer;
  bool renderer_failed = false;
  Renderer& Gl() {
    if (renderer) return *renderer;
    if (renderer_failed) throw RenderError("overlay: GL did not start (the first attempt said why)");
    try {
      // get() rethrows the RenderError of a failed start.
      renderer = pending_renderer ? pending_renderer->Take() : std::make_unique<Renderer>(renderer_options);
      pending_renderer.reset();
    } catch (...) {
      renderer_failed = true;
      throw;
    }
    return *renderer;
  }

  std::vector<const SegmentDecision*> decision_of;  ///< per segment; null without one
  std::vector<TriangleMesh> hull_meshes;            ///< per segment; empty when not needed
  std::vector<std::optional<Eigen::Isometry3d>> start_pose, end_pose;
  std::vector<std::pair<int, std::vector<TrajectoryPoint>>> trajectories;  ///< per object
  struct Outline {
    std::vector<Eigen::Vector3d> points_W;
    Eigen::Vector3d centroid_W;
    std::string name;
    cv::Scalar color;
  };
  std::vector<Outline> outlines;
  struct Onset {
    int frame;
    std::string atom;
  };
  std::vector<Onset> onsets;  ///< atoms becoming true, in frame order
  struct RejectedMark {
    int obj_id = 0;
    int frame = 0;
    Eigen::Vector3d p_W;                    ///< the origin where the tracker put the object
    std::optional<Eigen::Vector3d> used_W;  ///< the origin of the pose used at that frame, when known
    std::string text;                       ///< "bowl rejected: <reason>"
  };
  std::vector<RejectedMark> rejected_marks;  ///< every track's, in frame order
  cv::Mat strip;              ///< the timeline without the frame-dependent marks (BGR)
  cv::Mat opaque_strip;       ///< the same with alpha, for the layer
  cv::Mat strip_over_clear;   ///< the strip as drawn over a clear layer (premultiplied, 80 %)
  // The region outlines as drawn over a clear layer, while the camera is fixed.
  OverlaySprite outline_sprite;
  bool outline_sprite_valid = false;
  void DrawOutlines(int frame, OverlayLayer& layer);
  int strip_height = 0, strip_x0 = 0, strip_x1 = 0, tick_y0 = 0;

  // The cached GL layer: what it shows, its premultiplied colour and alpha,
  // and the box where it is not transparent.
  bool layer_valid = false;
  std::vector<int> layer_focus;
  int layer_frame = -1;
  cv::Mat gl_layer;  ///< CV_8UC4 premultiplied
  cv::Rect layer_box;

  RenderScene scene;  ///< reused
  OverlayLayer layer;  ///< DrawFrame's and DrawExplanation's
  std::vector<cv::Point> point_scratch;
  OverlayLayer canvas;  ///< scratch for translucent lines
  TextCache text;

  int Thickness(double at_480) const { return std::max(1, static_cast<int>(std::lround(at_480 * scale))); }
  double FontScale(double at_480) const { return std::max(0.25, at_480 * scale); }
  int StripX(int frame) const {
    const int last = std::max(1, demo.tracks.num_frames - 1);
    return strip_x0 + static_cast<int>(std::lround(static_cast<double>(strip_x1 - strip_x0) * frame / last));
  }
  std::string ObjectName(int obj_id) const {
    const ObjectModel* model = demo.domain.FindObjectById(obj_id);
    return model ? model->name : "object " + std::to_string(obj_id);
  }
  std::optional<Eigen::Isometry3d> PoseAt(int obj_id, int frame) const {
    const ObjectTrack* track = demo.tracks.Find(obj_id);
    if (track == nullptr || frame < 0 || frame >= static_cast<int>(track->samples.size())) return std::nullopt;
    const PoseSample& sample = track->samples[static_cast<size_t>(frame)];
    if (!sample.known()) return std::nullopt;
    return sample.X_WO;
  }

  void Precompute();
  void BuildStrip();
  bool NeedsGlLayer(const std::vector<int>& focus) const;
  void AddGlLayer(const std::vector<int>& focus);
  void PutGlLayer(int frame, const std::vector<int>& focus, OverlayLayer& layer);
  void DrawTrajectories(int frame, int full_segment, OverlayLayer& layer);
  void DrawSegmentLines(int segment_index, int frame, OverlayLayer& layer);
  void DrawRejected(int frame, int full_segment, OverlayLayer& layer);
  void Background(int frame, const std::vector<int>& focus, const cv::Mat* background, cv::Mat& image);
  void DrawOverlay(int frame, const std::vector<int>& focus, int full_segment, bool gl_layer, OverlayLayer& layer);
  void DrawLabels(int frame, const std::vector<int>& focus, OverlayLayer& layer);
  void DrawTimeline(int frame, OverlayLayer& layer);
  void DrawNumbers(int segment_index, OverlayLayer& layer);
  std::vector<int> FocusAt(int frame) const;
};

void OverlayPainter::State::Precompute() {
  const int num_frames = demo.tracks.num_frames;
  const int num_segments = static_cast<int>(demo.segments.size());
  moving_camera = demo.camera.frames.size() > 1;

  decision_of.assign(static_cast<size_t>(num_segments), nullptr);
  for (const SegmentDecision& d : demo.decisions) {
    if (d.segment_index < 0 || d.segment_index >= num_segments) continue;
    decision_of[static_cast<size_t>(d.segment_index)] = &d;
  }
  const std::vector<ConvexHull3>& swept_hulls = demo.evidence.swept_hulls;
  hull_meshes.assign(static_cast<size_t>(num_segments), TriangleMesh{});
  for (const SegmentDecision* d : decision_of) {
    if (d == nullptr) continue;
    for (int j : d->blocked) {
      if (j < 0 || j >= num_segments) continue;
      TriangleMesh& mesh = hull_meshes[static_cast<size_t>(j)];
      mesh.vertices = swept_hulls[static_cast<size_t>(j)].vertices;
      mesh.triangles = swept_hulls[static_cast<size_t>(j)].triangles;
    }
  }
  start_pose = demo.evidence.start_poses;
  end_pose = demo.evidence.end_poses;

  for (const ObjectTrack& track : demo.tracks.tracks)
    trajectories.emplace_back(track.obj_id, SimplifiedTrajectory(track));

  for (const ObjectTrack& track : demo.tracks.tracks)
    for (const RejectedPose& rejected : track.rejected) {
      if (rejected.frame < 0 || rejected.frame >= num_frames) continue;
      RejectedMark mark;
      mark.obj_id = track.obj_id;
      mark.frame = rejected.frame;
      mark.p_W = rejected.X_WO.translation();
      if (rejected.frame < static_cast<int>(track.samples.size()) &&
          track.samples[static_cast<size_t>(rejected.frame)].known())
        mark.used_W = track.samples[static_cast<size_t>(rejected.frame)].X_WO.translation();
      mark.text = ObjectName(track.obj_id) + " rejected" +
                  (rejected.reason.empty() ? std::string() : ": " + ShortReason(rejected.reason));
      rejected_marks.push_back(std::move(mark));
    }
  std::stable_sort(rejected_marks.begin(), rejected_marks.end(),
                   [](const RejectedMark& a, const RejectedMark& b) { return a.frame < b.frame; });

  for (const Region& region : demo.domain.regions) {
    if (region.polygon.size() < 2) continue;
    Outline outline;
    outline.centroid_W = Eigen::Vector3d::Zero();
    for (const auto& p : region.polygon) {
      outline.points_W.emplace_back(p.x(), p.y(), kOutlineHeight);
      outline.centroid_W += outline.points_W.back();
    }
    outline.centroid_W /= static_cast<double>(region.polygon.size());
    outline.points_W.push_back(outline.points_W.front());
    outline.name = region.name;
    // Darker than the region's fill, which the video itself may show.
    outline.color = Darker(RegionColor(region.name), 0.55);
    outlines.push_back(std::move(outline));
  }

  const PredicateTimeline& timeline = demo.evidence.timeline;
  for (int f = 1; f < static_cast<int>(timeline.atoms.size()); ++f) {
    const auto& before = timeline.atoms[static_cast<size_t>(f - 1)];
    for (const std::string& atom : timeline.atoms[static_cast<size_t>(f)])
      if (!std::binary_search(before.begin(), before.end(), atom)) onsets.push_back({f, atom});
  }
  BuildStrip();
}

void OverlayPainter::State::BuildStrip() {
  strip_height = std::max(16, static_cast<int>(std::lround(0.13 * height)));
  strip = cv::Mat(strip_height, width, CV_8UC3, cv::Scalar(35, 35, 35));
  const int margin = std::max(2, static_cast<int>(std::lround(6 * scale)));
  strip_x0 = margin;
  strip_x1 = width - 1 - margin;
  const int bar_top = std::max(1, static_cast<int>(std::lround(0.12 * strip_height)));
  const int bar_bottom = static_cast<int>(std::lround(0.62 * strip_height));
  tick_y0 = bar_bottom + std::max(1, static_cast<int>(std::lround(0.06 * strip_height)));

  // Segments that overlap in time go to separate lanes.
  std::vector<int> lane_end;
  std::vector<int> lane(demo.segments.size(), 0);
  for (size_t i = 0; i < demo.segments.size(); ++i) {
    const Segment& s = demo.segments[i];
    size_t l = 0;
    while (l < lane_end.size() && lane_end[l] >= s.start_frame) ++l;
    if (l == lane_end.size()) lane_end.push_back(-1);
    lane_end[l] = s.end_frame;
    lane[i] = static_cast<int>(l);
  }
  const int lanes = std::max<int>(1, static_cast<int>(lane_end.size()));
  const double lane_height = static_cast<double>(bar_bottom - bar_top) / lanes;
  cv::line(strip, cv::Point(strip_x0, (bar_top + bar_bottom) / 2), cv::Point(strip_x1, (bar_top + bar_bottom) / 2),
           cv::Scalar(80, 80, 80), 1);
  for (size_t i = 0; i < demo.segments.size(); ++i) {
    const Segment& s = demo.segments[i];
    const SegmentDecision* d = decision_of[i];
    const int y0 = bar_top + static_cast<int>(std::lround(lane[i] * lane_height));
    const int y1 = bar_top + static_cast<int>(std::lround((lane[i] + 1) * lane_height)) - 1;
    const int x0 = StripX(s.start_frame);
    const int x1 = std::max(x0 + 1, StripX(s.end_frame));
    cv::rectangle(strip, cv::Point(x0, y0), cv::Point(x1, y1), DecisionColor(d ? d->decision : ""), cv::FILLED);
    // The object's colour along the top edge says whose segment it is.
    const int edge = std::max(1, static_cast<int>(std::lround(0.2 * (y1 - y0 + 1))));
    cv::rectangle(strip, cv::Point(x0, y0), cv::Point(x1, y0 + edge - 1), ObjectColor(s.obj_id), cv::FILLED);
    const std::string index = std::to_string(i);
    const double font = FontScale(0.38);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(index, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    if (size.width + 2 < x1 - x0 && size.height + 2 < y1 - y0 - edge)
      cv::putText(strip, index, cv::Point((x0 + x1 - size.width) / 2, y1 - (y1 - y0 - edge - size.height) / 2),
                  cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
  // Rejected observations: short red ticks at the bottom, under the atoms' taller white ones.
  if (options.layers.rejected)
    for (const RejectedMark& mark : rejected_marks) {
      const int x = StripX(mark.frame);
      cv::line(strip, cv::Point(x, (tick_y0 + strip_height) / 2), cv::Point(x, strip_height - 2), RejectedColor(),
               Thickness(1.5));
    }
  cv::cvtColor(strip, opaque_strip, cv::COLOR_BGR2BGRA);
  cv::addWeighted(cv::Mat::zeros(opaque_strip.size(), CV_8UC4), 0.2, opaque_strip, 0.8, 0.0, strip_over_clear);
}

void OverlayPainter::State::DrawOutlines(int frame, OverlayLayer& layer) {
  const auto draw = [&](OverlayLayer& on) {
    const CameraFrame& camera = demo.camera.At(frame);
    for (const Outline& outline : outlines)
      DrawWorldPolyline(on, camera, outline.points_W, outline.color, 1.0, Thickness(2.0), point_scratch, canvas,
                        false);
  };
  if (moving_camera) {
    draw(layer);
    return;
  }
  if (!outline_sprite_valid) {
    OverlayLayer clear;
    clear.Reset(width, height);
    draw(clear);
    outline_sprite = OverlaySprite::From(clear);
    outline_sprite_valid = true;
  }
  layer.Draw(outline_sprite);
}

bool OverlayPainter::State::NeedsGlLayer(const std::vector<int>& focus) const {
  for (int i : focus) {
    if (options.layers.poses && (start_pose[static_cast<size_t>(i)] || end_pose[static_cast<size_t>(i)])) return true;
    const SegmentDecision* d = decision_of[static_cast<size_t>(i)];
    if (options.layers.hulls && d != nullptr)
      for (int j : d->blocked)
        if (j >= 0 && j < static_cast<int>(hull_meshes.size()) && !hull_meshes[static_cast<size_t>(j)].empty())
          return true;
  }
  return false;
}

// The translucent 3-D layers of the focus segments: hulls they blocked and
// ghosts at s and q.
void OverlayPainter::State::AddGlLayer(const std::vector<int>& focus) {
  for (int i : focus) {
    const Segment& segment = demo.segments[static_cast<size_t>(i)];
    const SegmentDecision* d = decision_of[static_cast<size_t>(i)];
    if (options.layers.hulls && d != nullptr) {
      for (int j : d->blocked) {
        if (j < 0 || j >= static_cast<int>(hull_meshes.size()) || hull_meshes[static_cast<size_t>(j)].empty()) continue;
        TranslucentMesh hull;
        hull.mesh_W = hull_meshes[static_cast<size_t>(j)];
        hull.color = ObjectColor(demo.segments[static_cast<size_t>(j)].obj_id);
        hull.alpha = 0.3;
        scene.hulls.push_back(std::move(hull));
      }
    }
    if (options.layers.poses && demo.domain.FindObjectById(segment.obj_id) != nullptr)
      for (const auto* pose : {&start_pose[static_cast<size_t>(i)], &end_pose[static_cast<size_t>(i)]})
        if (*pose) scene.objects.emplace_back(segment.obj_id, **pose, ObjectColor(segment.obj_id), 0.35);
  }
}

// Puts the GL layer on the layer, which must still be transparent there:
// it is the first thing drawn over the video.
void OverlayPainter::State::PutGlLayer(int frame, const std::vector<int>& focus, OverlayLayer& layer) {
  if (!layer_valid || layer_focus != focus || (moving_camera && layer_frame != frame)) {
    scene = RenderScene{};
    scene.domain = &demo.domain;
    scene.draw_table = false;
    scene.draw_regions = false;
    AddGlLayer(focus);
    // One render over a transparent background gives the premultiplied
    // colour and the coverage that GL's blending accumulated.
    Gl().RenderPremultiplied(demo.camera.At(frame), scene, gl_layer);
    int x0 = gl_layer.cols, x1 = -1, y0 = gl_layer.rows, y1 = -1;
    for (int y = 0; y < gl_layer.rows; ++y) {
      const uchar* p = gl_layer.ptr<uchar>(y);
      for (int x = 0; x < gl_layer.cols; ++x, p += 4) {
        if ((p[0] | p[1] | p[2] | p[3]) != 0) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
      }
    }
    layer_box = x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    layer_valid = true;
    layer_focus = focus;
    layer_frame = frame;
  }
  if (layer_box.area() <= 0) return;
  if (layer.width() != gl_layer.cols || layer.height() != gl_layer.rows)
    throw std::invalid_argument("overlay: the layer is not the picture's size");
  gl_layer(layer_box).copyTo(layer.pixels()(layer_box));
  layer.Touch(layer_box);
}

void OverlayPainter::State::DrawTrajectories(int frame, int full_segment, OverlayLayer& layer) {
  const double fps = demo.tracks.fps > 0 ? demo.tracks.fps : 30.0;
  const double fade_frames = std::max(1.0, options.trajectory_fade_seconds * fps);
  const double min_alpha = std::clamp(options.trajectory_min_alpha, 0.0, 1.0);
  const auto level_of = [&](int point_frame) {
    const double freshness = std::max(0.0, 1.0 - (frame - point_frame) / fade_frames);
    return static_cast<int>(std::lround(freshness * (kAlphaLevels - 1)));
  };
  const CameraFrame& camera = demo.camera.At(frame);
  const int thickness = Thickness(2.5);
  const Segment* full = full_segment >= 0 ? &demo.segments[static_cast<size_t>(full_segment)] : nullptr;
  std::vector<Eigen::Vector3d> band;
  for (const auto& [obj_id, points] : trajectories) {
    // The explained segment's object is drawn to the segment's end: the
    // observed ξ the hypotheses are compared with.
    const int last_frame = full != nullptr && full->obj_id == obj_id ? std::max(frame, full->end_frame) : frame;
    const cv::Scalar color = ObjectColor(obj_id);
    int band_level = -1;
    band.clear();
    const auto flush = [&] {
      if (band.size() >= 2)
        DrawWorldPolyline(layer, camera, band, color, min_alpha + (1.0 - min_alpha) * band_level / (kAlphaLevels - 1),
                          thickness, point_scratch, canvas);
      band.clear();
    };
    for (const TrajectoryPoint& point : points) {
      if (point.frame > last_frame) break;
      const int level = point.frame > frame ? kAlphaLevels - 1 : level_of(point.frame);
      if (point.starts_run) {
        flush();
        band_level = level;
      }
      if (level != band_level) {
        // Neighbouring bands share a point, so the line stays unbroken.
        const std::optional<Eigen::Vector3d> joint = band.empty() ? std::nullopt : std::optional(band.back());
        flush();
        if (joint) band.push_back(*joint);
        band_level = level;
      }
      band.push_back(point.p_W);
    }
    if (last_frame == frame)
      if (auto X_WO = PoseAt(obj_id, frame); X_WO && !band.empty() && (X_WO->translation() - band.back()).norm() > 0.002)
        band.push_back(X_WO->translation());
    flush();
  }
}

// The RRT* paths of the segment's hypotheses and its s and q markers.
void OverlayPainter::State::DrawSegmentLines(int i, int frame, OverlayLayer& layer) {
  const CameraFrame& camera = demo.camera.At(frame);
  const SegmentDecision* d = decision_of[static_cast<size_t>(i)];
  if (options.layers.paths && d != nullptr) {
    for (const Hypothesis& h : d->hypotheses) {
      const cv::Scalar color = HypothesisColor(h.kind);
      DrawWorldPolyline(layer, camera, h.path_from_end, color, 0.65, Thickness(2.0), point_scratch, canvas);
      DrawWorldPolyline(layer, camera, h.path_from_start, color, 1.0, Thickness(3.0), point_scratch, canvas);
    }
  }
  if (options.layers.poses) {
    const cv::Scalar color = ObjectColor(demo.segments[static_cast<size_t>(i)].obj_id);
    for (int k = 0; k < 2; ++k) {
      const auto& pose = k == 0 ? start_pose[static_cast<size_t>(i)] : end_pose[static_cast<size_t>(i)];
      if (!pose) continue;
      const auto uv = ProjectToPixel(camera, pose->translation());
      if (!uv) continue;
      if (std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) continue;
      const cv::Point centre(static_cast<int>(std::lround(uv->x() * 16)), static_cast<int>(std::lround(uv->y() * 16)));
      const int radius = Thickness(6.0);
      const cv::Point pixel(centre.x >> kSubpixelBits, centre.y >> kSubpixelBits);
      layer.Touch(cv::Rect(pixel.x - radius - 2, pixel.y - radius - 2, 2 * radius + 5, 2 * radius + 5));
      cv::circle(layer.pixels(), centre, radius * 16,
                 k == 0 ? cv::Scalar(255, 255, 255, 255) : cv::Scalar(20, 20, 20, 255), cv::FILLED, cv::LINE_AA,
                 kSubpixelBits);
      cv::circle(layer.pixels(), centre, Thickness(4.0) * 16, Opaque(color), cv::FILLED, cv::LINE_AA, kSubpixelBits);
    }
  }
}

// The observations the track filter rejected: at this frame a red × where
// the tracker put the object, a dashed line to the pose used instead and the
// reason; fainter and smaller those of the frames before within the
// trajectories' fade (and, explaining a segment, those of its object within it).
void OverlayPainter::State::DrawRejected(int frame, int full_segment, OverlayLayer& layer) {
  if (rejected_marks.empty()) return;
  const double fps = demo.tracks.fps > 0 ? demo.tracks.fps : 30.0;
  const double fade_frames = std::max(1.0, options.trajectory_fade_seconds * fps);
  const CameraFrame& camera = demo.camera.At(frame);
  const Segment* full = full_segment >= 0 ? &demo.segments[static_cast<size_t>(full_segment)] : nullptr;
  const int last_frame = full != nullptr ? std::max(frame, full->end_frame) : frame;
  const cv::Scalar color = RejectedColor();
  const double half = std::max(4.0, 6.0 * scale);  // of the ×, pixels
  std::vector<const RejectedMark*> current;
  // The faint ones first, under this frame's.
  for (const RejectedMark& mark : rejected_marks) {
    if (mark.frame > last_frame) break;
    if (mark.frame == frame) {
      current.push_back(&mark);
      continue;
    }
    double alpha = 0.0;
    if (full != nullptr && full->obj_id == mark.obj_id && full->start_frame <= mark.frame && mark.frame <= full->end_frame)
      alpha = 0.5;
    else if (mark.frame < frame && frame - mark.frame < fade_frames)
      alpha = 0.2 + 0.35 * (1.0 - (frame - mark.frame) / fade_frames);
    if (alpha <= 0.0) continue;
    if (const auto uv = DrawablePixel(camera, mark.p_W))
      DrawStrokes(layer, CrossStrokes(*uv, 0.7 * half), color, alpha, Thickness(1.5), canvas);
  }
  const double font = FontScale(0.38);
  std::vector<cv::Rect> labels;
  for (const RejectedMark* mark : current) {
    const auto uv = DrawablePixel(camera, mark->p_W);
    const auto used = mark->used_W ? DrawablePixel(camera, *mark->used_W) : std::nullopt;
    if (uv && used) {
      DrawStrokes(layer,
                  DashStrokes(*uv, *used, cv::Size(width, height), 4.0, std::max(4.0, 6.0 * scale),
                              std::max(3.0, 4.0 * scale)),
                  color, 1.0, Thickness(1.0), canvas);
      // Where the track is instead, in the object's colour.
      const int radius = Thickness(2.5);
      const cv::Point centre = Subpixel(*used);
      const cv::Point pixel(centre.x >> kSubpixelBits, centre.y >> kSubpixelBits);
      layer.Touch(cv::Rect(pixel.x - radius - 3, pixel.y - radius - 3, 2 * radius + 7, 2 * radius + 7));
      cv::circle(layer.pixels(), centre, (radius + 1) << kSubpixelBits, cv::Scalar(25, 25, 25, 255), cv::FILLED,
                 cv::LINE_AA, kSubpixelBits);
      cv::circle(layer.pixels(), centre, radius << kSubpixelBits, Opaque(ObjectColor(mark->obj_id)), cv::FILLED,
                 cv::LINE_AA, kSubpixelBits);
    }
    if (!uv) continue;
    DrawStrokes(layer, CrossStrokes(*uv, half), color, 1.0, std::max(2, Thickness(2.5)), canvas);
    // The reason under the ×, kept in the picture and clear of the others.
    int baseline = 0;
    const cv::Size size = cv::getTextSize(mark->text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    const int x = std::clamp(static_cast<int>(std::lround(uv->x())) - size.width / 2, 1,
                             std::max(1, width - size.width - 1));
    const int y = std::clamp(static_cast<int>(std::lround(uv->y() + half + 4 * scale)) + size.height,
                             size.height + 1, height - baseline - 1);
    cv::Rect box(x, y - size.height, size.width, size.height + baseline);
    for (int tries = 0; tries < 8; ++tries) {
      const bool overlaps =
          std::any_of(labels.begin(), labels.end(), [&](const cv::Rect& other) { return (other & box).area() > 0; });
      if (!overlaps) break;
      box.y += size.height + baseline + 2;
    }
    labels.push_back(box);
    text.Draw(layer, mark->text, cv::Point(box.x, box.y + size.height), font, cv::Scalar(130, 130, 255), true);
  }
}

void OverlayPainter::State::DrawLabels(int frame, const std::vector<int>& focus, OverlayLayer& layer) {
  const double font = FontScale(0.45);
  const int thickness = 1;
  const CameraFrame& camera = demo.camera.At(frame);

  // Object names at the objects, with the moving segment's decision.
  for (const ObjectTrack& track : demo.tracks.tracks) {
    const auto X_WO = PoseAt(track.obj_id, frame);
    if (!X_WO) continue;
    const ObjectModel* model = demo.domain.FindObjectById(track.obj_id);
    const double top = model ? model->mesh.Bounds().max().z() : 0.05;
    const auto uv = ProjectToPixel(camera, X_WO->translation() + Eigen::Vector3d(0, 0, std::max(0.0, top) + 0.02));
    if (!uv) continue;
    std::string text = ObjectName(track.obj_id);
    for (int i : focus) {
      const Segment& s = demo.segments[static_cast<size_t>(i)];
      if (s.obj_id != track.obj_id) continue;
      const SegmentDecision* d = decision_of[static_cast<size_t>(i)];
      text += " [" + std::to_string(i) + ": " + (d ? d->decision : std::string("undecided")) + "]";
      if (i < static_cast<int>(demo.labels.size()) && !demo.labels[static_cast<size_t>(i)].empty())
        text += " label " + demo.labels[static_cast<size_t>(i)];
    }
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font, thickness, &baseline);
    const int x = std::clamp(static_cast<int>(std::lround(uv->x())) - size.width / 2, 1,
                             std::max(1, layer.width() - size.width - 1));
    const int y = std::clamp(static_cast<int>(std::lround(uv->y())), size.height + 1, layer.height() - 1);
    this->text.Draw(layer, text, cv::Point(x, y), font, ObjectColor(track.obj_id), true);
  }

  // s and q beside their markers.
  if (options.layers.poses)
    for (int i : focus) {
      for (int k = 0; k < 2; ++k) {
        const auto& pose = k == 0 ? start_pose[static_cast<size_t>(i)] : end_pose[static_cast<size_t>(i)];
        if (!pose) continue;
        if (auto uv = ProjectToPixel(camera, pose->translation()); uv && std::abs(uv->x()) < 1e5 && std::abs(uv->y()) < 1e5)
          text.Draw(layer, k == 0 ? "s" : "q",
                    cv::Point(static_cast<int>(std::lround(uv->x() + 8 * scale)),
                              static_cast<int>(std::lround(uv->y() + 14 * scale))),
                    font, cv::Scalar(255, 255, 255), true);
      }
    }

  // The header: which demo, frame and run; only the frame number changes.
  const std::string prefix = "demo " + demo.demo_id + "  frame ";
  const std::string number = std::to_string(frame);
  std::string suffix = "/" + std::to_string(demo.tracks.num_frames - 1);
  if (!demo.run_text.empty()) suffix += "  " + demo.run_text;
  const double header_font = FontScale(0.42);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(prefix + number + suffix, cv::FONT_HERSHEY_SIMPLEX, header_font, thickness,
                                        &baseline);
  const int line = size.height + baseline;
  layer.Shade(cv::Rect(0, 0, size.width + 8, line + 4), 0.35);
  const cv::Scalar header_color(235, 235, 235);
  text.Draw(layer, prefix, cv::Point(4, line), header_font, header_color, false);
  int x = 4 + cv::getTextSize(prefix, cv::FONT_HERSHEY_SIMPLEX, header_font, 1, &baseline).width - 1;
  x = text.DrawByCharacter(layer, number, cv::Point(x, line), header_font, header_color);
  text.Draw(layer, suffix, cv::Point(x, line), header_font, header_color, false);
}

void OverlayPainter::State::DrawTimeline(int frame, OverlayLayer& layer) {
  const cv::Rect rect(0, height - strip_height, width, strip_height);
  cv::Mat roi = layer.pixels()(rect);
  if (layer.IsClear(rect))
    strip_over_clear.copyTo(roi);
  else
    cv::addWeighted(roi, 0.2, opaque_strip, 0.8, 0.0, roi);
  layer.Touch(rect);
  // Atoms appear on the strip as they become true.
  std::vector<const Onset*> recent;
  for (const Onset& onset : onsets) {
    if (onset.frame > frame) break;
    const int x = StripX(onset.frame);
    cv::line(roi, cv::Point(x, tick_y0), cv::Point(x, strip_height - 2), cv::Scalar(255, 255, 255, 255), 1);
    recent.push_back(&onset);
  }
  const int x = StripX(frame);
  cv::line(roi, cv::Point(x, 0), cv::Point(x, strip_height - 1), cv::Scalar(255, 255, 255, 255),
           std::max(1, static_cast<int>(std::lround(2 * scale))));
  // The newest atoms that became true, just above the strip.
  const double font = FontScale(0.4);
  int baseline = 0;
  const int line = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).height + baseline + 2;
  int y = height - strip_height - 4;
  const size_t shown = std::min<size_t>(recent.size(), 3);
  for (size_t k = 0; k < shown; ++k, y -= line) {
    const Onset& onset = *recent[recent.size() - 1 - k];
    text.Draw(layer, "+" + onset.atom + " @" + std::to_string(onset.frame), cv::Point(4, y), font,
              k == 0 ? cv::Scalar(255, 255, 255) : cv::Scalar(190, 190, 190), true);
  }
}

void OverlayPainter::State::DrawNumbers(int i, OverlayLayer& layer) {
  const Segment& s = demo.segments[static_cast<size_t>(i)];
  const SegmentDecision* d = decision_of[static_cast<size_t>(i)];
  struct Line {
    std::string text;
    cv::Scalar color;
  };
  const cv::Scalar plain(235, 235, 235);
  std::vector<Line> lines;
  lines.push_back({"segment " + std::to_string(i) + ": " + ObjectName(s.obj_id) + ", frames " +
                       std::to_string(s.start_frame) + "-" + std::to_string(s.end_frame),
                   ObjectColor(s.obj_id)});
  if (d == nullptr) {
    lines.push_back({"no decision in this run", plain});
  } else {
    std::string predicates;
    for (const auto& atom : d->task_predicates) predicates += (predicates.empty() ? "" : ", ") + atom;
    lines.push_back({"task predicates: " + (predicates.empty() ? std::string("none") : predicates), plain});
    if (!d->blocked.empty()) {
      std::string blocked, unblocks;
      for (int j : d->blocked) blocked += (blocked.empty() ? "" : ", ") + std::to_string(j);
      for (int j : d->unblocks) unblocks += (unblocks.empty() ? "" : ", ") + std::to_string(j);
      lines.push_back({"blocked segment " + blocked + "; clears " + (unblocks.empty() ? std::string("none") : unblocks),
                       plain});
    }
    lines.push_back({"C(xi) = " + Number(d->observed_cost, 3) + " m", plain});
    for (const Hypothesis& h : d->hypotheses) {
      const std::string name = h.kind == HypothesisKind::kTask ? "task " + h.atom : std::string("motion (clear)");
      lines.push_back({name + ": C*(s->g) " + Number(h.cost_from_start, 3) + "  C*(q->g) " +
                           Number(h.cost_from_end, 3) + "  log P(xi|g) " + Number(h.log_likelihood, 3),
                       HypothesisColor(h.kind)});
    }
    lines.push_back({"decision: " + d->decision + "  margin " + Number(d->margin, 3), DecisionColor(d->decision)});
  }
  if (i < static_cast<int>(demo.labels.size()) && !demo.labels[static_cast<size_t>(i)].empty())
    lines.push_back({"label: " + demo.labels[static_cast<size_t>(i)], plain});

  const double font = FontScale(0.42);
  int baseline = 0;
  const int line_height = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).height + baseline + 3;
  int widest = 0;
  for (const Line& l : lines) widest = std::max(widest, cv::getTextSize(l.text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width);
  const int top = line_height + 6;  // below the header
  const cv::Rect panel(0, top, widest + 10, line_height * static_cast<int>(lines.size()) + 6);
  layer.Shade(panel, 0.3);
  // The strokes stay within the panel but for a pixel of antialiasing.
  layer.Touch(cv::Rect(panel.x, panel.y - 2, panel.width + 2, panel.height + 4));
  int y = top + line_height;
  for (const Line& l : lines) {
    cv::putText(layer.pixels(), l.text, cv::Point(5, y - 2), cv::FONT_HERSHEY_SIMPLEX, font, Opaque(l.color), 1,
                cv::LINE_AA);
    y += line_height;
  }
}

// The picture under the overlay: the video frame, or without one the scene
// rendered at the frame's poses with the GL layer in the same pass.
void OverlayPainter::State::Background(int frame, const std::vector<int>& focus, const cv::Mat* background,
                                       cv::Mat& image) {
  if (background != nullptr) {
    if (background->empty() || background->depth() != CV_8U)
      throw std::invalid_argument("overlay: the background must be a non-empty 8-bit image");
    const cv::Mat* bgr = background;
    cv::Mat converted;
    if (background->channels() != 3) {
      cv::cvtColor(*background, converted,
                   background->channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
      bgr = &converted;
    }
    if (bgr->cols != width || bgr->rows != height)
      cv::resize(*bgr, image, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
    else if (bgr != &image)
      bgr->copyTo(image);
    return;
  }
  scene = RenderScene{};
  scene.domain = &demo.domain;
  scene.clear_color = cv::Scalar(235, 235, 235);
  for (const ObjectTrack& track : demo.tracks.tracks)
    if (demo.domain.FindObjectById(track.obj_id) != nullptr)
      if (auto X_WO = PoseAt(track.obj_id, frame)) scene.objects.emplace_back(track.obj_id, *X_WO);
  AddGlLayer(focus);
  Gl().Render(demo.camera.At(frame), scene, image);
}

// Everything drawn over the picture, on the (cleared) layer; `gl_layer`:
// with the translucent 3-D layer, which a rendered background already has.
void OverlayPainter::State::DrawOverlay(int frame, const std::vector<int>& focus, int full_segment, bool gl_layer,
                                        OverlayLayer& layer) {
  const OverlayLayers& layers = options.layers;
  layer.Reset(width, height);
  if (gl_layer && NeedsGlLayer(focus)) PutGlLayer(frame, focus, layer);
  const CameraFrame& camera = demo.camera.At(frame);
  if (layers.regions) DrawOutlines(frame, layer);
  if (layers.trajectories) DrawTrajectories(frame, full_segment, layer);
  for (int i : focus) DrawSegmentLines(i, frame, layer);
  if (layers.rejected) DrawRejected(frame, full_segment, layer);
  if (layers.regions)
    for (const Outline& outline : outlines) {
      const auto uv = ProjectToPixel(camera, outline.centroid_W);
      if (!uv || std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) continue;
      const double font = FontScale(0.4);
      int baseline = 0;
      const cv::Size size = cv::getTextSize(outline.name, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
      text.Draw(layer, outline.name,
                cv::Point(static_cast<int>(std::lround(uv->x())) - size.width / 2,
                          static_cast<int>(std::lround(uv->y())) + size.height / 2),
                font, RegionColor(outline.name), true);
    }
  if (layers.timeline) DrawTimeline(frame, layer);
  if (layers.labels) DrawLabels(frame, focus, layer);
}

std::vector<int> OverlayPainter::State::FocusAt(int frame) const {
  std::vector<int> focus;
  for (size_t i = 0; i < demo.segments.size(); ++i)
    if (demo.segments[i].start_frame <= frame && frame <= demo.segments[i].end_frame)
      focus.push_back(static_cast<int>(i));
  return focus;
}

PendingRenderer::PendingRenderer(const RendererOptions& options)
    : options_(options), future_(std::async(std::launch::async, [options] {
        pthread_setname_np(pthread_self(), "motive-gl-start");  // for top and perf
        auto renderer = std::make_unique<Renderer>(options);
        renderer->WarmUp();
        renderer->ReleaseContext();  // the painter's thread binds it
        return renderer;
      })) {}

std::unique_ptr<Renderer> PendingRenderer::Take() {
  if (!future_.valid()) throw RenderError("overlay: the pending renderer was taken already");
  return future_.get();
}

bool OverlayNeedsGlOverVideo(const OverlayDemo& demo, const OverlayLayers& layers) {
  if (layers.poses && !demo.segments.empty()) return true;
  if (layers.hulls)
    for (const SegmentDecision& d : demo.decisions)
      if (!d.blocked.empty()) return true;
  return false;
}

RendererOptions OverlayRendererOptions(const OverlayDemo& demo, const OverlayOptions& options) {
  RendererOptions renderer;
  renderer.width = options.width > 0 ? options.width : demo.camera.width;
  renderer.height = options.height > 0 ? options.height : demo.camera.height;
  renderer.msaa_samples = options.msaa_samples;
  return renderer;
}

namespace {

// What a painter needs of a demo: frames, a camera, segments within the
// frames, and the evidence it draws (OverlayDemo::evidence).
void CheckDemo(const OverlayDemo& demo) {
  const std::string name = "overlay: demo " + demo.demo_id;
  const int num_frames = demo.tracks.num_frames;
  const size_t num_segments = demo.segments.size();
  if (num_frames <= 0) throw std::invalid_argument(name + " has no frames");
  if (demo.camera.frames.empty()) throw std::invalid_argument(name + " has no camera");
  for (const Segment& s : demo.segments)
    if (s.start_frame < 0 || s.end_frame >= num_frames || s.end_frame < s.start_frame)
      throw std::invalid_argument(name + " has a segment over frames " + std::to_string(s.start_frame) + "-" +
                                  std::to_string(s.end_frame) + " outside its " + std::to_string(num_frames) +
                                  " frames");
  const OverlayEvidence& evidence = demo.evidence;
  const std::string missing = " (OverlayDemo::evidence is required: ComputeOverlayEvidence fills it)";
  if (evidence.timeline.atoms.size() != static_cast<size_t>(num_frames))
    throw std::invalid_argument(name + " is missing its predicate timeline: it has " +
                                std::to_string(evidence.timeline.atoms.size()) + " frames of atoms for " +
                                std::to_string(num_frames) + " frames" + missing);
  if (evidence.start_poses.size() != num_segments || evidence.end_poses.size() != num_segments)
    throw std::invalid_argument(name + " is missing the start and end poses of its segments: it has " +
                                std::to_string(evidence.start_poses.size()) + " and " +
                                std::to_string(evidence.end_poses.size()) + " for " + std::to_string(num_segments) +
                                " segments" + missing);
  for (const SegmentDecision& d : demo.decisions) {
    if (d.segment_index < 0 || d.segment_index >= static_cast<int>(num_segments)) continue;
    for (int j : d.blocked)
      if (j >= 0 && j < static_cast<int>(num_segments) && static_cast<size_t>(j) >= evidence.swept_hulls.size())
        throw std::invalid_argument(name + " is missing the swept hull of segment " + std::to_string(j) +
                                    ", which segment " + std::to_string(d.segment_index) + " blocked: it has " +
                                    std::to_string(evidence.swept_hulls.size()) + " swept hulls for " +
                                    std::to_string(num_segments) + " segments" + missing);
  }
}

}  // namespace

OverlayPainter::OverlayPainter(OverlayDemo demo, const OverlayOptions& options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.demo = std::move(demo);
  s.options = options;
  CheckDemo(s.demo);
  s.width = options.width > 0 ? options.width : s.demo.camera.width;
  s.height = options.height > 0 ? options.height : s.demo.camera.height;
  if (s.width <= 0 || s.height <= 0)
    throw std::invalid_argument("overlay: demo " + s.demo.demo_id + " has no image size (camera width and height)");
  s.renderer_options = OverlayRendererOptions(s.demo, options);
  const RendererOptions& wanted = s.renderer_options;
  if (options.renderer && options.renderer->options().width == wanted.width &&
      options.renderer->options().height == wanted.height &&
      options.renderer->options().msaa_samples == wanted.msaa_samples)
    s.pending_renderer = options.renderer;  // started by the caller
  else if (OverlayNeedsGlOverVideo(s.demo, options.layers))
    s.pending_renderer = std::make_shared<PendingRenderer>(wanted);  // now, beside the precomputing
  s.scale = s.height / 480.0;
  s.Precompute();
}

OverlayPainter::~OverlayPainter() = default;

namespace {

void CheckFrameIndex(int frame, int num_frames, const std::string& demo_id) {
  if (frame < 0 || frame >= num_frames)
    throw std::out_of_range("frame " + std::to_string(frame) + " is outside demo " + demo_id + " (frames 0-" +
                            std::to_string(num_frames - 1) + ")");
}

}  // namespace

void OverlayPainter::DrawFrame(int frame, const cv::Mat* background, cv::Mat& image_bgr) {
  State& s = *state_;
  CheckFrameIndex(frame, s.demo.tracks.num_frames, s.demo.demo_id);
  const std::vector<int> focus = s.FocusAt(frame);
  s.Background(frame, focus, background, image_bgr);
  s.DrawOverlay(frame, focus, -1, background != nullptr, s.layer);
  s.layer.CompositeOver(image_bgr);
}

void OverlayPainter::DrawLayer(int frame, OverlayLayer& layer) {
  State& s = *state_;
  CheckFrameIndex(frame, s.demo.tracks.num_frames, s.demo.demo_id);
  s.DrawOverlay(frame, s.FocusAt(frame), -1, true, layer);
}

void OverlayPainter::DrawExplanation(int segment_index, const cv::Mat* background, cv::Mat& image_bgr) {
  State& s = *state_;
  if (segment_index < 0 || segment_index >= static_cast<int>(s.demo.segments.size()))
    throw std::out_of_range("demo " + s.demo.demo_id + " has no segment " + std::to_string(segment_index) + " (it has " +
                            std::to_string(s.demo.segments.size()) + ")");
  const int frame = KeyFrame(segment_index);
  const std::vector<int> focus = {segment_index};
  s.Background(frame, focus, background, image_bgr);
  s.DrawOverlay(frame, focus, segment_index, background != nullptr, s.layer);
  s.DrawNumbers(segment_index, s.layer);
  s.layer.CompositeOver(image_bgr);
}

int OverlayPainter::KeyFrame(int segment_index) const {
  return state_->demo.segments.at(static_cast<size_t>(segment_index)).start_frame;
}
int OverlayPainter::num_frames() const { return state_->demo.tracks.num_frames; }
int OverlayPainter::width() const { return state_->width; }
int OverlayPainter::height() const { return state_->height; }
const OverlayDemo& OverlayPainter::demo() const { return state_->demo; }

}  // namespace motive
