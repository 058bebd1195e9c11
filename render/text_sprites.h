// Text on an overlay, drawn once per string as a premultiplied sprite
// (OpenCV's antialiased Hershey strokes are the dearest part of a frame) and
// blended per frame: what cv::putText with LINE_AA would draw.
#pragma once

#include "render/overlay_layer.h"

#include <opencv2/core.hpp>

#include <string>
#include <unordered_map>

namespace motive {

/// A cache of text sprites by string, font scale, outline and colour
/// (FONT_HERSHEY_SIMPLEX); bounded, for the labels of a long demo.
class TextSprites {
 public:
  /// Draws `text` with its baseline starting at `origin`, optionally with a
  /// dark outline, as cv::putText with LINE_AA would.
  void Draw(OverlayLayer& layer, const std::string& text, cv::Point origin, double font_scale, const cv::Scalar& color,
            bool outlined);
  /// Draws `text` one cached character at a time: for text that changes
  /// every frame (frame numbers) from a small alphabet. Returns the x after it.
  int DrawByCharacter(OverlayLayer& layer, const std::string& text, cv::Point origin, double font_scale,
                      const cv::Scalar& color);

 private:
  struct Sprite {
    OverlayLayer picture;  ///< the text in its colour, premultiplied
    cv::Point origin;      ///< the text origin inside the sprite
  };
  const Sprite& Get(const std::string& text, double font_scale, bool outlined, const cv::Scalar& color);
  std::unordered_map<std::string, Sprite> sprites_;
};

}  // namespace motive
