#include "exporters/mp4_writer.h"

#include "exporters/libav_util.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace motive {
namespace {

const AVCodec* FindEncoder(const std::string& codec) {
  if (codec == "avc1") return avcodec_find_encoder_by_name("libx264");
  if (codec == "mp4v") return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  return nullptr;
}

}  // namespace

bool HaveMp4Encoder(const std::string& codec) { return FindEncoder(codec) != nullptr; }

struct Mp4Writer::Impl {
  std::string path;
  std::string codec;
  AVFormatContext* format = nullptr;
  AVStream* stream = nullptr;
  AVCodecContext* encoder = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;
  int64_t next_pts = 0;
  bool finished = false;

  [[noreturn]] void Fail(const std::string& what, int code) const {
    if (code == AVERROR(ENOSPC) || code == AVERROR(EFBIG) || code == AVERROR(EDQUOT))
      throw std::runtime_error("disk full while writing " + path + " (" +
                               (code == AVERROR(EFBIG) ? std::string("the file-size limit was reached")
                                                       : libav::ErrorText(code)) +
                               "): nothing was written");
    throw std::runtime_error(path + ": " + what + ": " + libav::ErrorText(code));
  }
  [[noreturn]] void Fail(const std::string& what) const { throw std::runtime_error(path + ": " + what); }

  // Sends a frame (nullptr: the end) and muxes every packet that comes out.
  void Encode(const AVFrame* input) {
    int status = avcodec_send_frame(encoder, input);
    if (status < 0) Fail("the " + codec + " encoder refused a frame", status);
    while (true) {
      status = avcodec_receive_packet(encoder, packet);
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
      if (status < 0) Fail("the " + codec + " encoder failed", status);
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      status = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (status < 0) Fail("cannot write", status);
    }
  }

  ~Impl() {
    sws_freeContext(convert);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&encoder);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

Mp4Writer::Mp4Writer(const std::string& path, const Mp4WriterSettings& settings) : impl_(std::make_unique<Impl>()) {
  libav::KeepLogQuiet();
  Impl& m = *impl_;
  m.path = path;
  if (settings.width <= 0 || settings.height <= 0)
    m.Fail("the video size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
           " is not positive");
  if (!(settings.fps > 0.0) || settings.fps > 1000.0)
    m.Fail("the frame rate " + std::to_string(settings.fps) + " is outside (0, 1000]");
  if (settings.codec == "auto")
    m.codec = HaveMp4Encoder("avc1") ? "avc1" : "mp4v";
  else if (settings.codec == "avc1" || settings.codec == "mp4v")
    m.codec = settings.codec;
  else
    m.Fail("unknown codec \"" + settings.codec + "\" (auto, avc1 or mp4v)");
  const AVCodec* codec = FindEncoder(m.codec);
  if (codec == nullptr)
    m.Fail(std::string("this libavcodec has no ") + (m.codec == "avc1" ? "libx264 (H.264)" : "MPEG-4") + " encoder");
  const bool even = settings.width % 2 == 0 && settings.height % 2 == 0;
  if (!even && m.codec == "mp4v")
    m.Fail("MPEG-4 part 2 needs an even width and height, not " + std::to_string(settings.width) + "x" +
           std::to_string(settings.height) + " (use --codec avc1)");

  int status = avformat_alloc_output_context2(&m.format, nullptr, "mp4", path.c_str());
  if (status < 0 || m.format == nullptr) m.Fail("cannot set up the MP4 muxer", status);
  m.stream = avformat_new_stream(m.format, nullptr);
  m.encoder = avcodec_alloc_context3(codec);
  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (m.stream == nullptr || m.encoder == nullptr || m.frame == nullptr || m.packet == nullptr)
    m.Fail("out of memory setting up the encoder");

  // The rate as a fraction (30000/1001 for 29.97), as ffmpeg's -r parses it.
  const AVRational rate = av_d2q(settings.fps, 1001000);
  m.encoder->width = settings.width;
  m.encoder->height = settings.height;
  m.encoder->pix_fmt = even ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_YUV444P;
  m.encoder->time_base = av_inv_q(rate);
  m.encoder->framerate = rate;
  m.encoder->sample_aspect_ratio = AVRational{1, 1};
  // Limited range, in the matrix the frames are in (BGR ones are converted
  // to it below); untagged is taken as BT.601 and tagged so.
  const auto matrix = static_cast<AVColorSpace>(settings.colour.matrix);
  m.encoder->colorspace = matrix == AVCOL_SPC_UNSPECIFIED ? AVCOL_SPC_SMPTE170M : matrix;
  m.encoder->color_primaries = static_cast<AVColorPrimaries>(settings.colour.primaries);
  m.encoder->color_trc = static_cast<AVColorTransferCharacteristic>(settings.colour.transfer);
  m.encoder->color_range = AVCOL_RANGE_MPEG;
  if (settings.threads < 0 || settings.threads > 64)
    m.Fail("the thread count " + std::to_string(settings.threads) + " is outside 0-64");
  m.encoder->thread_count = settings.threads;  // 0: ffmpeg's "threads auto"
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) m.encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (m.codec == "avc1") {
    if (settings.crf < 0 || settings.crf > 51) m.Fail("the CRF " + std::to_string(settings.crf) + " is outside 0-51");
    av_opt_set(m.encoder->priv_data, "preset", "medium", 0);
    av_opt_set_double(m.encoder->priv_data, "crf", settings.crf, 0);
  } else {
    if (settings.mpeg4_quantiser < 1 || settings.mpeg4_quantiser > 31)
      m.Fail("the MPEG-4 quantiser " + std::to_string(settings.mpeg4_quantiser) + " is outside 1-31");
    m.encoder->flags |= AV_CODEC_FLAG_QSCALE;
    m.encoder->global_quality = FF_QP2LAMBDA * settings.mpeg4_quantiser;
  }
  status = avcodec_open2(m.encoder, codec, nullptr);
  if (status < 0) m.Fail("cannot open the " + m.codec + " encoder", status);
  status = avcodec_parameters_from_context(m.stream->codecpar, m.encoder);
  if (status < 0) m.Fail("cannot describe the video stream", status);
  m.stream->time_base = m.encoder->time_base;
  m.stream->avg_frame_rate = rate;

