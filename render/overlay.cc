// The painter of render/overlay.h: per demo, what does not change per frame
// is prepared once (overlay_marks, overlay_trajectories, overlay_timeline),
// and per frame the layers are drawn on an OverlayLayer (overlay_strokes,
// text_sprites, the 3-D layer through overlay_gl).
#include "render/overlay.h"

#include "reasoning/text_format.h"
#include "render/overlay_layer.h"
#include "render/overlay_marks.h"
#include "render/overlay_strokes.h"
#include "render/label_placer.h"
#include "render/overlay_recognition.h"
#include "render/overlay_timeline.h"
#include "render/overlay_trajectories.h"
#include "render/text_sprites.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace motive {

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

// Bright yellow in a dark ring: no object's colour (the palette's olive is darker) and no decision's.
cv::Scalar CorrectedColor() { return cv::Scalar(0, 235, 255); }

namespace {

constexpr int kAlphaLevels = 8;  // fading trajectories are drawn in this many bands

// A filled dot at `centre` (1/16 pixel): `inner_color` within `inner_radius`
// pixels over `outer_color` within `outer_radius`.
void DrawDot(OverlayLayer& layer, cv::Point centre, int outer_radius, const cv::Scalar& outer_color, int inner_radius,
             const cv::Scalar& inner_color) {
  const cv::Point pixel(centre.x >> kSubpixelBits, centre.y >> kSubpixelBits);
  layer.Touch(cv::Rect(pixel.x - outer_radius - 2, pixel.y - outer_radius - 2, 2 * outer_radius + 5,
                       2 * outer_radius + 5));
  cv::circle(layer.pixels(), centre, outer_radius << kSubpixelBits, outer_color, cv::FILLED, cv::LINE_AA,
             kSubpixelBits);
  cv::circle(layer.pixels(), centre, inner_radius << kSubpixelBits, inner_color, cv::FILLED, cv::LINE_AA,
             kSubpixelBits);
}

std::string Number(double value, int digits = 2) { return FormatFixed(value, digits, {"n/a", "inf", "-inf"}); }

}  // namespace

// Per frame, only cheap work, all of it on an OverlayLayer (premultiplied
// BGRA, composited over the picture at the end, or straight onto a video's
// decoded Y'CbCr planes by the caller): the 3-D layers that change at most
// at segment boundaries (translucent hulls and ghosts, which need GL's depth
// and shading) are rendered once per change over a transparent background
// and copied in (GlLayerCache); lines, markers and text are projected through
// the camera and drawn with OpenCV's antialiasing (overlay_strokes,
// TextSprites), region outlines once while the camera stays put, the
// timeline strip once (OverlayTimeline). On llvmpipe a full GL pass per
// frame would cost several times the video's decoding and encoding.
struct OverlayPainter::State {
  OverlayDemo demo;
  OverlayOptions options;
  int width = 0, height = 0;
  OverlayScale sizes;  ///< line widths and fonts follow the image height
  bool moving_camera = false;
  // The renderer is made on a thread of its own (loading the GL driver and
  // compiling shaders is the dearest step before the first frame) while the
  // painter precomputes and draws the frames that need no GL; Gl() waits.
  // When no frame over video needs GL, it starts on the first call (a demo
  // without video).
  LazyRenderer renderer;
  Renderer& Gl() { return renderer.Get(); }

  std::vector<const SegmentDecision*> decision_of;  ///< per segment; null without one
  std::vector<TriangleMesh> hull_meshes;            ///< per segment; empty when not needed
  std::vector<std::pair<int, std::vector<TrajectoryPoint>>> trajectories;  ///< per object
  std::vector<std::pair<int, std::vector<TrajectoryPoint>>> corrected;     ///< per object with poses corrected by hand
  std::vector<RegionOutline> outlines;
  std::vector<RejectedMark> rejected_marks;  ///< every track's, in frame order
  OverlayTimeline timeline;
  RecognitionStrip recognition_strip;  ///< empty when the layer is off or no decision has a recognition
  std::optional<cv::Rect> recognition_plot;  ///< where the last explanation drew its plot
  // The region outlines as drawn over a clear layer, while the camera is fixed.
  OverlaySprite outline_sprite;
  bool outline_sprite_valid = false;
  GlLayerCache gl_cache;

