// What exporters/mp4_writer and exporters/video_reader share about libav:
// its log, kept out of the terminal, and its error codes as text.
#pragma once

#include <string>

namespace motive {
namespace libav {

/// Installs, once per process, an av_log callback that prints nothing and
/// keeps the last error-level line for ErrorText (library code does not
/// print; OpenCV's FFmpeg back-end does the same).
void KeepLogQuiet();

/// av_strerror's text for `code`, with the last error line libav logged
/// since the previous call, if any.
std::string ErrorText(int code);

/// swscale's SWS_CS_* matrix for an AVColorSpace; BT.601 for an untagged
/// stream, as libav itself takes one.
int SwsColourspace(int av_colorspace);

}  // namespace libav
}  // namespace motive
