// The interactive shell on a real terminal: `motive shell` in a detached tmux
// session (private server socket, temporary history file), keys sent with
// send-keys, the screen read with capture-pane and polled until it shows
// what is expected (or a generous deadline passes). Covers Tab completion
// and history recalled with Up in a second session.
#include "kitchen_project.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::ShellQuote;

class Tmux {
 public:
  explicit Tmux(const fs::path& dir) : socket_("motive_test_" + std::to_string(::getpid())), dir_(dir) {}
  ~Tmux() { Run("kill-server"); }

  int Run(const std::string& arguments) const {
    const std::string command = "env -u TMUX tmux -L " + socket_ + " " + arguments + " > /dev/null 2>&1";
    return std::system(command.c_str());
  }
  void Start(const std::string& shell_command) {
    ASSERT_EQ(Run("new-session -d -s shell -x 160 -y 40 " + ShellQuote(shell_command)), 0);
  }
  void Keys(const std::string& keys) const { Run("send-keys -t shell " + keys); }
  std::string Screen() const {
    const std::string command = "env -u TMUX tmux -L " + socket_ + " capture-pane -p -t shell 2>/dev/null";
    std::string text;
    if (FILE* pipe = ::popen(command.c_str(), "r")) {
      char buffer[4096];
      size_t n;
      while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, n);
      ::pclose(pipe);
    }
    return text;
  }
  bool Alive() const { return Run("has-session -t shell") == 0; }
  /// Polls until `done` holds (true) or the deadline passes (false).
  static bool WaitFor(const std::function<bool()>& done, double seconds = 30.0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return done();
  }
  bool WaitForText(const std::string& text) const {
    return WaitFor([&] { return Screen().find(text) != std::string::npos; });
  }
  /// The last line of the screen that is not blank.
  std::string LastLine() const {
    const std::string screen = Screen();
    std::string last, line;
    for (char c : screen + "\n") {
      if (c == '\n') {
        if (line.find_first_not_of(' ') != std::string::npos) last = line;
        line.clear();
      } else {
        line += c;
      }
    }
    while (!last.empty() && last.back() == ' ') last.pop_back();
    return last;
  }

 private:
  std::string socket_;
  fs::path dir_;
};

TEST(ShellTmux, TabCompletesAndHistoryCarriesOverToTheNextSession) {
  if (std::system("command -v tmux > /dev/null 2>&1") != 0) GTEST_SKIP() << "tmux is not installed";
  const fs::path dir = testing::MakeTempDir("tmux");
  const std::string db = testing::KitchenProjectCopy(dir);
  const fs::path history = dir / "history";
  std::string demo;
  {
    auto database = Database::Open(db, Database::Mode::kReadOnly);
    demo = database->ReadAllDemos().at(0).info.id;
  }
  const std::string shell = "env HOME=" + ShellQuote(dir.string()) + " INPUTRC=/dev/null MOTIVE_HISTORY=" +
                            ShellQuote(history.string()) + " " + ShellQuote(MOTIVE_EXE) + " shell --db " +
                            ShellQuote(db);
  Tmux tmux(dir);
  tmux.Start(shell);
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive>"; })) << tmux.Screen();

  // A command name: one candidate, completed with a space after it.
  tmux.Keys("expl Tab");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> explain"; })) << tmux.Screen();
  tmux.Keys("C-u");
  // A subcommand and an option.
  tmux.Keys("'segment nud' Tab '--e' Tab");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> segment nudge --end"; })) << tmux.Screen();
  tmux.Keys("C-u");
  // A demo id from the project file, then a parameter name.
  tmux.Keys("'open " + demo.substr(0, demo.size() - 1) + "' Tab Tab");
  ASSERT_TRUE(tmux.WaitForText(demo)) << tmux.Screen();
  tmux.Keys("C-u 'set planner_it' Tab");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> set planner_iterations"; })) << tmux.Screen();
  tmux.Keys("C-u");

  // A path completes as a file name.
  tmux.Keys("'info --db " + dir.string() + "/kitch' Tab");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> info --db " + db; })) << tmux.Screen();
  tmux.Keys("C-u");

  tmux.Keys("'open " + demo + "' Enter");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive " + demo + ">"; })) << tmux.Screen();
  tmux.Keys("'ls segments' Enter");
  ASSERT_TRUE(tmux.WaitForText("origin")) << tmux.Screen();
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive " + demo + ">"; })) << tmux.Screen();
  tmux.Keys("quit Enter");
  ASSERT_TRUE(Tmux::WaitFor([&] { return !tmux.Alive(); })) << "the shell did not quit";
  ASSERT_TRUE(fs::exists(history));
  EXPECT_NE(testing::ReadFile(history).find("ls segments"), std::string::npos);

  // A new session: Up recalls the last commands, newest first.
  tmux.Start(shell);
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive>"; })) << tmux.Screen();
  tmux.Keys("Up");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> quit"; })) << tmux.Screen();
  tmux.Keys("Up");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> ls segments"; })) << tmux.Screen();
  tmux.Keys("Up");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive> open " + demo; })) << tmux.Screen();
  // Ctrl-C drops the line being typed and keeps the shell.
  tmux.Keys("C-c");
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive>"; })) << tmux.Screen();
  EXPECT_TRUE(tmux.Alive());
  tmux.Keys("C-d");
  ASSERT_TRUE(Tmux::WaitFor([&] { return !tmux.Alive(); })) << "Ctrl-D did not end the shell";
}

// An unknown command on a terminal: the one line naming it and the nearest
// command, and the shell goes on at its prompt.
TEST(ShellTmux, AnUnknownCommandIsOneLineAndThePromptComesBack) {
  if (std::system("command -v tmux > /dev/null 2>&1") != 0) GTEST_SKIP() << "tmux is not installed";
  const fs::path dir = testing::MakeTempDir("tmux_unknown");
  const std::string shell = "env HOME=" + ShellQuote(dir.string()) + " INPUTRC=/dev/null MOTIVE_HISTORY=" +
                            ShellQuote((dir / "history").string()) + " " + ShellQuote(MOTIVE_EXE) + " shell --db " +
                            ShellQuote((dir / "none.db").string());
  Tmux tmux(dir);
  tmux.Start(shell);
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive>"; })) << tmux.Screen();
  tmux.Keys("'explan 000001 0' Enter");
  const std::string line = "motive: unknown command 'explan' (did you mean 'explain'?)";
  ASSERT_TRUE(tmux.WaitForText(line)) << tmux.Screen();
  ASSERT_TRUE(Tmux::WaitFor([&] { return tmux.LastLine() == "motive>"; })) << tmux.Screen();
  // Exactly that line between the command and the new prompt.
  const std::string screen = tmux.Screen();
  const size_t typed = screen.find("motive> explan 000001 0\n");
  ASSERT_NE(typed, std::string::npos) << screen;
  EXPECT_EQ(screen.substr(typed, screen.find("motive>", typed + 7) - typed),
            "motive> explan 000001 0\n" + line + "\n")
      << screen;
  EXPECT_TRUE(tmux.Alive());
  tmux.Keys("quit Enter");
  ASSERT_TRUE(Tmux::WaitFor([&] { return !tmux.Alive(); })) << "the shell did not quit";
}

}  // namespace
}  // namespace motive