  RenderScene scene;  ///< reused
  OverlayLayer layer;  ///< DrawFrame's and DrawExplanation's
  std::vector<cv::Point> point_scratch;
  OverlayLayer canvas;  ///< scratch for translucent lines
  TextSprites text;
  LabelPlacer placer{cv::Size(0, 0)};  ///< the frame's labels and reserved areas (DrawOverlay)

  /// s and q of segment i (OverlayDemo::evidence).
  const std::optional<Eigen::Isometry3d>& StartPose(int i) const {
    return demo.evidence.start_poses[static_cast<size_t>(i)];
  }
  const std::optional<Eigen::Isometry3d>& EndPose(int i) const {
    return demo.evidence.end_poses[static_cast<size_t>(i)];
  }
  std::string ObjectName(int obj_id) const { return OverlayObjectName(demo.domain, obj_id); }
  std::optional<Eigen::Isometry3d> PoseAt(int obj_id, int frame) const {
    const ObjectTrack* track = demo.tracks.Find(obj_id);
    if (track == nullptr || frame < 0 || frame >= static_cast<int>(track->samples.size())) return std::nullopt;
    const PoseSample& sample = track->samples[static_cast<size_t>(frame)];
    if (!sample.known()) return std::nullopt;
    return sample.X_WO;
  }

  void Precompute();
  void DrawOutlines(int frame, OverlayLayer& layer);
  bool NeedsGlLayer(const std::vector<int>& focus) const;
  void AddGlLayer(const std::vector<int>& focus);
  void PutGlLayer(int frame, const std::vector<int>& focus, OverlayLayer& layer);
  void DrawTrajectories(int frame, int full_segment, OverlayLayer& layer);
  void DrawSegmentLines(int segment_index, int frame, OverlayLayer& layer);
  void DrawRejected(int frame, int full_segment, OverlayLayer& layer);
  void Background(int frame, const std::vector<int>& focus, const cv::Mat* background, cv::Mat& image);
  void DrawOverlay(int frame, const std::vector<int>& focus, int full_segment, bool gl_layer, OverlayLayer& layer);
  void DrawLabels(int frame, const std::vector<int>& focus, OverlayLayer& layer);
  /// The header line (demo, frame, run) of frame `frame`: its three parts and the shaded box behind them.
  struct Header {
    std::string prefix, number, suffix;
    double font = 0;
    int line = 0;
    cv::Rect box;
  };
  Header HeaderAt(int frame) const;
  /// Draws `text` (outlined or not) with its baseline preferably at `origin`, moved by `placer` off every
  /// other label and reserved area; left out when there is no room anywhere.
  void PlaceText(OverlayLayer& layer, const std::string& text, cv::Point origin, double font, const cv::Scalar& color,
                 bool outlined);
  /// The explanation's numbers of segment `segment_index` in a panel beside `picture` (to its right, dark, as
  /// high as the picture or the text), into `out`: the picture itself is left whole.
  /// With the recognition layer and a decision that has a recognition, its plot under the numbers
  /// (recognition_plot says where).
  void PutNumbersBeside(int segment_index, const cv::Mat& picture, cv::Mat& out);
  std::vector<int> FocusAt(int frame) const;
};

