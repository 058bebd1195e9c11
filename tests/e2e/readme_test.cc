// The README's shell walkthrough runs as written on the sample and prints
// what it shows: its commands are fed to `motive shell --echo` on the
// sample reasoned with the defaults, and every line the README shows must
// appear in that transcript, in order ("..." lines stand for what the README
// leaves out; a line ending in "..." for a longer line that starts so).
#include "common/run_motive.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

/// The transcript lines of the README block after `heading`: the lines after
/// its "$ motive shell --db kitchen.db" line up to the block's end.
std::vector<std::string> WalkthroughBlock(const std::string& readme, const std::string& heading) {
  const size_t at = readme.find(heading);
  if (at == std::string::npos) return {};
  const size_t open = readme.find("```text\n", at);
  const size_t close = readme.find("\n```", open + 8);
  if (open == std::string::npos || close == std::string::npos) return {};
  std::vector<std::string> lines = Lines(readme.substr(open + 8, close - open - 8));
  if (lines.empty() || lines[0] != "$ motive shell --db kitchen.db") return {};
  lines.erase(lines.begin());
  return lines;
}

bool IsCommand(const std::string& line) {
  return line.rfind("motive> ", 0) == 0 || (line.rfind("motive ", 0) == 0 && line.find("> ") != std::string::npos);
}

/// The command of a transcript line: what follows the prompt.
std::string CommandOf(const std::string& line) { return line.substr(line.find("> ") + 2); }

bool Matches(const std::string& shown, const std::string& actual) {
  if (EndsWith(shown, "...") && shown != "...") return actual.rfind(shown.substr(0, shown.size() - 3), 0) == 0;
  return shown == actual;
}

TEST(Readme, TheShellWalkthroughPrintsWhatItShows) {
  std::ifstream file(fs::path(MOTIVE_SOURCE_DIR) / "README.md");
  std::stringstream text;
  text << file.rdbuf();
  const std::vector<std::string> shown = WalkthroughBlock(text.str(), "### Walkthrough: correcting a segment");
  ASSERT_FALSE(shown.empty()) << "README.md has no shell walkthrough block";

  // The project of the README's walkthrough: the sample with the defaults, reasoned with the defaults.
  const fs::path cache = testing::CachedCommands("readme_kitchen", "the README's sample project", [](const fs::path& f) {
    const std::string data = (f / "kitchen").string(), db = (f / "kitchen.db").string();
    return std::vector<std::vector<std::string>>{
        {"samples", "kitchen", "--out", data, "--no-video"}, {"import", data, "--db", db}, {"reason", "--all", "--db", db}};
  });
  const fs::path dir = testing::MakeTempDir("readme");
  fs::copy_file(cache / "kitchen.db", dir / "kitchen.db");
  std::string script;
  for (const std::string& line : shown)
    if (IsCommand(line)) script += CommandOf(line) + "\n";
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);  // the walkthrough writes seg.png, 000005.json, 000005.mp4 where it runs
  const CommandResult r = testing::RunExecutable({"shell", "--db", "kitchen.db", "--echo"}, script, dir);
  fs::current_path(cwd);
  ASSERT_EQ(r.code, 0) << "a walkthrough command failed (the shell exits 1 then):\n" << r.err;
  const std::vector<std::string> actual = Lines(r.out);

  // Every shown line in order. The output shown under a command may leave
  // lines out, but must be that command's; a "..." line lets any lines pass.
  size_t next = 0;
  bool across_commands = false;
  for (const std::string& line : shown) {
    if (line == "...") {
      across_commands = true;
      continue;
    }
    size_t found = next;
    while (found < actual.size() && !Matches(line, actual[found]) && (across_commands || !IsCommand(actual[found])))
      ++found;
    ASSERT_TRUE(found < actual.size() && Matches(line, actual[found]))
        << "the README shows\n  " << line << "\nbut the transcript has no such line there; the transcript from line "
        << next << ":\n"
        << [&] {
             std::string rest;
             for (size_t i = next; i < actual.size() && i < next + 12; ++i) rest += "  " + actual[i] + "\n";
             return rest;
           }();
    next = found + 1;
    across_commands = false;
  }
  EXPECT_TRUE(fs::exists(dir / "seg.png"));
  EXPECT_TRUE(fs::exists(dir / "000005.json"));
}

}  // namespace
}  // namespace motive
