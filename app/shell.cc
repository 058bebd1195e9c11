#include "app/shell.h"

#include "app/editing.h"
#include "app/pipeline.h"
#include "app/table.h"
#include "store/database.h"

#include <readline/history.h>
#include <readline/readline.h>
#include <sys/select.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace motive {
namespace {

constexpr int kHistoryLines = 1000;

// One shell per process: a nested `shell` would fight over the terminal.
bool g_in_shell = false;

const std::vector<std::string>& ShellCommands() {
  static const std::vector<std::string> names = {"open", "seg",  "frame", "context", "where", "set",
                                                 "unset", "show", "next", "help",    "quit",  "exit"};
  return names;
}

const std::vector<std::string>& Judgements() {
  static const std::vector<std::string> names = {"intended", "unintended", "unsure"};
  return names;
}

const std::vector<std::string>& FindKeys() {
  static const std::vector<std::string> keys = {"demo", "object", "decision", "margin", "label", "origin",
                                                "start", "end",   "length",   "stale",  "task", "uncertain"};
  return keys;
}

bool IsNumber(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

int ParseWhole(const std::string& text, const std::string& command) {
  if (!IsNumber(text) || text.size() > 9)
    throw CommandError(command + ": expected a whole number ≥ 0, not \"" + text + "\"");
  return std::stoi(text);
}

std::string FixedText(double value) {
  if (std::isnan(value)) return "-";
  if (!std::isfinite(value)) return value > 0 ? "∞" : "−∞";
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << value;
  return s.str();
}

// ------------------------------------------------------ command structure

/// The options and subcommands of each command of the table, for completion.
struct CommandShape {
  std::vector<std::string> options;
  std::set<std::string> value_options;  ///< options that take a value
  std::map<std::string, CommandShape> subcommands;
};

CommandShape ShapeOf(CLI::App& app) {
  CommandShape shape;
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_positional()) continue;
    for (const auto& name : option->get_lnames()) {
      shape.options.push_back("--" + name);
      if (option->get_type_size() != 0) shape.value_options.insert("--" + name);
    }
    for (const auto& name : option->get_snames()) {
      shape.options.push_back("-" + name);
      if (option->get_type_size() != 0) shape.value_options.insert("-" + name);
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) {
    CommandShape child = ShapeOf(*sub);
    // Options the verb lets fall through to its parent are completed there too.
    if (sub->get_fallthrough()) {
      for (const auto& o : shape.options)
        if (std::find(child.options.begin(), child.options.end(), o) == child.options.end()) child.options.push_back(o);
      child.value_options.insert(shape.value_options.begin(), shape.value_options.end());
    }
    shape.subcommands[sub->get_name()] = std::move(child);
  }
  return shape;
}

const std::map<std::string, CommandShape>& Shapes() {
  static const std::map<std::string, CommandShape> shapes = [] {
    std::map<std::string, CommandShape> result;
    CommandEnv env;  // the runners are never called
    CLI::App app;
    for (const auto& spec : CommandTable()) {
      CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
      spec.setup(*sub, env);
      result[spec.name] = ShapeOf(*sub);
    }
    return result;
  }();
  return shapes;
}

std::vector<std::string> ParamNames() {
  std::vector<std::string> names;
  const MethodConfig defaults = MethodConfig::Defaults("ours");
  for (const auto& spec : defaults.params.List()) names.push_back(spec.name);
  return names;
}

// ---------------------------------------------------------- db look-ups

struct DbFacts {
  std::vector<std::string> demos;
  std::vector<std::string> objects;
  std::vector<std::string> runs;
};

std::unique_ptr<Database> OpenQuietly(const std::string& db) {
  try {
    return Database::Open(db, Database::Mode::kReadOnly);
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::vector<std::string> SegmentIndices(const std::string& db_path, const std::string& demo) {
  std::vector<std::string> indices;
  if (demo.empty()) return indices;
  auto db = OpenQuietly(db_path);
  if (!db) return indices;
  try {
    const auto record = db->ReadDemo(demo);
    if (!record) return indices;
    const size_t n = db->ReadSegments(record->id).size();
    for (size_t i = 0; i < n; ++i) indices.push_back(std::to_string(i));
  } catch (const std::exception&) {
  }
  return indices;
}

DbFacts ReadFacts(const std::string& db_path) {
  DbFacts facts;
  auto db = OpenQuietly(db_path);
  if (!db) return facts;
  try {
    for (const auto& d : db->ReadAllDemos()) facts.demos.push_back(d.info.id);
    if (db->HasDomain())
      for (const auto& o : db->ReadDomain().objects) facts.objects.push_back(o.name);
    for (const auto& r : db->ReadRuns()) facts.runs.push_back(std::to_string(r.id));
  } catch (const std::exception&) {
  }
  return facts;
}

// ---------------------------------------------------------------- session

class Shell {
 public:
  Shell(const std::string& db, CommandEnv& outer) : db_(db) {
    env_ = outer;
    env_.default_db = db;
  }

  /// Runs one line; false when the session should end. `ok` turns false on failure.
  bool Execute(const std::string& line, bool& ok, std::ostream& err);
  std::string Prompt() const;
  CommandEnv& env() { return env_; }
  const std::string& db() const { return db_; }

 private:
  int RunContextCommand(const std::vector<std::string>& words, std::ostream& out, bool& quit);
  int Open(const std::vector<std::string>& words, std::ostream& out);
  int Seg(const std::vector<std::string>& words, std::ostream& out);
  int Frame(const std::vector<std::string>& words, std::ostream& out);
  int Context(std::ostream& out);
  int Set(const std::vector<std::string>& words, std::ostream& out);
  int ShowParams(std::ostream& out);
  int Next(std::ostream& out);
  int Help(const std::vector<std::string>& words, std::ostream& out);
  void PrintSegment(Database& db, const DemoRecord& demo, int index, std::ostream& out);
  std::vector<std::string> WithSessionParams(std::vector<std::string> words) const;

  std::string db_;
  CommandEnv env_;
  std::map<std::string, std::string> params_;  ///< session parameters, name → value text
};

std::string Shell::Prompt() const {
  std::string context;
  if (!env_.current_demo.empty()) {
    context = " " + env_.current_demo;
    if (env_.current_segment >= 0) context += ":" + std::to_string(env_.current_segment);
    if (env_.current_frame >= 0) context += "@" + std::to_string(env_.current_frame);
  }
  return "motive" + context + "> ";
}

bool Shell::Execute(const std::string& line, bool& ok, std::ostream& err) {
  std::ostream* const saved_err = env_.err;
  env_.err = &err;
  bool quit = false;
  int code = 0;
  try {
    const std::vector<std::string> words = SplitCommandLine(line);
    if (!words.empty()) {
      const std::string& name = words[0];
      if (std::find(ShellCommands().begin(), ShellCommands().end(), name) != ShellCommands().end()) {
        code = RunContextCommand(words, *env_.out, quit);
      } else if (name == "shell") {
        throw CommandError("shell: already in the shell");
      } else {
        code = RunCommand(WithSessionParams(words), env_);
      }
    }
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    code = 1;
  }
  env_.err = saved_err;
  if (code != 0) ok = false;
  env_.out->flush();
  return !quit;
}

std::vector<std::string> Shell::WithSessionParams(std::vector<std::string> words) const {
  if (params_.empty()) return words;
  const bool reason = words[0] == "reason";
  const bool segment_all = words[0] == "segment" &&
                           (words.size() < 2 || Shapes().at("segment").subcommands.count(words[1]) == 0);
  if (!reason && !segment_all) return words;
  std::set<std::string> given;
  for (size_t i = 1; i < words.size(); ++i) {
    std::string assignment;
    if (words[i] == "--set" && i + 1 < words.size()) assignment = words[i + 1];
    else if (words[i].rfind("--set=", 0) == 0) assignment = words[i].substr(6);
    if (!assignment.empty()) given.insert(assignment.substr(0, assignment.find('=')));
  }
  for (const auto& [name, value] : params_) {
    if (given.count(name)) continue;
    // `segment` segments only: it takes the segmentation parameters.
    if (segment_all && name.rfind("seg_", 0) != 0) continue;
    words.push_back("--set");
    words.push_back(name + "=" + value);
  }
  return words;
}

int Shell::RunContextCommand(const std::vector<std::string>& words, std::ostream& out, bool& quit) {
  const std::string& name = words[0];
  if (name == "quit" || name == "exit") {
    quit = true;
    return 0;
  }
  if (name == "open") return Open(words, out);
  if (name == "seg") return Seg(words, out);
  if (name == "frame") return Frame(words, out);
  if (name == "context" || name == "where") return Context(out);
  if (name == "set" || name == "unset") return Set(words, out);
  if (name == "show") {
    if (words.size() == 2 && words[1] == "params") return ShowParams(out);
    if (words.size() == 2 && words[1] == "context") return Context(out);
    throw CommandError("show: show params | show context");
  }
  if (name == "next") return Next(out);
  return Help(words, out);
}

int Shell::Open(const std::vector<std::string>& words, std::ostream& out) {
  if (words.size() != 2) throw CommandError("open: open DEMO");
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo(words[1]);
  if (!demo) throw CommandError("open: no demo \"" + words[1] + "\" in " + db_);
  env_.current_demo = demo->info.id;
  env_.current_segment = -1;
  env_.current_frame = -1;
  const size_t segments = db->ReadSegments(demo->id).size();
  out << "demo " << demo->info.id << (demo->info.task.empty() ? "" : " (" + demo->info.task + ")") << ": "
      << demo->info.num_frames << " frames at " << demo->info.fps << " fps, " << segments << " segment"
      << (segments == 1 ? "" : "s") << "\n";
  return 0;
}

void Shell::PrintSegment(Database& db, const DemoRecord& demo, int index, std::ostream& out) {
  const auto segments = db.ReadSegments(demo.id);
  const Segment& s = segments.at(static_cast<size_t>(index));
  const Domain domain = db.ReadDomain();
  const ObjectModel* object = domain.FindObjectById(s.obj_id);
  out << "demo " << demo.info.id << " segment " << index << ": " << (object ? object->name : std::to_string(s.obj_id))
      << ", frames " << s.start_frame << "–" << s.end_frame << " ("
      << (s.origin == SegmentOrigin::kEdited ? "edited" : "automatic") << ")";
  if (const auto run = db.ReadLatestRun()) {
    for (const auto& d : db.ReadDecisions(run->id, demo.id))
      if (d.segment_id == s.id) {
        const bool stale = d.stale || d.segment_revision != s.revision;
        out << ", decision " << d.decision.decision << " (margin " << FixedText(d.decision.margin) << ", run " << run->id
            << (stale ? ", stale" : "") << ")";
      }
  }
  if (const auto label = db.ReadLabel(s.id))
    out << ", labelled " << label->judgement << (label->note.empty() ? "" : " (" + label->note + ")");
  out << "\n";
}

int Shell::Seg(const std::vector<std::string>& words, std::ostream& out) {
  if (words.size() != 2) throw CommandError("seg: seg N (the segment index in the current demo)");
  if (env_.current_demo.empty()) throw CommandError("seg: open a demo first (open DEMO)");
  const int index = ParseWhole(words[1], "seg");
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo(env_.current_demo);
  if (!demo) throw CommandError("seg: demo " + env_.current_demo + " is no longer in " + db_);
  const int n = static_cast<int>(db->ReadSegments(demo->id).size());
  if (index >= n)
    throw CommandError("seg: demo " + env_.current_demo + " has " + std::to_string(n) + " segments" +
                       (n ? " (0.." + std::to_string(n - 1) + ")" : "") + ", not " + std::to_string(index));
  env_.current_segment = index;
  PrintSegment(*db, *demo, index, out);
  return 0;
}

int Shell::Frame(const std::vector<std::string>& words, std::ostream& out) {
  if (words.size() != 2) throw CommandError("frame: frame N");
  if (env_.current_demo.empty()) throw CommandError("frame: open a demo first (open DEMO)");
  const int frame = ParseWhole(words[1], "frame");
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo(env_.current_demo);
  if (!demo) throw CommandError("frame: demo " + env_.current_demo + " is no longer in " + db_);
  if (frame >= demo->info.num_frames)
    throw CommandError("frame: demo " + demo->info.id + " has frames 0–" + std::to_string(demo->info.num_frames - 1) +
                       ", not " + std::to_string(frame));
  env_.current_frame = frame;
  out << "frame " << frame;
  if (demo->info.fps > 0) out << " (" << std::fixed << std::setprecision(2) << frame / demo->info.fps << " s)";
  out << "\n";
  out.unsetf(std::ios::floatfield);
  return 0;
}

int Shell::Context(std::ostream& out) {
  out << "db       " << db_ << "\n";
  out << "demo     " << (env_.current_demo.empty() ? "-" : env_.current_demo) << "\n";
  out << "segment  " << (env_.current_segment < 0 ? "-" : std::to_string(env_.current_segment)) << "\n";
  out << "frame    " << (env_.current_frame < 0 ? "-" : std::to_string(env_.current_frame)) << "\n";
  out << "params   ";
  if (params_.empty()) out << "defaults";
  for (auto it = params_.begin(); it != params_.end(); ++it)
    out << (it == params_.begin() ? "" : " ") << it->first << "=" << it->second;
  out << "\n";
  if (!env_.found_segments.empty())
    out << "found    " << env_.found_segments.size() << " segments, next is " << env_.found_next + 1 << "\n";
  return 0;
}

int Shell::Set(const std::vector<std::string>& words, std::ostream& out) {
  if (words[0] == "unset") {
    if (words.size() != 2) throw CommandError("unset: unset NAME");
    if (!params_.erase(words[1])) throw CommandError("unset: " + words[1] + " is not set in this session");
    out << words[1] << " back to its default\n";
    return 0;
  }
  std::string name, value;
  if (words.size() == 3) {
    name = words[1];
    value = words[2];
  } else if (words.size() == 2 && words[1].find('=') != std::string::npos) {
    name = words[1].substr(0, words[1].find('='));
    value = words[1].substr(words[1].find('=') + 1);
  } else {
    throw CommandError("set: set NAME VALUE (a reasoning or segmentation parameter; `show params` lists them)");
  }
  MethodConfig config = MethodConfig::Defaults("ours");
  config.Apply({name + "=" + value});  // checks the name and the range
  params_[name] = value;
  out << name << " = " << value << " (passed to `reason` in this session)\n";
  return 0;
}

int Shell::ShowParams(std::ostream& out) {
  Table table({"name", "value", "default", "range", "what"});
  const MethodConfig defaults = MethodConfig::Defaults("ours");
  for (const auto& spec : defaults.params.List()) {
    std::ostringstream def, range;
    def << spec.value;
    range << spec.min << " … " << spec.max;
    const auto it = params_.find(spec.name);
    table.AddRow({spec.name, it == params_.end() ? def.str() : it->second + " *", def.str(), range.str(), spec.help});
  }
  table.Print(out);
  out << "* set in this session (set NAME VALUE, unset NAME)\n";
  return 0;
}

int Shell::Next(std::ostream& out) {
  if (env_.found_segments.empty()) throw CommandError("next: no find result yet (find FILTER... first)");
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  while (env_.found_next < env_.found_segments.size()) {
    const size_t position = env_.found_next++;
    const auto& [demo_name, segment_id] = env_.found_segments[position];
    const auto demo = db->ReadDemo(demo_name);
    const int index = demo ? SegmentIndexOf(*db, demo->id, segment_id) : -1;
    if (index < 0) {
      out << "[" << position + 1 << "/" << env_.found_segments.size() << "] a segment of demo " << demo_name
          << " that is gone since the find\n";
      continue;
    }
    if (env_.current_demo != demo_name) env_.current_frame = -1;
    env_.current_demo = demo_name;
    env_.current_segment = index;
    out << "[" << position + 1 << "/" << env_.found_segments.size() << "] ";
    PrintSegment(*db, *demo, index, out);
    return 0;
  }
  out << "end of the find result (" << env_.found_segments.size() << " segments); find again to start over\n";
  return 0;
}

int Shell::Help(const std::vector<std::string>& words, std::ostream& out) {
  if (words.size() >= 2) {
    std::vector<std::string> args(words.begin() + 1, words.end());
    args.push_back("--help");
    return RunCommand(args, env_);
  }
  Table commands({"command", "what"});
  for (const auto& spec : CommandTable())
    if (spec.name != "shell") commands.AddRow({spec.name, spec.summary});
  commands.Print(out);
  out << "\nin the shell:\n";
  Table shell({"command", "what"});
  shell.AddRow({"open DEMO", "make DEMO the current demo (commands may leave it out)"});
  shell.AddRow({"seg N", "make segment N of the current demo the current segment"});
  shell.AddRow({"frame N", "make frame N the current frame"});
  shell.AddRow({"context | where", "the current demo, segment, frame and session parameters"});
  shell.AddRow({"set NAME VALUE", "a parameter passed to `reason` as --set (unset NAME)"});
  shell.AddRow({"show params", "every parameter with its value, default and range"});
  shell.AddRow({"next", "step to the next segment of the last `find`"});
  shell.AddRow({"help [COMMAND]", "this list, or a command's options"});
  shell.AddRow({"quit | exit", "leave (Ctrl-D too)"});
  shell.Print(out);
  return 0;
}

// --------------------------------------------------------------- readline

struct CompletionState {
  std::string db;
  const CommandEnv* env = nullptr;
  std::vector<std::string> candidates;
  size_t next = 0;
};
CompletionState g_completion;

char* CompletionGenerator(const char* text, int state) {
  if (state == 0) g_completion.next = 0;
  const std::string prefix(text);
  while (g_completion.next < g_completion.candidates.size()) {
    const std::string& c = g_completion.candidates[g_completion.next++];
    if (c.rfind(prefix, 0) == 0) return strdup(c.c_str());
  }
  return nullptr;
}

/// Whether the word being typed is a path: the value of a file option, or
/// the dataset folder of `import`.
bool WantsPath(const std::string& before) {
  std::vector<std::string> words;
  try {
    words = SplitCommandLine(before);
  } catch (const CommandError&) {
    return false;
  }
  const bool fresh = before.empty() || before.back() == ' ' || before.back() == '\t';
  if (!fresh && !words.empty()) words.pop_back();
  if (words.empty()) return false;
  static const std::set<std::string> path_options = {"--db", "-o", "--out", "--env", "--state", "--png"};
  if (path_options.count(words.back())) return true;
  return words[0] == "import" && words.size() == 1;
}

char** AttemptCompletion(const char* text, int /*start*/, int /*end*/) {
  const std::string before(rl_line_buffer, static_cast<size_t>(rl_point));
  // Paths complete as file names (readline's own completion); nothing else does.
  rl_attempted_completion_over = WantsPath(before) ? 0 : 1;
  if (!rl_attempted_completion_over) return nullptr;
  g_completion.candidates = CompleteLine(before, g_completion.db, *g_completion.env);
  bool all_open = !g_completion.candidates.empty();
  for (const auto& c : g_completion.candidates) all_open = all_open && !c.empty() && c.back() == '=';
  rl_completion_append_character = all_open ? '\0' : ' ';
  return rl_completion_matches(text, CompletionGenerator);
}

volatile sig_atomic_t g_interrupted = 0;
void OnInterrupt(int) { g_interrupted = 1; }

std::optional<std::string> g_line;
bool g_line_done = false;

void OnLine(char* line) {
  rl_callback_handler_remove();
  g_line_done = true;
  if (line) {
    g_line = std::string(line);
    free(line);
  } else {
    g_line.reset();
  }
}

/// One line from the terminal; nullopt at end of input. Ctrl-C discards the
/// line being typed (and only that) while the prompt is shown.
std::optional<std::string> ReadTerminalLine(const std::string& prompt) {
  g_line.reset();
  g_line_done = false;
  struct sigaction on_interrupt {}, previous {};
  on_interrupt.sa_handler = OnInterrupt;
  sigemptyset(&on_interrupt.sa_mask);
  on_interrupt.sa_flags = 0;  // interrupt select()
  sigaction(SIGINT, &on_interrupt, &previous);
  rl_callback_handler_install(prompt.c_str(), OnLine);
  const int fd = fileno(rl_instream ? rl_instream : stdin);
  while (!g_line_done) {
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    const int ready = select(fd + 1, &fds, nullptr, nullptr, nullptr);
    if (ready < 0) {
      if (errno != EINTR) break;
      if (g_interrupted) {
        g_interrupted = 0;
        rl_free_line_state();
        rl_crlf();
        rl_replace_line("", 0);
        rl_on_new_line();
        rl_redisplay();
      }
      continue;
    }
    if (ready > 0) rl_callback_read_char();
  }
  if (!g_line_done) rl_callback_handler_remove();
  sigaction(SIGINT, &previous, nullptr);
  return g_line;
}

int RunShellCommand(const std::string& db, CommandEnv& env) {
  if (g_in_shell) throw CommandError("shell: already in the shell");
  g_in_shell = true;
  struct Reset {
    ~Reset() { g_in_shell = false; }
  } reset;
  if (isatty(STDIN_FILENO)) return RunInteractiveShell(db, env);
  CommandEnv script_env = env;
  script_env.progress = false;
  return RunShellScript(std::cin, db, script_env);
}

}  // namespace

std::vector<std::string> SplitCommandLine(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else if (c == '#' && !in_word) {
      break;
    } else if (c == '\'') {
      const size_t close = line.find('\'', i + 1);
      if (close == std::string::npos) throw CommandError("unterminated ' quote in: " + line);
      word += line.substr(i + 1, close - i - 1);
      i = close;
      in_word = true;
    } else if (c == '"') {
      size_t j = i + 1;
      for (; j < line.size() && line[j] != '"'; ++j) {
        if (line[j] == '\\' && j + 1 < line.size() && (line[j + 1] == '"' || line[j + 1] == '\\')) ++j;
        word += line[j];
      }
      if (j >= line.size()) throw CommandError("unterminated \" quote in: " + line);
      i = j;
      in_word = true;
    } else if (c == '\\') {
      if (i + 1 < line.size()) word += line[++i];
      in_word = true;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

std::string HistoryPath() {
  if (const char* path = std::getenv("MOTIVE_HISTORY"); path && *path) return path;
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.motive_history";
  return "";
}

int RunShellScript(std::istream& in, const std::string& db, CommandEnv& env) {
  Shell shell(db, env);
  bool all_ok = true;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::ostringstream err;
    const bool go_on = shell.Execute(line, all_ok, err);
    // Messages name the script line they belong to.
    std::istringstream messages(err.str());
    for (std::string message; std::getline(messages, message);) *env.err << "line " << number << ": " << message << "\n";
    if (!go_on) break;
  }
  return all_ok ? 0 : 1;
}

int RunInteractiveShell(const std::string& db, CommandEnv& env) {
  Shell shell(db, env);
  const std::string history = HistoryPath();
  using_history();
  stifle_history(kHistoryLines);
  if (!history.empty()) read_history(history.c_str());
  g_completion.db = db;
  g_completion.env = &shell.env();
  rl_readline_name = "motive";
  rl_attempted_completion_function = AttemptCompletion;
  rl_completer_word_break_characters = " \t\n";
  rl_catch_signals = 0;
  *env.out << "motive shell on " << db << " (help lists the commands, Tab completes, quit leaves)\n";
  bool ok = true;
  while (true) {
    env.out->flush();
    const auto line = ReadTerminalLine(shell.Prompt());
    if (!line) {
      *env.out << "\n";
      break;
    }
    const bool blank = line->find_first_not_of(" \t") == std::string::npos;
    if (!blank) {
      HIST_ENTRY* last = history_length > 0 ? history_get(history_base + history_length - 1) : nullptr;
      if (!last || *line != last->line) add_history(line->c_str());
      if (!history.empty()) write_history(history.c_str());
    }
    if (!shell.Execute(*line, ok, *env.err)) break;
  }
  return 0;
}

std::vector<std::string> CompleteLine(const std::string& line_before_cursor, const std::string& db,
                                      const CommandEnv& env) {
  // Words so far; the last one is being completed unless the line ends in a blank.
  std::vector<std::string> words;
  try {
    words = SplitCommandLine(line_before_cursor);
  } catch (const CommandError&) {
    return {};
  }
  const bool fresh = line_before_cursor.empty() || line_before_cursor.back() == ' ' || line_before_cursor.back() == '\t';
  const std::string text = fresh || words.empty() ? "" : words.back();
  if (!fresh && !words.empty()) words.pop_back();

  std::vector<std::string> out;
  auto add = [&](const std::vector<std::string>& items, const std::string& prefix = "", const std::string& suffix = "") {
    for (const auto& item : items) out.push_back(prefix + item + suffix);
  };
  auto finish = [&] {
    std::vector<std::string> matching;
    std::set<std::string> seen;
    for (const auto& c : out)
      if (c.rfind(text, 0) == 0 && seen.insert(c).second) matching.push_back(c);
    return matching;
  };

  if (words.empty()) {
    for (const auto& spec : CommandTable())
      if (spec.name != "shell") out.push_back(spec.name);
    add(ShellCommands());
    return finish();
  }
  const std::string command = words[0];
  const auto& shapes = Shapes();
  const CommandShape* shape = nullptr;
  if (const auto it = shapes.find(command); it != shapes.end()) shape = &it->second;
  size_t first_positional = 1;
  std::string verb;
  if (shape && words.size() >= 2 && shape->subcommands.count(words[1])) {
    verb = words[1];
    shape = &shape->subcommands.at(verb);
    first_positional = 2;
  }
  // Positional words so far: everything after the command that is not an
  // option or an option's value.
  std::vector<std::string> positionals;
  std::string pending_option;
  for (size_t i = first_positional; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (!pending_option.empty()) {
      pending_option.clear();
      continue;
    }
    if (!w.empty() && w[0] == '-') {
      if (shape && shape->value_options.count(w) && w.find('=') == std::string::npos) pending_option = w;
      continue;
    }
    positionals.push_back(w);
  }
  const DbFacts facts = ReadFacts(db);
  if (!pending_option.empty()) {
    if (pending_option == "--demo") add(facts.demos);
    else if (pending_option == "--object") add(facts.objects);
    else if (pending_option == "--run") add(facts.runs);
    else if (pending_option == "--set") add(ParamNames(), "", "=");
    return finish();
  }
  if (!text.empty() && text[0] == '-') {
    if (shape) add(shape->options);
    return finish();
  }
  const size_t k = positionals.size();
  const auto is_demo = [&](const std::string& w) {
    return std::find(facts.demos.begin(), facts.demos.end(), w) != facts.demos.end();
  };
  const std::vector<std::string> current = SegmentIndices(db, env.current_demo);
  if (command == "open" && k == 0) add(facts.demos);
  else if (command == "seg" && k == 0) add(current);
  else if ((command == "set" || command == "unset") && k == 0) add(ParamNames());
  else if (command == "show" && k == 0) add({"params", "context"});
  else if (command == "help" && k == 0) {
    for (const auto& spec : CommandTable()) out.push_back(spec.name);
  } else if (command == "ls") {
    if (k == 0) add({"demos", "runs", "segments"});
    else if (k == 1 && positionals[0] == "segments") add(facts.demos);
  } else if (command == "goal" || command == "history") {
    if (k == 0) add(facts.demos);
  } else if (command == "explain" || (command == "segment" && !verb.empty() && verb != "add")) {
    if (k == 0) {
      add(facts.demos);
      add(current);
    } else if (k == 1 && is_demo(positionals[0])) {
      add(SegmentIndices(db, positionals[0]));
    }
  } else if (command == "segment" && verb == "add") {
    if (k == 0) add(facts.demos);
  } else if (command == "label") {
    if (k == 0) {
      add(facts.demos);
      add(current);
      add(Judgements());
    } else if (k == 1 && is_demo(positionals[0])) {
      add(SegmentIndices(db, positionals[0]));
    } else if (k <= 2) {
      add(Judgements());
    }
  } else if (command == "find") {
    const size_t eq = text.find_first_of("=!~");
    const std::string key = eq == std::string::npos ? "" : text.substr(0, eq);
    const std::string op = eq == std::string::npos ? "" : text.substr(eq, text[eq] == '!' ? 2 : 1);
    if (key.empty()) add(FindKeys(), "", "=");
    else if (key == "demo") add(facts.demos, key + op);
    else if (key == "object") add(facts.objects, key + op);
    else if (key == "decision") add({"task", "motion", "none", "-"}, key + op);
    else if (key == "label") add({"intended", "unintended", "unsure", "-"}, key + op);
    else if (key == "origin") add({"automatic", "edited"}, key + op);
  } else if (shape && verb.empty() && k == 0 && !shape->subcommands.empty()) {
    for (const auto& [name, child] : shape->subcommands) out.push_back(name);
  }
  return finish();
}

void AddShellCommands(std::vector<CommandSpec>& table) {
  table.push_back({"shell",
                   "an interactive session (history, Tab completion, open/seg/frame context) running these "
                   "commands; reads a script when standard input is not a terminal",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto db = std::make_shared<std::string>();
                     AddDbOption(sub, *db, env);
                     return [db, &env] { return RunShellCommand(*db, env); };
                   }});
}

}  // namespace motive
