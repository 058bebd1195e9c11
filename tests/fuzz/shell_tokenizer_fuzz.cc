// The shell's command-line splitter: any line splits into words or is a
// CommandError (unterminated quote); and the words, each quoted '...' and
// joined, split back into the same words (nothing is lost or invented).
#include "app/shell.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

std::string Quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> words;
  try {
    words = motive::SplitCommandLine(line);
  } catch (const motive::CommandError&) {
    return 0;
  }
  std::string joined;
  for (const auto& word : words) joined += (joined.empty() ? "" : " ") + Quote(word);
  if (motive::SplitCommandLine(joined) != words) std::abort();
  return 0;
}
