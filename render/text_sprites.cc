// Text on an overlay as cached sprites (render/text_sprites.h).
#include "render/text_sprites.h"

#include <opencv2/imgproc.hpp>

namespace motive {

void TextSprites::Draw(OverlayLayer& layer, const std::string& text, cv::Point origin, double font_scale,
                       const cv::Scalar& color, bool outlined) {
  const Sprite& sprite = Get(text, font_scale, outlined, color);
  layer.DrawPremultiplied(sprite.picture.pixels(), origin - sprite.origin);
}

int TextSprites::DrawByCharacter(OverlayLayer& layer, const std::string& text, cv::Point origin, double font_scale,
                                 const cv::Scalar& color) {
  for (char c : text) {
    const std::string one(1, c);
    Draw(layer, one, origin, font_scale, color, false);
    int baseline = 0;
    origin.x += cv::getTextSize(one, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline).width - 1;
  }
  return origin.x;
}

const TextSprites::Sprite& TextSprites::Get(const std::string& text, double font_scale, bool outlined,
                                            const cv::Scalar& color) {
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

}  // namespace motive
