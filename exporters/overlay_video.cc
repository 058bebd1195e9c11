#include "exporters/overlay_video.h"

#include "exporters/bounded_queue.h"
#include "exporters/mp4_writer.h"
#include "exporters/png_io.h"
#include "exporters/video_reader.h"
#include "store/demo_snapshot.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <pthread.h>
#include <stdexcept>
#include <thread>

namespace motive {
namespace {

namespace fs = std::filesystem;

bool EndsWithIgnoringCase(const std::string& text, const std::string& suffix) {
  if (text.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(text[text.size() - suffix.size() + i])) !=
        std::tolower(static_cast<unsigned char>(suffix[i])))
      return false;
  return true;
}

void RefuseExisting(const std::string& path, bool force) {
  if (!force && fs::exists(path)) throw std::runtime_error(path + " exists (use --force to overwrite it)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw std::runtime_error(path + ": folder " + parent.string() + " does not exist");
}

// A demo's frames in order: its video, decoded through libav, or its image
// sequence 000000.png, 000001.png, ...
class FrameSource {
 public:
  FrameSource(const VideoRecord& video, const std::string& demo_id) : demo_id_(demo_id) {
    if (video.codec == "images") {
      images_ = video.path;
    } else {
      try {
        reader_.emplace(video.path);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("video of demo " + demo_id + ": " + e.what());
      }
    }
  }

  /// True when frames come as decoded 4:2:0 planes (ReadYuv420) that an
  /// overlay can be composited on without converting them.
  bool yuv420() const { return reader_ && reader_->yuv420(); }
  int width() const { return reader_ ? reader_->width() : 0; }
  int height() const { return reader_ ? reader_->height() : 0; }
  VideoColour colour() const { return reader_ ? reader_->colour() : VideoColour{}; }

  bool ReadYuv420(Yuv420Frame& yuv) {
    try {
      return reader_->ReadYuv420(yuv);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("video of demo " + demo_id_ + ": " + e.what());
    }
  }

  /// The next frame in `bgr` (its buffer reused where the decoder allows);
  /// false after the last.
  bool Read(cv::Mat& bgr) {
    if (reader_) {
      try {
        return reader_->Read(bgr);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("video of demo " + demo_id_ + ": " + e.what());
      }
    }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", next_image_);
    const fs::path file = images_ / name;
    if (!fs::exists(file)) return false;
    try {
      bgr = ReadPng(file.string());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("video of demo " + demo_id_ + ": " + e.what());
    }
    ++next_image_;
    return true;
  }

 private:
  std::string demo_id_;
  std::optional<VideoReader> reader_;
  fs::path images_;
  int next_image_ = 0;
};

// Opens the demo's video for sequential decoding; nullopt without video.
std::optional<FrameSource> OpenVideo(Database& db, const DemoRecord& demo) {
  const auto video = db.ReadVideo(demo.id);
  if (!video || video->path.empty()) return std::nullopt;
  if (!fs::exists(video->path))
    throw std::runtime_error("video " + video->path + " of demo " + demo.info.id +
                             " is missing (it was there at import; re-import from its new place)");
  return std::optional<FrameSource>(std::in_place, *video, demo.info.id);
}

// The writer's messages name the temporary file; the user asked for the other.
std::string NamingTheOutput(const std::string& message, const std::string& partial, const std::string& out_path) {
  const size_t at = message.find(partial);
  if (at == std::string::npos) return message;
  return message.substr(0, at) + out_path + message.substr(at + partial.size());
}

std::runtime_error EndedEarly(const DemoRecord& demo, int decoded, int expected) {
  return std::runtime_error("the video of demo " + demo.info.id + " ended after " + std::to_string(decoded) +
                            " frames; its poses have " + std::to_string(expected));
}

// The first error of any thread, rethrown on the calling one.
class FirstError {
 public:
  void Set(std::exception_ptr error) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = error;
  }
  void RethrowIfAny() {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
};

// True when nothing but this frame refers to its pixels (an atomic read:
// the encoder may let go of its reference on another thread).
bool Unshared(const cv::Mat& m) { return m.u == nullptr || __atomic_load_n(&m.u->refcount, __ATOMIC_ACQUIRE) == 1; }
bool Unshared(const Yuv420Frame& f) { return Unshared(f.y) && Unshared(f.u) && Unshared(f.v); }

// Three stages on three threads: decoding (when `decode`), drawing (this
// thread, the GL context's), encoding. The decoder starts first and runs
// ahead while the evidence is computed (hulls swept) and GL starts; bounded
// queues keep memory flat, and written frames go back to the decoder (no
// page faults from fresh buffers). read(frame index, Frame&) (throws where
// the source ends early), draw(frame index, Frame&) (the decoded frame,
// drawn in place; empty without decoding), write(const Frame&).
template <typename Frame, typename Read, typename Draw, typename Write>
void RunStages(int num_frames, bool decode, Read read, Draw draw, Write write, FirstError& error) {
  BoundedQueue<Frame> decoded(24), drawn(4), recycled(12);
  // A decoder's or encoder's error stops the other stages.
  const auto fail = [&] {
    error.Set(std::current_exception());
    decoded.Close();
    drawn.Close();
  };
  std::thread decoder([&] {
    pthread_setname_np(pthread_self(), "motive-decode");  // for top and perf
    try {
      if (decode) {
        for (int f = 0; f < num_frames; ++f) {
          Frame frame = recycled.TryPop().value_or(Frame());
          read(f, frame);
          if (!decoded.Push(std::move(frame))) break;
        }
      }
    } catch (...) {
      fail();
    }
    decoded.Close();
  });
  std::thread encoder([&] {
    pthread_setname_np(pthread_self(), "motive-encode");
    try {
      while (auto frame = drawn.Pop()) {
        write(*frame);
        // A frame whose pixels an encoder still holds is not written over.
        if (Unshared(*frame)) recycled.TryPush(std::move(*frame));
      }
    } catch (...) {
      fail();
    }
  });
  try {
    for (int f = 0; f < num_frames; ++f) {
      Frame frame;
      if (decode) {
        std::optional<Frame> input = decoded.Pop();
        if (!input) break;  // the decoder failed
        frame = std::move(*input);
      }
      draw(f, frame);
      if (!drawn.Push(std::move(frame))) break;
    }
  } catch (...) {
    error.Set(std::current_exception());
    decoded.Close();
  }
  drawn.Close();
  decoder.join();
  encoder.join();
}

}  // namespace

namespace {

// A demo's overlay data as stored, without the evidence, and the run's
// parameters of its swept hulls.
struct StoredOverlay {
  OverlayDemo demo;
  OverlayEvidenceParams params;
};

StoredOverlay ReadStoredOverlay(Database& db, const Domain& domain, const DemoRecord& demo, const RunRecord* run) {
  StoredOverlay stored_overlay;
  OverlayDemo& overlay = stored_overlay.demo;
  overlay.demo_id = demo.info.id;
  overlay.domain = domain;
  overlay.camera = db.ReadCamera(demo.id);
  if (overlay.camera.width <= 0 || overlay.camera.height <= 0) {
    overlay.camera.width = demo.width;
    overlay.camera.height = demo.height;
  }
  overlay.tracks = db.ReadTracks(demo.id);
  overlay.segments = db.ReadSegments(demo.id);
  overlay.labels.assign(overlay.segments.size(), "");
  for (const LabelRecord& label : db.ReadLabels(demo.id))
    for (size_t i = 0; i < overlay.segments.size(); ++i)
      if (overlay.segments[i].id == label.segment_id) overlay.labels[i] = label.judgement;
  if (run != nullptr) {
    bool stale = false;
    for (const StoredDecision& stored : db.ReadDecisions(run->id, demo.id)) {
      overlay.decisions.push_back(stored.decision);
      stale = stale || stored.stale;
    }
    // The hulls are drawn as the run computed them.
    const ReasoningParams params = RunReasoningParams(*run);
    stored_overlay.params.smoothing_half_window = params.smoothing_half_window;
    stored_overlay.params.swept_hull_max_poses = params.swept_hull_max_poses;
    overlay.run_text = "run " + std::to_string(run->id) + " (" + run->method + ")" + (stale ? " STALE" : "");
  }
  return stored_overlay;
}

// The demo with the evidence the painter draws.
OverlayDemo WithEvidence(StoredOverlay stored) {
  OverlayDemo& demo = stored.demo;
  demo.evidence = ComputeOverlayEvidence(demo.domain, demo.tracks, demo.segments, demo.decisions, stored.params);
  return std::move(demo);
}

}  // namespace

OverlayDemo ReadOverlayDemo(Database& db, const Domain& domain, const DemoRecord& demo, const RunRecord* run) {
  return WithEvidence(ReadStoredOverlay(db, domain, demo, run));
}

namespace {

// Decodes frames 0..frame in order and keeps the last; nullopt without video.
std::optional<cv::Mat> DecodeFrame(Database& db, const DemoRecord& demo, int frame) {
  auto source = OpenVideo(db, demo);
  if (!source) return std::nullopt;
  cv::Mat image;
  for (int f = 0; f <= frame; ++f)
    if (!source->Read(image)) throw EndedEarly(demo, f, frame + 1);
  return image;
}

bool HasVideo(Database& db, const DemoRecord& demo) {
  const auto video = db.ReadVideo(demo.id);
  return video && !video->path.empty();
}

// The options of a painter of `data` showing `layers`, with its Renderer
// started now, on a thread of its own, where its frames need GL (all of
// them without video): beside computing the evidence and opening the video.
OverlayOptions OptionsStartingGl(const OverlayDemo& data, const OverlayLayers& layers, bool has_video) {
  OverlayOptions options;
  options.layers = layers;
  if (!has_video || OverlayNeedsGlOverVideo(data, layers))
    options.renderer = std::make_shared<PendingRenderer>(OverlayRendererOptions(data, options));
  return options;
}

void CheckFrame(const DemoRecord& demo, int frame, int num_frames) {
  if (frame < 0 || frame >= num_frames)
    throw std::out_of_range("frame " + std::to_string(frame) + " is outside demo " + demo.info.id + " (frames 0-" +
                            std::to_string(num_frames - 1) + ")");
}

}  // namespace

cv::Mat RenderOverlayFrame(Database& db, const DemoRecord& demo, const RunRecord* run, int frame,
                           const OverlayLayers& layers) {
  const Domain domain = db.ReadDomain();
  StoredOverlay stored = ReadStoredOverlay(db, domain, demo, run);
  CheckFrame(demo, frame, stored.demo.tracks.num_frames);
  const OverlayOptions options = OptionsStartingGl(stored.demo, layers, HasVideo(db, demo));
  OverlayPainter painter(WithEvidence(std::move(stored)), options);
  const std::optional<cv::Mat> background = DecodeFrame(db, demo, frame);
  cv::Mat image;
  painter.DrawFrame(frame, background ? &*background : nullptr, image);
  return image;
}

cv::Mat RenderExplanationPicture(Database& db, const DemoRecord& demo, const RunRecord* run, int segment_index,
                                 const OverlayLayers& layers) {
  const Domain domain = db.ReadDomain();
  StoredOverlay stored = ReadStoredOverlay(db, domain, demo, run);
  if (segment_index < 0 || segment_index >= static_cast<int>(stored.demo.segments.size()))
    throw std::out_of_range("demo " + demo.info.id + " has no segment " + std::to_string(segment_index));
  const OverlayOptions options = OptionsStartingGl(stored.demo, layers, HasVideo(db, demo));
  OverlayPainter painter(WithEvidence(std::move(stored)), options);
  const std::optional<cv::Mat> background = DecodeFrame(db, demo, painter.KeyFrame(segment_index));
  cv::Mat image;
  painter.DrawExplanation(segment_index, background ? &*background : nullptr, image);
  return image;
}

void WritePngFile(const std::string& path, const cv::Mat& image, bool force) {
  if (!EndsWithIgnoringCase(path, ".png")) throw std::runtime_error(path + ": the picture's name must end in .png");
  RefuseExisting(path, force);
  const std::string partial = path + ".partial.png";
  try {
    WritePng(partial, image);
  } catch (const std::runtime_error& e) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw std::runtime_error(NamingTheOutput(e.what(), partial, path));
  }
  fs::rename(partial, path);
}

