#include "exporters/video_reader.h"

#include "exporters/libav_util.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <cstring>
#include <stdexcept>

namespace motive {
namespace {

// An opened container and its best video stream.
struct Container {
  std::string path;
  AVFormatContext* format = nullptr;
  int stream_index = -1;

  explicit Container(const std::string& file) : path(file) {
    libav::KeepLogQuiet();
    int status = avformat_open_input(&format, path.c_str(), nullptr, nullptr);
    if (status < 0) throw std::runtime_error(path + ": video does not open: " + libav::ErrorText(status));
    // From here a failure must close what opened (no destructor runs).
    status = avformat_find_stream_info(format, nullptr);
    if (status < 0) {
      const std::string text = libav::ErrorText(status);
      avformat_close_input(&format);
      throw std::runtime_error(path + ": video does not open: " + text);
    }
    stream_index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (stream_index < 0) {
      avformat_close_input(&format);
      throw std::runtime_error(path + ": has no video stream");
    }
  }
  ~Container() { avformat_close_input(&format); }
  Container(const Container&) = delete;
  Container& operator=(const Container&) = delete;

  AVStream* stream() const { return format->streams[stream_index]; }
};

std::string CodecName(const AVCodecParameters& parameters) {
  const uint32_t tag = parameters.codec_tag;
  std::string fourcc;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((tag >> (8 * i)) & 0xFF);
    if (c > ' ' && c < 127) fourcc.push_back(c);
  }
  if (fourcc.size() == 4) return fourcc;
  return avcodec_get_name(parameters.codec_id);
}

}  // namespace

YuvMatrix MatrixOf(const VideoColour& colour) {
  switch (static_cast<AVColorSpace>(colour.matrix)) {
    case AVCOL_SPC_BT709: return {0.2126, 0.0722};
    case AVCOL_SPC_FCC: return {0.30, 0.11};
    case AVCOL_SPC_SMPTE240M: return {0.212, 0.087};
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL: return {0.2627, 0.0593};
    default: return {0.299, 0.114};  // BT.601 (BT470BG, SMPTE170M) and untagged
  }
}

VideoInfo ProbeVideo(const std::string& path) {
  Container container(path);
  const AVStream* stream = container.stream();
  VideoInfo info;
  info.width = stream->codecpar->width;
  info.height = stream->codecpar->height;
  info.codec = CodecName(*stream->codecpar);
  const AVRational rate = stream->avg_frame_rate.num > 0 ? stream->avg_frame_rate : stream->r_frame_rate;
  info.fps = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
  if (stream->nb_frames > 0) {
    info.frame_count = static_cast<int>(stream->nb_frames);
  } else {
    // No index with a count (Matroska, raw streams): count the packets.
    AVPacket* packet = av_packet_alloc();
    if (packet == nullptr) throw std::runtime_error(path + ": out of memory");
    int status;
    while ((status = av_read_frame(container.format, packet)) >= 0) {
      if (packet->stream_index == container.stream_index) ++info.frame_count;
      av_packet_unref(packet);
    }
    av_packet_free(&packet);
    if (status != AVERROR_EOF)
      throw std::runtime_error(path + ": video is damaged after " + std::to_string(info.frame_count) +
                               " frames: " + libav::ErrorText(status));
  }
  return info;
}

struct VideoReader::Impl {
  explicit Impl(const std::string& path) : container(path) {}
  ~Impl() {
    sws_freeContext(convert);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&decoder);
  }

  Container container;
  AVCodecContext* decoder = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  SwsContext* convert = nullptr;
  int width = 0, height = 0;
  int frames_read = 0;
  bool draining = false;  // the container has ended; the decoder is being emptied
  bool ended = false;

  [[noreturn]] void Fail(const std::string& what, int code) const {
    throw std::runtime_error(container.path + ": " + what + ": " + libav::ErrorText(code));
  }

  // The next decoded picture in `frame`; false at the end, and after it.
  bool Next() {
    if (ended) return false;
    ended = !Decode();
    return !ended;
  }

  // The next decoded picture in `frame`; false at the end.
  bool Decode() {
    while (true) {
      int status = avcodec_receive_frame(decoder, frame);
      if (status == 0) return true;
      if (status == AVERROR_EOF) return false;
      if (status != AVERROR(EAGAIN)) Fail("frame " + std::to_string(frames_read) + " does not decode", status);
      if (draining) return false;
      // The decoder wants more: the next packet of the stream, or the end.
      while (true) {
        status = av_read_frame(container.format, packet);
        if (status == AVERROR_EOF) {
          draining = true;
          status = avcodec_send_packet(decoder, nullptr);
          if (status < 0 && status != AVERROR_EOF) Fail("the decoder does not flush", status);
          break;
        }
        if (status < 0) Fail("video is damaged at frame " + std::to_string(frames_read), status);
        if (packet->stream_index != container.stream_index) {
          av_packet_unref(packet);
          continue;
        }
        status = avcodec_send_packet(decoder, packet);
        av_packet_unref(packet);
        if (status < 0 && status != AVERROR(EAGAIN))
          Fail("frame " + std::to_string(frames_read) + " does not decode", status);
        break;
      }
    }
  }
};