  status = avio_open(&m.format->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (status < 0) m.Fail("cannot open for writing", status);
  status = avformat_write_header(m.format, nullptr);
  if (status < 0) m.Fail("cannot write the MP4 header", status);

  m.frame->format = m.encoder->pix_fmt;
  m.frame->width = settings.width;
  m.frame->height = settings.height;
  status = av_frame_get_buffer(m.frame, 0);
  if (status < 0) m.Fail("cannot allocate a frame", status);
  m.convert = sws_getContext(settings.width, settings.height, AV_PIX_FMT_BGR24, settings.width, settings.height,
                             m.encoder->pix_fmt, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (m.convert == nullptr) m.Fail("cannot set up the colour conversion");
  int* inv_table;
  int* table;
  int src_range, dst_range, brightness, contrast, saturation;
  if (sws_getColorspaceDetails(m.convert, &inv_table, &src_range, &table, &dst_range, &brightness, &contrast,
                               &saturation) >= 0) {
    const int* coefficients = sws_getCoefficients(libav::SwsColourspace(m.encoder->colorspace));
    sws_setColorspaceDetails(m.convert, inv_table, src_range, coefficients, 0, brightness, contrast, saturation);
  }
}

Mp4Writer::~Mp4Writer() = default;

void Mp4Writer::Write(const cv::Mat& bgr) {
  Impl& m = *impl_;
  if (m.finished) m.Fail("a frame after the end");
  if (bgr.type() != CV_8UC3 || bgr.cols != m.encoder->width || bgr.rows != m.encoder->height)
    m.Fail("frame " + std::to_string(m.next_pts) + " is " + std::to_string(bgr.cols) + "x" +
           std::to_string(bgr.rows) + " with " + std::to_string(bgr.channels()) + " channels, not 8-bit BGR " +
           std::to_string(m.encoder->width) + "x" + std::to_string(m.encoder->height));
  // An encoder may keep a reference to the previous picture; then this
  // allocates a fresh one rather than overwrite it.
  int status = av_frame_make_writable(m.frame);
  if (status < 0) m.Fail("cannot allocate a frame", status);
  if (m.encoder->pix_fmt == AV_PIX_FMT_YUV420P) {
    // Rounded to the nearest level, chroma from each 2×2 block's mean
    // (swscale's conversion comes out about a level low).
    Yuv420Planes planes;
    planes.y = m.frame->data[0];
    planes.u = m.frame->data[1];
    planes.v = m.frame->data[2];
    planes.y_stride = m.frame->linesize[0];
    planes.u_stride = m.frame->linesize[1];
    planes.v_stride = m.frame->linesize[2];
    planes.width = m.encoder->width;
    planes.height = m.encoder->height;
    VideoColour colour;
    colour.matrix = m.encoder->colorspace;
    BgrToYuv420(bgr, planes, MatrixOf(colour));
  } else {
    const uint8_t* source[1] = {bgr.data};
    const int source_stride[1] = {static_cast<int>(bgr.step[0])};
    sws_scale(m.convert, source, source_stride, 0, bgr.rows, m.frame->data, m.frame->linesize);
  }
  m.frame->pts = m.next_pts++;
  m.Encode(m.frame);
}

void Mp4Writer::WriteYuv420(const Yuv420Frame& yuv) {
  Impl& m = *impl_;
  if (m.finished) m.Fail("a frame after the end");
  const int width = m.encoder->width, height = m.encoder->height;
  const auto is_plane = [](const cv::Mat& plane, int w, int h) {
    return plane.type() == CV_8UC1 && plane.cols == w && plane.rows == h;
  };
  if (m.encoder->pix_fmt != AV_PIX_FMT_YUV420P || !is_plane(yuv.y, width, height) ||
      !is_plane(yuv.u, width / 2, height / 2) || !is_plane(yuv.v, width / 2, height / 2))
    m.Fail("frame " + std::to_string(m.next_pts) + " has planes " + std::to_string(yuv.y.cols) + "x" +
           std::to_string(yuv.y.rows) + ", " + std::to_string(yuv.u.cols) + "x" + std::to_string(yuv.u.rows) +
           " and " + std::to_string(yuv.v.cols) + "x" + std::to_string(yuv.v.rows) + ", not 8-bit 4:2:0 of " +
           std::to_string(width) + "x" + std::to_string(height));
  // The encoder reads the planes where they are: each is lent to libav as a
  // buffer that holds a reference to the cv::Mat, released when libav is
  // done with it (x264 copies its input while encoding). Rows are 64-byte
  // aligned as av_frame_get_buffer's are, else the planes are copied.
  const cv::Mat* planes[3] = {&yuv.y, &yuv.u, &yuv.v};
  bool aligned = true;
  for (const cv::Mat* plane : planes)
    aligned = aligned && plane->isContinuous() && reinterpret_cast<uintptr_t>(plane->data) % 64 == 0 &&
              plane->step[0] % 64 == 0;
  if (!aligned) {
    int status = av_frame_make_writable(m.frame);
    if (status < 0) m.Fail("cannot allocate a frame", status);
    for (int p = 0; p < 3; ++p)
      for (int row = 0; row < planes[p]->rows; ++row)
        std::memcpy(m.frame->data[p] + static_cast<ptrdiff_t>(row) * m.frame->linesize[p],
                    planes[p]->ptr<uint8_t>(row), static_cast<size_t>(planes[p]->cols));
    m.frame->pts = m.next_pts++;
    m.Encode(m.frame);
    return;
  }
  AVFrame* lent = av_frame_alloc();
  if (lent == nullptr) m.Fail("out of memory lending a frame");
  lent->format = AV_PIX_FMT_YUV420P;
  lent->width = width;
  lent->height = height;
  lent->colorspace = m.encoder->colorspace;
  lent->color_range = m.encoder->color_range;
  for (int p = 0; p < 3; ++p) {
    auto* hold = new cv::Mat(*planes[p]);  // shares the pixels, keeps them alive
    lent->buf[p] = av_buffer_create(
        hold->data, hold->step[0] * static_cast<size_t>(hold->rows),
        [](void* opaque, uint8_t*) { delete static_cast<cv::Mat*>(opaque); }, hold, AV_BUFFER_FLAG_READONLY);
    if (lent->buf[p] == nullptr) {
      delete hold;
      av_frame_free(&lent);
      m.Fail("out of memory lending a frame");
    }
    lent->data[p] = hold->data;
    lent->linesize[p] = static_cast<int>(hold->step[0]);
  }
  lent->pts = m.next_pts++;
  try {
    m.Encode(lent);
  } catch (...) {
    av_frame_free(&lent);
    throw;
  }
  av_frame_free(&lent);
}

void Mp4Writer::Finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.Encode(nullptr);
  int status = av_write_trailer(m.format);
  if (status < 0) m.Fail("cannot write the MP4 index", status);
  status = avio_closep(&m.format->pb);
  if (status < 0) m.Fail("cannot close", status);
  m.finished = true;
}

const std::string& Mp4Writer::codec() const { return impl_->codec; }

int Mp4Writer::frames() const { return static_cast<int>(impl_->next_pts); }

}  // namespace motive
