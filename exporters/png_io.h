// PNG pictures in and out through libpng's simplified API. motive reads and
// writes no other picture format, and OpenCV's imgcodecs (which loads GDAL,
// GDCM and a hundred more libraries at start-up) is kept out of the tool.
#pragma once

#include <opencv2/core.hpp>

#include <string>

namespace motive {

/// The picture at `path` as 8-bit BGR (grey, palette and 16-bit pictures are
/// converted; an alpha channel is composited over black). Throws
/// std::runtime_error naming the file and what is wrong.
cv::Mat ReadPng(const std::string& path);

/// `image` (8-bit grey, BGR or BGRA) as PNG bytes.
std::string EncodePng(const cv::Mat& image);

/// Writes `image` (8-bit grey, BGR or BGRA) as a PNG at `path`, created or
/// truncated. Throws std::runtime_error naming the file and what is wrong.
void WritePng(const std::string& path, const cv::Mat& image);

}  // namespace motive