VideoReader::VideoReader(const std::string& path) : impl_(std::make_unique<Impl>(path)) {
  Impl& m = *impl_;
  const AVStream* stream = m.container.stream();
  const AVCodec* codec = avcodec_find_decoder(stream->codecpar->codec_id);
  if (codec == nullptr)
    throw std::runtime_error(path + ": this libavcodec cannot decode " +
                             std::string(avcodec_get_name(stream->codecpar->codec_id)));
  m.decoder = avcodec_alloc_context3(codec);
  m.packet = av_packet_alloc();
  m.frame = av_frame_alloc();
  if (m.decoder == nullptr || m.packet == nullptr || m.frame == nullptr)
    throw std::runtime_error(path + ": out of memory opening the decoder");
  int status = avcodec_parameters_to_context(m.decoder, stream->codecpar);
  if (status < 0) m.Fail("cannot set up the decoder", status);
  m.decoder->thread_count = 0;  // as many as suit the cores (ffmpeg's default)
  status = avcodec_open2(m.decoder, codec, nullptr);
  if (status < 0) m.Fail("cannot open the " + std::string(codec->name) + " decoder", status);
  m.width = m.decoder->width;
  m.height = m.decoder->height;
}

VideoReader::~VideoReader() = default;

bool VideoReader::Read(cv::Mat& bgr) {
  Impl& m = *impl_;
  if (!m.Next()) return false;
  const AVFrame& picture = *m.frame;
  if (m.frames_read == 0 && m.width <= 0) {
    m.width = picture.width;
    m.height = picture.height;
  }
  if (picture.width != m.width || picture.height != m.height)
    throw std::runtime_error(m.container.path + ": frame " + std::to_string(m.frames_read) + " is " +
                             std::to_string(picture.width) + "x" + std::to_string(picture.height) +
                             ", the video is " + std::to_string(m.width) + "x" + std::to_string(m.height));
  const AVPixelFormat format = static_cast<AVPixelFormat>(picture.format);
  SwsContext* before = m.convert;
  m.convert = sws_getCachedContext(m.convert, picture.width, picture.height, format, picture.width, picture.height,
                                   AV_PIX_FMT_BGR24, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (m.convert == nullptr)
    throw std::runtime_error(m.container.path + ": frame " + std::to_string(m.frames_read) +
                             " has a pixel format that does not convert to BGR (" +
                             std::string(av_get_pix_fmt_name(format) ? av_get_pix_fmt_name(format) : "unknown") + ")");
  if (m.convert != before) {
    // The stream's matrix and range, where it says; BT.601 limited otherwise.
    const AVPixFmtDescriptor* descriptor = av_pix_fmt_desc_get(format);
    const bool is_rgb = descriptor != nullptr && (descriptor->flags & AV_PIX_FMT_FLAG_RGB);
    if (!is_rgb) {
      int* inv_table;
      int* table;
      int src_range, dst_range, brightness, contrast, saturation;
      if (sws_getColorspaceDetails(m.convert, &inv_table, &src_range, &table, &dst_range, &brightness, &contrast,
                                   &saturation) >= 0) {
        const int* coefficients = sws_getCoefficients(libav::SwsColourspace(picture.colorspace));
        const int full_range = picture.color_range == AVCOL_RANGE_JPEG || src_range;
        sws_setColorspaceDetails(m.convert, coefficients, full_range, table, dst_range, brightness, contrast,
                                 saturation);
      }
    }
  }
  bgr.create(picture.height, picture.width, CV_8UC3);
  uint8_t* destination[1] = {bgr.data};
  const int destination_stride[1] = {static_cast<int>(bgr.step[0])};
  sws_scale(m.convert, picture.data, picture.linesize, 0, picture.height, destination, destination_stride);
  av_frame_unref(m.frame);
  ++m.frames_read;
  return true;
}

bool VideoReader::yuv420() const {
  const AVCodecContext& d = *impl_->decoder;
  return d.pix_fmt == AV_PIX_FMT_YUV420P && d.color_range != AVCOL_RANGE_JPEG && d.width > 0 && d.height > 0 &&
         d.width % 2 == 0 && d.height % 2 == 0;
}

VideoColour VideoReader::colour() const {
  const AVCodecContext& d = *impl_->decoder;
  VideoColour colour;
  colour.matrix = d.colorspace;
  colour.primaries = d.color_primaries;
  colour.transfer = d.color_trc;
  return colour;
}

bool VideoReader::ReadYuv420(Yuv420Frame& yuv) {
  Impl& m = *impl_;
  if (!m.Next()) return false;
  const AVFrame& picture = *m.frame;
  const auto format = static_cast<AVPixelFormat>(picture.format);
  if (format != AV_PIX_FMT_YUV420P || picture.color_range == AVCOL_RANGE_JPEG || picture.width != m.width ||
      picture.height != m.height) {
    const char* name = av_get_pix_fmt_name(format);
    throw std::runtime_error(m.container.path + ": frame " + std::to_string(m.frames_read) + " is " +
                             std::to_string(picture.width) + "x" + std::to_string(picture.height) + " " +
                             (name ? name : "of an unknown pixel format") +
                             (picture.color_range == AVCOL_RANGE_JPEG ? " in full range" : "") +
                             ", not limited-range yuv420p " + std::to_string(m.width) + "x" +
                             std::to_string(m.height) + " as the stream said");
  }
  const int widths[3] = {picture.width, picture.width / 2, picture.width / 2};
  const int heights[3] = {picture.height, picture.height / 2, picture.height / 2};
  cv::Mat* planes[3] = {&yuv.y, &yuv.u, &yuv.v};
  for (int p = 0; p < 3; ++p) {
    planes[p]->create(heights[p], widths[p], CV_8UC1);
    for (int row = 0; row < heights[p]; ++row)
      std::memcpy(planes[p]->ptr<uint8_t>(row), picture.data[p] + static_cast<ptrdiff_t>(row) * picture.linesize[p],
                  static_cast<size_t>(widths[p]));
  }
  av_frame_unref(m.frame);
  ++m.frames_read;
  return true;
}

int VideoReader::width() const { return impl_->width; }
int VideoReader::height() const { return impl_->height; }
int VideoReader::frames_read() const { return impl_->frames_read; }

}  // namespace motive