OverlayVideoResult ExportOverlayVideo(Database& db, const DemoRecord& demo, const RunRecord* run,
                                      const std::string& out_path, const OverlayVideoOptions& options) {
  if (!EndsWithIgnoringCase(out_path, ".mp4")) throw std::runtime_error(out_path + ": the video's name must end in .mp4");
  if (options.codec != "auto" && options.codec != "avc1" && options.codec != "mp4v")
    throw std::runtime_error("unknown codec \"" + options.codec + "\" (auto, avc1 or mp4v)");
  RefuseExisting(out_path, options.force);

  const Domain domain = db.ReadDomain();
  // The evidence is computed on the first frame, beside GL's start and the
  // first frames' decoding.
  StoredOverlay stored = ReadStoredOverlay(db, domain, demo, run);
  const OverlayDemo& data = stored.demo;
  const int num_frames = data.tracks.num_frames;
  const auto video = db.ReadVideo(demo.id);
  OverlayVideoResult result;
  result.path = out_path;
  result.fps = video && video->fps > 0 ? video->fps
                                       : (demo.info.fps > 0 ? demo.info.fps : (data.tracks.fps > 0 ? data.tracks.fps : 30.0));
  result.width = data.camera.width;
  result.height = data.camera.height;
  if (result.width <= 0 || result.height <= 0)
    throw std::runtime_error("demo " + demo.info.id + " has no image size (its camera has no width and height)");
  // GL starts first, beside opening the video and the encoder.
  const OverlayOptions overlay_options = OptionsStartingGl(data, options.layers, video && !video->path.empty());
  std::optional<FrameSource> source = OpenVideo(db, demo);
  result.video_background = source.has_value();

  // Over a 4:2:0 video of the output's size, the overlay is composited on
  // the decoded planes (H.264 of an even size and MPEG-4 are 4:2:0 too).
  result.yuv_passthrough = source && source->yuv420() && source->width() == result.width &&
                           source->height() == result.height;
  const std::string partial = out_path + ".partial.mp4";
  std::error_code ignored;
  std::optional<Mp4Writer> writer;
  // On failure nothing is left behind.
  const auto discard = [&] {
    writer.reset();
    fs::remove(partial, ignored);
  };
  try {
    Mp4WriterSettings settings;
    if (result.yuv_passthrough) settings.colour = source->colour();
    settings.codec = options.codec;
    settings.width = result.width;
    settings.height = result.height;
    settings.fps = result.fps;
    settings.crf = options.crf;
    writer.emplace(partial, settings);
  } catch (const std::runtime_error& e) {
    discard();
    throw std::runtime_error(NamingTheOutput(e.what(), partial, out_path));
  }
  result.codec = writer->codec();

  FirstError error;
  const auto wrote = [&] {
    ++result.frames;
    if (options.on_frame) options.on_frame();
  };
  // Made on the first frame, once the decoder has started: the evidence and
  // the painter's precomputing overlap the first frames' decoding.
  std::optional<OverlayPainter> painter_storage;
  const auto painter = [&]() -> OverlayPainter& {
    if (!painter_storage) painter_storage.emplace(WithEvidence(std::move(stored)), overlay_options);
    return *painter_storage;
  };
  if (result.yuv_passthrough) {
    // The overlay goes straight onto the decoded planes: no colour
    // conversion either way, and the video's pixels stay as they were.
    const YuvMatrix matrix = MatrixOf(source->colour());
    OverlayLayer layer;
    RunStages<Yuv420Frame>(
        num_frames, true,
        [&](int f, Yuv420Frame& frame) {
          if (!source->ReadYuv420(frame)) throw EndedEarly(demo, f, num_frames);
        },
        [&](int f, Yuv420Frame& frame) {
          painter().DrawLayer(f, layer);
          layer.CompositeOver(frame.View(), matrix);
        },
        [&](const Yuv420Frame& frame) {
          writer->WriteYuv420(frame);
          wrote();
        },
        error);
  } else {
    RunStages<cv::Mat>(
        num_frames, source.has_value(),
        [&](int f, cv::Mat& frame) {
          if (!source->Read(frame)) throw EndedEarly(demo, f, num_frames);
        },
        [&](int f, cv::Mat& image) {
          // In place over the decoded frame, which is ours.
          painter().DrawFrame(f, source ? &image : nullptr, image);
        },
        [&](const cv::Mat& image) {
          writer->Write(image);
          wrote();
        },
        error);
  }
  try {
    error.RethrowIfAny();
    writer->Finish();
    if (result.frames != num_frames)
      throw std::runtime_error("wrote " + std::to_string(result.frames) + " of " + std::to_string(num_frames) +
                               " frames of " + out_path);
    if (options.leave_partial)
      result.partial_path = partial;
    else
      fs::rename(partial, out_path);
  } catch (const std::runtime_error& e) {
    discard();
    throw std::runtime_error(NamingTheOutput(e.what(), partial, out_path));
  } catch (...) {
    discard();
    throw;
  }
  return result;
}

}  // namespace motive