void OverlayPainter::State::Precompute() {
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
  for (const ObjectTrack& track : demo.tracks.tracks) {
    trajectories.emplace_back(track.obj_id, SimplifiedTrajectory(track));
    if (auto points = CorrectedPoints(track); !points.empty()) corrected.emplace_back(track.obj_id, std::move(points));
  }
  rejected_marks = RejectedMarks(demo.domain, demo.tracks, demo.tracks.num_frames);
  outlines = RegionOutlines(demo.domain);
  std::vector<int> rejected_frames;
  if (options.layers.rejected)
    for (const RejectedMark& mark : rejected_marks) rejected_frames.push_back(mark.frame);
  if (options.layers.recognition)
    recognition_strip = RecognitionStrip(width, height, sizes, demo.segments, decision_of);
  // The timeline goes over the recognition's strip.
  timeline = OverlayTimeline(width, height, sizes, demo.tracks.num_frames, demo.segments, decision_of, rejected_frames,
                             demo.evidence.timeline, recognition_strip.strip_height());
}

void OverlayPainter::State::DrawOutlines(int frame, OverlayLayer& layer) {
  const auto draw = [&](OverlayLayer& on) {
    const CameraFrame& camera = demo.camera.At(frame);
    for (const RegionOutline& outline : outlines)
      DrawWorldPolyline(on, camera, outline.points_W, outline.color, 1.0, sizes.Thickness(2.0), point_scratch, canvas,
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
    if (options.layers.poses && (StartPose(i) || EndPose(i))) return true;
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
      for (const auto* pose : {&StartPose(i), &EndPose(i)})
        if (*pose) scene.objects.emplace_back(segment.obj_id, **pose, ObjectColor(segment.obj_id), 0.35);
  }
}

// Puts the GL layer on the layer, which must still be transparent there:
// it is the first thing drawn over the video.
void OverlayPainter::State::PutGlLayer(int frame, const std::vector<int>& focus, OverlayLayer& layer) {
  gl_cache.Put(
      frame, focus, moving_camera,
      [&](cv::Mat& premultiplied) {
        scene = RenderScene{};
        scene.domain = &demo.domain;
        scene.draw_table = false;
        scene.draw_regions = false;
        AddGlLayer(focus);
        Gl().RenderPremultiplied(demo.camera.At(frame), scene, premultiplied);
      },
      layer);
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
  const int thickness = sizes.Thickness(2.5);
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
  // The poses corrected by hand, over the lines: a yellow dot in a dark ring each.
  for (const auto& [obj_id, points] : corrected) {
    const int last_frame = full != nullptr && full->obj_id == obj_id ? std::max(frame, full->end_frame) : frame;
    for (const TrajectoryPoint& point : points) {
      if (point.frame > last_frame) break;
      if (const auto uv = DrawablePixel(camera, point.p_W))
        DrawDot(layer, Subpixel(*uv), sizes.Thickness(5.0), cv::Scalar(20, 20, 20, 255), sizes.Thickness(3.5),
                Opaque(CorrectedColor()));
    }
  }
}

// The RRT* paths of the segment's hypotheses and its s and q markers.
void OverlayPainter::State::DrawSegmentLines(int i, int frame, OverlayLayer& layer) {
  const CameraFrame& camera = demo.camera.At(frame);
  const SegmentDecision* d = decision_of[static_cast<size_t>(i)];
  if (options.layers.paths && d != nullptr) {
    for (const Hypothesis& h : d->hypotheses) {
      const cv::Scalar color = HypothesisColor(h.kind);
      DrawWorldPolyline(layer, camera, h.path_from_end, color, 0.65, sizes.Thickness(2.0), point_scratch, canvas);
      DrawWorldPolyline(layer, camera, h.path_from_start, color, 1.0, sizes.Thickness(3.0), point_scratch, canvas);
    }
  }
  if (options.layers.poses) {
    const cv::Scalar color = ObjectColor(demo.segments[static_cast<size_t>(i)].obj_id);
    for (int k = 0; k < 2; ++k) {
      const auto& pose = k == 0 ? StartPose(i) : EndPose(i);
      if (!pose) continue;
      const auto uv = DrawablePixel(camera, pose->translation());
      if (!uv) continue;
      const cv::Scalar ring = k == 0 ? cv::Scalar(255, 255, 255, 255) : cv::Scalar(20, 20, 20, 255);
      DrawDot(layer, Subpixel(*uv), sizes.Thickness(6.0), ring, sizes.Thickness(4.0), Opaque(color));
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
  const double half = std::max(4.0, 6.0 * sizes.scale);  // of the ×, pixels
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
      DrawStrokes(layer, CrossStrokes(*uv, 0.7 * half), color, alpha, sizes.Thickness(1.5), canvas);
  }
  const double font = sizes.FontScale(0.38);
  for (const RejectedMark* mark : current) {
    const auto uv = DrawablePixel(camera, mark->p_W);
    const auto used = mark->used_W ? DrawablePixel(camera, *mark->used_W) : std::nullopt;
    if (uv && used) {
      DrawStrokes(layer,
                  DashStrokes(*uv, *used, cv::Size(width, height), 4.0, std::max(4.0, 6.0 * sizes.scale),
                              std::max(3.0, 4.0 * sizes.scale)),
                  color, 1.0, sizes.Thickness(1.0), canvas);
      // Where the track is instead, in the object's colour.
      const int radius = sizes.Thickness(2.5);
      DrawDot(layer, Subpixel(*used), radius + 1, cv::Scalar(25, 25, 25, 255), radius,
              Opaque(ObjectColor(mark->obj_id)));
    }
    if (!uv) continue;
    DrawStrokes(layer, CrossStrokes(*uv, half), color, 1.0, std::max(2, sizes.Thickness(2.5)), canvas);
    // The reason under the ×, clear of every other label.
    int baseline = 0;
    const cv::Size size = cv::getTextSize(mark->text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    PlaceText(layer, mark->text,
              cv::Point(static_cast<int>(std::lround(uv->x())) - size.width / 2,
                        static_cast<int>(std::lround(uv->y() + half + 4 * sizes.scale)) + size.height),
              font, cv::Scalar(130, 130, 255), true);
  }
}

void OverlayPainter::State::DrawLabels(int frame, const std::vector<int>& focus, OverlayLayer& layer) {
  const double font = sizes.FontScale(0.45);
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
    PlaceText(layer, text, cv::Point(static_cast<int>(std::lround(uv->x())) - size.width / 2,
                                     static_cast<int>(std::lround(uv->y()))),
              font, ObjectColor(track.obj_id), true);
  }

  // s and q beside their markers.
  if (options.layers.poses)
    for (int i : focus) {
      for (int k = 0; k < 2; ++k) {
        const auto& pose = k == 0 ? StartPose(i) : EndPose(i);
        if (!pose) continue;
        if (auto uv = ProjectToPixel(camera, pose->translation()); uv && std::abs(uv->x()) < 1e5 && std::abs(uv->y()) < 1e5)
          PlaceText(layer, k == 0 ? "s" : "q",
                    cv::Point(static_cast<int>(std::lround(uv->x() + 8 * sizes.scale)),
                              static_cast<int>(std::lround(uv->y() + 14 * sizes.scale))),
                    font, cv::Scalar(255, 255, 255), true);
      }
    }

  // The header: which demo, frame and run (its box is reserved in DrawOverlay); only the frame number changes.
  const Header header = HeaderAt(frame);
  layer.Shade(header.box, 0.35);
  const cv::Scalar header_color(235, 235, 235);
  text.Draw(layer, header.prefix, cv::Point(4, header.line), header.font, header_color, false);
  int baseline = 0;
  int x = 4 + cv::getTextSize(header.prefix, cv::FONT_HERSHEY_SIMPLEX, header.font, 1, &baseline).width - 1;
  x = text.DrawByCharacter(layer, header.number, cv::Point(x, header.line), header.font, header_color);
  text.Draw(layer, header.suffix, cv::Point(x, header.line), header.font, header_color, false);
}

OverlayPainter::State::Header OverlayPainter::State::HeaderAt(int frame) const {
  Header h;
  h.prefix = "demo " + demo.demo_id + "  frame ";
  h.number = std::to_string(frame);
  h.suffix = "/" + std::to_string(demo.tracks.num_frames - 1);
  if (!demo.run_text.empty()) h.suffix += "  " + demo.run_text;
  h.font = sizes.FontScale(0.42);
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(h.prefix + h.number + h.suffix, cv::FONT_HERSHEY_SIMPLEX, h.font, 1, &baseline);
  h.line = size.height + baseline;
  h.box = cv::Rect(0, 0, size.width + 8, h.line + 4);
  return h;
}

void OverlayPainter::State::PlaceText(OverlayLayer& layer, const std::string& label, cv::Point origin, double font,
                                      const cv::Scalar& color, bool outlined) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
  const int pad = outlined ? 2 : 1;  // the outline and the antialiasing reach this far
  const auto box = placer.Place(cv::Size(size.width + 2 * pad, size.height + baseline + 2 * pad),
                                cv::Point(origin.x - pad, origin.y - size.height - pad));
  if (!box) return;
  text.Draw(layer, label, cv::Point(box->x + pad, box->y + pad + size.height), font, color, outlined);
}

void OverlayPainter::State::PutNumbersBeside(int i, const cv::Mat& picture, cv::Mat& out) {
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
    if (options.layers.recognition && d->recognition) {
      const Recognition& r = *d->recognition;
      lines.push_back({r.recognized_frame ? "recognized at frame " + std::to_string(*r.recognized_frame) + " (" +
                                                Number(100.0 * r.recognized_fraction.value_or(0.0), 0) +
                                                "% of the motion)"
                                          : std::string("never recognized before the end"),
                       plain});
    }
  }
  if (i < static_cast<int>(demo.labels.size()) && !demo.labels[static_cast<size_t>(i)].empty())
    lines.push_back({"label: " + demo.labels[static_cast<size_t>(i)], plain});

  const double font = sizes.FontScale(0.42);
  int baseline = 0;
  const int line_height = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).height + baseline + 3;
  int widest = 0;
  for (const Line& l : lines) widest = std::max(widest, cv::getTextSize(l.text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width);
  const int margin = std::max(4, static_cast<int>(std::lround(6 * sizes.scale)));
  const int text_bottom = line_height * static_cast<int>(lines.size()) + 2 * margin;
  // The recognition's plot under the numbers, as wide as they are (or as it needs).
  recognition_plot.reset();
  const Recognition* recognition =
      options.layers.recognition && d != nullptr && d->recognition && !d->recognition->frames.empty()
          ? &*d->recognition
          : nullptr;
  cv::Size plot_size(0, 0);
  if (recognition != nullptr) plot_size = RecognitionPlot::PreferredSize(widest, picture.rows, sizes);
  const int panel_width = std::max(widest, plot_size.width) + 2 * margin;
  const int plot_top = text_bottom + line_height / 2;
  const int rows = std::max(picture.rows, recognition != nullptr ? plot_top + plot_size.height + margin : text_bottom);
  out.create(rows, picture.cols + panel_width, CV_8UC3);
  out.setTo(cv::Scalar(38, 38, 38));
  picture.copyTo(out(cv::Rect(0, 0, picture.cols, picture.rows)));
  int y = margin + line_height;
  for (const Line& l : lines) {
    cv::putText(out, l.text, cv::Point(picture.cols + margin, y - 3), cv::FONT_HERSHEY_SIMPLEX, font,
                cv::Scalar(l.color[0], l.color[1], l.color[2]), 1, cv::LINE_AA);
    y += line_height;
  }
  if (recognition != nullptr) {
    const cv::Rect area(picture.cols + margin, plot_top, plot_size.width, plot_size.height);
    RecognitionPlot(*recognition, area, sizes).Draw(out);
    recognition_plot = area;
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
  // Every label of the frame is placed clear of the others, of the header and of the timeline.
  placer = LabelPlacer(cv::Size(width, height));
  if (layers.labels) placer.Reserve(HeaderAt(frame).box);
  if (layers.timeline)
    for (const cv::Rect& area : timeline.Areas(frame)) placer.Reserve(area);
  if (!recognition_strip.empty()) placer.Reserve(recognition_strip.Area());
  if (gl_layer && NeedsGlLayer(focus)) PutGlLayer(frame, focus, layer);
  const CameraFrame& camera = demo.camera.At(frame);
  if (layers.regions) DrawOutlines(frame, layer);
  if (layers.trajectories) DrawTrajectories(frame, full_segment, layer);
  for (int i : focus) DrawSegmentLines(i, frame, layer);
  if (layers.rejected) DrawRejected(frame, full_segment, layer);
  if (layers.regions)
    for (const RegionOutline& outline : outlines) {
      const auto uv = DrawablePixel(camera, outline.centroid_W);
      if (!uv) continue;
      const double font = sizes.FontScale(0.4);
      int baseline = 0;
      const cv::Size size = cv::getTextSize(outline.name, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
      PlaceText(layer, outline.name,
                cv::Point(static_cast<int>(std::lround(uv->x())) - size.width / 2,
                          static_cast<int>(std::lround(uv->y())) + size.height / 2),
                font, RegionColor(outline.name), true);
    }
  if (layers.timeline) timeline.Draw(frame, layer, text);
  // An explanation shows its segment's final posteriors: the decision its whole motion led to.
  recognition_strip.Draw(frame, focus, full_segment >= 0, layer, text);
  if (layers.labels) DrawLabels(frame, focus, layer);
}

std::vector<int> OverlayPainter::State::FocusAt(int frame) const {
  std::vector<int> focus;
  for (size_t i = 0; i < demo.segments.size(); ++i)
    if (demo.segments[i].start_frame <= frame && frame <= demo.segments[i].end_frame)
      focus.push_back(static_cast<int>(i));
  return focus;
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
  const RendererOptions wanted = OverlayRendererOptions(s.demo, options);
  std::shared_ptr<PendingRenderer> pending;
  if (options.renderer && options.renderer->options().width == wanted.width &&
      options.renderer->options().height == wanted.height &&
      options.renderer->options().msaa_samples == wanted.msaa_samples)
    pending = options.renderer;  // started by the caller
  else if (OverlayNeedsGlOverVideo(s.demo, options.layers))
    pending = std::make_shared<PendingRenderer>(wanted);  // now, beside the precomputing
  s.renderer = LazyRenderer(wanted, std::move(pending));
  s.sizes.scale = s.height / 480.0;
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
  cv::Mat picture;
  s.Background(frame, focus, background, picture);
  s.DrawOverlay(frame, focus, segment_index, background != nullptr, s.layer);
  s.layer.CompositeOver(picture);
  s.PutNumbersBeside(segment_index, picture, image_bgr);
}

int OverlayPainter::KeyFrame(int segment_index) const {
  return state_->demo.segments.at(static_cast<size_t>(segment_index)).start_frame;
}
const LabelPlacer& OverlayPainter::labels() const { return state_->placer; }
const RecognitionStrip& OverlayPainter::recognition_strip() const { return state_->recognition_strip; }
std::optional<cv::Rect> OverlayPainter::recognition_plot() const { return state_->recognition_plot; }
int OverlayPainter::num_frames() const { return state_->demo.tracks.num_frames; }
int OverlayPainter::width() const { return state_->width; }
int OverlayPainter::height() const { return state_->height; }
const OverlayDemo& OverlayPainter::demo() const { return state_->demo; }

}  // namespace motive
