#include "exporters/png_io.h"

#include "exporters/output_files.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

namespace motive {
namespace {

png_image Describe(const cv::Mat& image, const std::string& what) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (image.empty()) throw std::runtime_error(what + ": the picture is empty");
  if (image.depth() != CV_8U) throw std::runtime_error(what + ": only 8-bit pictures are written as PNG");
  switch (image.channels()) {
    case 1: png.format = PNG_FORMAT_GRAY; break;
    case 3: png.format = PNG_FORMAT_BGR; break;
    case 4: png.format = PNG_FORMAT_BGRA; break;
    default: throw std::runtime_error(what + ": a PNG has 1, 3 or 4 channels, not " + std::to_string(image.channels()));
  }
  png.width = static_cast<png_uint_32>(image.cols);
  png.height = static_cast<png_uint_32>(image.rows);
  png.flags = PNG_IMAGE_FLAG_FAST;  // faster compression; the pixels are the same
  return png;
}

// libpng's row stride counts components, not bytes.
png_int_32 RowStride(const cv::Mat& image) {
  return static_cast<png_int_32>(image.step[0] / image.elemSize1());
}

}  // namespace

cv::Mat ReadPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error(path + ": not a readable PNG (" + png.message + ")");
  // 16-bit pictures are read at 16 bits and scaled: asked for 8 bits, libpng
  // would take them as linear light and apply the sRGB curve.
  const bool deep = (png.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  png.format = deep ? PNG_FORMAT_LINEAR_RGB | PNG_FORMAT_FLAG_BGR : PNG_FORMAT_BGR;
  cv::Mat image(static_cast<int>(png.height), static_cast<int>(png.width), deep ? CV_16UC3 : CV_8UC3);
  const png_color black = {0, 0, 0};
  if (!png_image_finish_read(&png, &black, image.data, RowStride(image), nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error(path + ": the PNG is damaged (" + message + ")");
  }
  if (deep) image.convertTo(image, CV_8U, 1.0 / 257.0);
  return image;
}

std::string EncodePng(const cv::Mat& image) {
  png_image png = Describe(image, "PNG encoding");
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png, size, 0, image.data, RowStride(image), nullptr))
    throw std::runtime_error(std::string("PNG encoding failed (") + png.message + ")");
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.data, RowStride(image), nullptr))
    throw std::runtime_error(std::string("PNG encoding failed (") + png.message + ")");
  bytes.resize(size);
  return bytes;
}

void WritePng(const std::string& path, const cv::Mat& image) {
  // Encoded in memory, then written with every write checked: libpng's own
  // file writer says only "Write Error" when the disk is full.
  WriteWholeFile(path, EncodePng(image));
}

}  // namespace motive
