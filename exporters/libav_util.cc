#include "exporters/libav_util.h"

extern "C" {
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>
}

#include <cstdarg>
#include <mutex>

namespace motive {
namespace libav {
namespace {

// Per thread: videos are written concurrently (export video --all --jobs,
// samples kitchen --jobs), and a failing call's message must be its own
// thread's, not another video's. (A line libav logs on one of its own worker
// threads is kept there and not quoted.)
thread_local std::string g_last_error;

void KeepErrors(void* context, int level, const char* format, va_list args) {
  if (level > AV_LOG_ERROR) return;
  char line[1024];
  int print_prefix = 0;  // the message alone, without "[mov,mp4,... @ 0x...]"
  av_log_format_line(context, level, format, args, line, sizeof line, &print_prefix);
  std::string text(line);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  g_last_error = text;
}

}  // namespace

void KeepLogQuiet() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_callback(KeepErrors); });
}

std::string ErrorText(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof text);
  std::string message = text;
  std::string log;
  log.swap(g_last_error);
  if (!log.empty()) message += " (" + log + ")";
  return message;
}

int SwsColourspace(int av_colorspace) {
  switch (static_cast<AVColorSpace>(av_colorspace)) {
    case AVCOL_SPC_BT709: return SWS_CS_ITU709;
    case AVCOL_SPC_FCC: return SWS_CS_FCC;
    case AVCOL_SPC_SMPTE240M: return SWS_CS_SMPTE240M;
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL: return SWS_CS_BT2020;
    default: return SWS_CS_ITU601;  // also what an untagged stream is taken to be
  }
}

}  // namespace libav
}  // namespace motive
