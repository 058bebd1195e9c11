// One line of the shell as the shell handles it, up to (not including)
// running it: split into words (SplitCommandLine; an unterminated quote is a
// CommandError), the command looked up in the table, and a command of the
// command line read with its options and the shell's context filled in
// (CheckCommandLine). Nothing runs. What comes back is a code, 0, 1 or 2:
// an exception out of CheckCommandLine, or any other code, is a bug.
//
// The first byte chooses the shell's context (bit 0: a current demo, bit 1: a
// current segment, bit 2: a current frame), so that lines that leave the
// demo or segment out are both filled in and refused; the rest is the line.
#include "app/cli.h"
#include "app/shell.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t context = data[0];
  const std::string line(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<std::string> words;
  try {
    words = motive::SplitCommandLine(line);
  } catch (const motive::CommandError&) {
    return 0;
  }
  if (words.empty()) return 0;
  // The shell runs its own verbs on their words (running is out of scope)
  // and refuses a nested shell.
  const motive::CommandSpec* spec = motive::FindCommand(words[0]);
  if ((spec && spec->shell_only) || words[0] == "shell") return 0;

  std::ostringstream out, err;
  motive::CommandEnv env;
  env.out = &out;
  env.err = &err;
  env.default_db = "fuzz.db";
  if (context & 1) env.current_demo = "000001";
  if (context & 2) env.current_segment = 2;
  if (context & 4) env.current_frame = 40;
  const int code = motive::CheckCommandLine(words, env);
  if (code < 0 || code > 2) std::abort();
  return 0;
}
