#include "app/shell.h"

#include "app/editing.h"
#include "app/find_query.h"
#include "app/pipeline.h"
#include "app/table.h"
#include "reasoning/agreement.h"
#include "store/database.h"

#include <readline/history.h>
#include <readline/readline.h>
#include <sys/select.h>
#include <unistd.h>

#include <algorithm>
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

// ------------------------------------------------------------ shell verbs
// Each runs on the words of its line (the verb first) against the session's
// context in `env`; env.default_db is the shell's project file.

void PrintSegment(Database& db, const DemoRecord& demo, int index, std::ostream& out) {
  const auto segments = db.ReadSegments(demo.id);
  const Segment& s = segments.at(static_cast<size_t>(index));
  const Domain domain = db.ReadDomain();
  const ObjectModel* object = domain.FindObjectById(s.obj_id);
  out << "demo " << demo.info.id << " segment " << index << ": " << (object ? object->name : std::to_string(s.obj_id))
      << ", frames " << s.start_frame << "–" << s.end_frame << " ("
      << (s.origin == SegmentOrigin::kEdited ? "edited" : "automatic") << ")";
  if (const auto run = db.ReadLatestRunCovering(demo.id, RunCoverage::kDecisions)) {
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

int Open(const std::vector<std::string>& words, CommandEnv& env) {
  if (words.size() != 2) throw CommandError("open: open DEMO");
  const std::string& path = env.default_db;
  auto db = Database::Open(path, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo(words[1]);
  if (!demo) throw CommandError("open: no demo \"" + words[1] + "\" in " + path);
  env.current_demo = demo->info.id;
  env.current_segment = -1;
  env.current_frame = -1;
  const size_t segments = db->ReadSegments(demo->id).size();
  *env.out << "demo " << demo->info.id << (demo->info.task.empty() ? "" : " (" + demo->info.task + ")") << ": "
           << demo->info.num_frames << " frames at " << demo->info.fps << " fps, " << segments << " segment"
           << (segments == 1 ? "" : "s") << "\n";
  return 0;
}

/// The N of `seg N` or `frame N` (words[0]), which needs a current demo; `usage` is the synopsis.
int NumberInCurrentDemo(const std::vector<std::string>& words, const CommandEnv& env, const std::string& usage) {
  const std::string& command = words[0];
  if (words.size() != 2) throw CommandError(command + ": " + usage);
  if (env.current_demo.empty()) throw CommandError(command + ": open a demo first (open DEMO)");
  return ParseWhole(words[1], command);
}

/// The current demo, read again from the project file (`command` names who asks).
DemoRecord CurrentDemo(Database& db, const CommandEnv& env, const std::string& command) {
  const auto demo = db.ReadDemo(env.current_demo);
  if (!demo) throw CommandError(command + ": demo " + env.current_demo + " is no longer in " + env.default_db);
  return *demo;
}

int Seg(const std::vector<std::string>& words, CommandEnv& env) {
  const int index = NumberInCurrentDemo(words, env, "seg N (the segment index in the current demo)");
  auto db = Database::Open(env.default_db, Database::Mode::kReadOnly);
  const DemoRecord demo = CurrentDemo(*db, env, "seg");
  const int n = static_cast<int>(db->ReadSegments(demo.id).size());
  if (index >= n)
    throw CommandError("seg: demo " + env.current_demo + " has " + std::to_string(n) + " segments" +
                       (n ? " (0.." + std::to_string(n - 1) + ")" : "") + ", not " + std::to_string(index));
  env.current_segment = index;
  PrintSegment(*db, demo, index, *env.out);
  return 0;
}

int Frame(const std::vector<std::string>& words, CommandEnv& env) {
  const int frame = NumberInCurrentDemo(words, env, "frame N");
  auto db = Database::Open(env.default_db, Database::Mode::kReadOnly);
  const DemoRecord demo = CurrentDemo(*db, env, "frame");
  if (frame >= demo.info.num_frames)
    throw CommandError("frame: demo " + demo.info.id + " has frames 0–" + std::to_string(demo.info.num_frames - 1) +
                       ", not " + std::to_string(frame));
  env.current_frame = frame;
  std::ostream& out = *env.out;
  out << "frame " << frame;
  if (demo.info.fps > 0) out << " (" << std::fixed << std::setprecision(2) << frame / demo.info.fps << " s)";
  out << "\n";
  out.unsetf(std::ios::floatfield);
  return 0;
}

int Context(const CommandEnv& env) {
  std::ostream& out = *env.out;
  out << "db       " << env.default_db << "\n";
  out << "demo     " << (env.current_demo.empty() ? "-" : env.current_demo) << "\n";
  out << "segment  " << (env.current_segment < 0 ? "-" : std::to_string(env.current_segment)) << "\n";
  out << "frame    " << (env.current_frame < 0 ? "-" : std::to_string(env.current_frame)) << "\n";
  out << "params   ";
  const auto& params = env.session_params;
  if (params.empty()) out << "defaults";
  for (auto it = params.begin(); it != params.end(); ++it)
    out << (it == params.begin() ? "" : " ") << it->first << "=" << it->second;
  out << "\n";
  if (!env.found_segments.empty())
    out << "found    " << env.found_segments.size() << " segments, next is " << env.found_next + 1 << "\n";
  return 0;
}

int Set(const std::vector<std::string>& words, CommandEnv& env) {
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
  env.session_params[name] = value;
  *env.out << name << " = " << value << " (passed to `reason` in this session)\n";
  return 0;
}

int Unset(const std::vector<std::string>& words, CommandEnv& env) {
  if (words.size() != 2) throw CommandError("unset: unset NAME");
  if (!env.session_params.erase(words[1])) throw CommandError("unset: " + words[1] + " is not set in this session");
  *env.out << words[1] << " back to its default\n";
  return 0;
}

int ShowParams(const CommandEnv& env) {
  Table table({"name", "value", "default", "range", "what"});
  const MethodConfig defaults = MethodConfig::Defaults("ours");
  for (const auto& spec : defaults.params.List()) {
    std::ostringstream def, range;
    def << spec.value;
    range << spec.min << " … " << spec.max;
    const auto it = env.session_params.find(spec.name);
    table.AddRow({spec.name, it == env.session_params.end() ? def.str() : it->second + " *", def.str(), range.str(),
                  spec.help});
  }
  table.Print(*env.out);
  *env.out << "* set in this session (set NAME VALUE, unset NAME)\n";
  return 0;
}

int Show(const std::vector<std::string>& words, CommandEnv& env) {
  if (words.size() == 2 && words[1] == "params") return ShowParams(env);
  if (words.size() == 2 && words[1] == "context") return Context(env);
  throw CommandError("show: show params | show context");
}

int Next(const std::vector<std::string>& /*words*/, CommandEnv& env) {
  if (env.found_segments.empty()) throw CommandError("next: no find result yet (find FILTER... first)");
  std::ostream& out = *env.out;
  auto db = Database::Open(env.default_db, Database::Mode::kReadOnly);
  while (env.found_next < env.found_segments.size()) {
    const size_t position = env.found_next++;
    const auto& [demo_name, segment_id] = env.found_segments[position];
    const auto demo = db->ReadDemo(demo_name);
    const int index = demo ? SegmentIndexOf(*db, demo->id, segment_id) : -1;
    if (index < 0) {
      out << "[" << position + 1 << "/" << env.found_segments.size() << "] a segment of demo " << demo_name
          << " that is gone since the find\n";
      continue;
    }
    if (env.current_demo != demo_name) env.current_frame = -1;
    env.current_demo = demo_name;
    env.current_segment = index;
    out << "[" << position + 1 << "/" << env.found_segments.size() << "] ";
    PrintSegment(*db, *demo, index, out);
    return 0;
  }
  out << "end of the find result (" << env.found_segments.size() << " segments); find again to start over\n";
  return 0;
}

int Help(const std::vector<std::string>& words, CommandEnv& env) {
  if (words.size() >= 2) {
    std::vector<std::string> args(words.begin() + 1, words.end());
    args.push_back("--help");
    return RunCommand(args, env);
  }
  Table commands({"command", "what"});
  Table shell({"command", "what"});
  for (const auto& spec : CommandTable()) {
    if (spec.shell_only && !spec.usage.empty()) shell.AddRow({spec.usage, spec.summary});
    if (!spec.shell_only && spec.name != "shell") commands.AddRow({spec.name, spec.summary});
  }
  commands.Print(*env.out);
  *env.out << "\nin the shell:\n";
  shell.Print(*env.out);
  return 0;
}

int Quit(const std::vector<std::string>& /*words*/, CommandEnv& env) {
  env.quit = true;
  return 0;
}

// ---------------------------------------------------------------- session

class Shell {
 public:
  Shell(const std::string& db, CommandEnv& outer) {
    env_ = outer;
    env_.default_db = db;
    env_.quit = false;
  }

  /// Runs one line; false when the session should end. `ok` turns false on failure.
  bool Execute(const std::string& line, bool& ok, std::ostream& err);
  std::string Prompt() const;
  CommandEnv& env() { return env_; }

 private:
  std::vector<std::string> WithSessionParams(std::vector<std::string> words) const;

  CommandEnv env_;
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
  int code = 0;
  try {
    std::vector<std::string> words = SplitCommandLine(line);
    // A command as messages suggest it, `motive reason ...`, runs as `reason ...`.
    if (words.size() > 1 && words[0] == "motive") words.erase(words.begin());
    if (!words.empty()) {
      const CommandSpec* spec = FindCommand(words[0]);
      if (spec && spec->shell_only) code = spec->shell_run(words, env_);
      else if (words[0] == "shell") throw CommandError("shell: already in the shell");
      else code = RunCommand(WithSessionParams(words), env_);
    }
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    code = 1;
  }
  env_.err = saved_err;
  if (code != 0) ok = false;
  env_.out->flush();
  return !env_.quit;
}

std::vector<std::string> Shell::WithSessionParams(std::vector<std::string> words) const {
  const auto& params = env_.session_params;
  if (params.empty()) return words;
  const bool reason = words[0] == "reason";
  const bool segment_all = words[0] == "segment" && ReadCommandWords(words).verb.empty();
  if (!reason && !segment_all) return words;
  std::set<std::string> given;
  for (size_t i = 1; i < words.size(); ++i) {
    std::string assignment;
    if (words[i] == "--set" && i + 1 < words.size()) assignment = words[i + 1];
    else if (words[i].rfind("--set=", 0) == 0) assignment = words[i].substr(6);
    if (!assignment.empty()) given.insert(assignment.substr(0, assignment.find('=')));
  }
  for (const auto& [name, value] : params) {
    if (given.count(name)) continue;
    // `segment` segments only: it takes the segmentation parameters.
    if (segment_all && name.rfind("seg_", 0) != 0) continue;
    words.push_back("--set");
    words.push_back(name + "=" + value);
  }
  return words;
}

// ------------------------------------------------------------- completion

/// What the next positional word may be: the argument, and the demo a
/// kSegment argument indexes.
struct NextArg {
  const ArgSpec* arg = nullptr;
  std::string demo;
};

bool Fits(const ArgSpec& arg, const std::string& word, const DbFacts& facts) {
  const auto in = [&word](const std::vector<std::string>& items) {
    return std::find(items.begin(), items.end(), word) != items.end();
  };
  switch (arg.kind) {
    case ArgKind::kDemo: return in(facts.demos);
    case ArgKind::kSegment: return IsNumber(word);
    case ArgKind::kJudgement: return in(AgreementJudgements());
    case ArgKind::kWord: return in(arg.words);
    default: return true;
  }
}

/// The arguments the positional after `typed` may be: one for each number of
/// leading context arguments left out that fits the words typed so far.
std::vector<NextArg> NextArgs(const std::vector<ArgSpec>& args, const std::vector<std::string>& typed,
                              const CommandEnv& env, const DbFacts& facts) {
  const auto at = [&args](size_t i) -> const ArgSpec* {
    if (i < args.size()) return &args[i];
    return !args.empty() && args.back().repeated ? &args.back() : nullptr;
  };
  size_t leading = 0;
  while (leading < args.size() && args[leading].from_context) ++leading;
  std::vector<NextArg> next;
  for (size_t omitted = 0; omitted <= leading; ++omitted) {
    // Typed word i stands for argument i + omitted; the ones left out come from the context.
    std::string demo = env.current_demo;
    bool fits = true;
    for (size_t i = 0; i < typed.size() && fits; ++i) {
      const ArgSpec* arg = at(i + omitted);
      fits = arg && Fits(*arg, typed[i], facts);
      if (fits && arg->kind == ArgKind::kDemo) demo = typed[i];
    }
    if (const ArgSpec* arg = at(typed.size() + omitted); fits && arg) next.push_back({arg, demo});
  }
  return next;
}

/// The candidates of the argument `next` for the word `text` being typed.
void AddCandidates(const NextArg& next, const std::string& text, const std::string& db, const DbFacts& facts,
                   std::vector<std::string>& out) {
  const auto add = [&out](const std::vector<std::string>& items, const std::string& prefix = "",
                          const std::string& suffix = "") {
    for (const auto& item : items) out.push_back(prefix + item + suffix);
  };
  switch (next.arg->kind) {
    case ArgKind::kDemo: add(facts.demos); break;
    case ArgKind::kSegment: add(SegmentIndices(db, next.demo)); break;
    case ArgKind::kJudgement: add(AgreementJudgements()); break;
    case ArgKind::kParam: add(ParamNames()); break;
    case ArgKind::kWord: add(next.arg->words); break;
    case ArgKind::kCommand:
      for (const auto& spec : CommandTable())
        if (!spec.shell_only) out.push_back(spec.name);
      break;
    case ArgKind::kFindTerm: {
      const size_t eq = text.find_first_of("=!~");
      const std::string key = eq == std::string::npos ? "" : text.substr(0, eq);
      const std::string op = eq == std::string::npos ? "" : text.substr(eq, text[eq] == '!' ? 2 : 1);
      if (key.empty()) {
        add(FindTextKeys(), "", "=");
        add(FindNumericKeys(), "", "=");
      } else if (key == "demo") {
        add(facts.demos, key + op);
      } else if (key == "object") {
        add(facts.objects, key + op);
      } else if (key == "decision") {
        add(AgreementDecisions(), key + op);
      } else if (key == "label") {
        add(AgreementJudgements(), key + op);
        out.push_back(key + op + "-");
      } else if (key == "origin") {
        add({"automatic", "edited"}, key + op);
      }
      break;
    }
    case ArgKind::kText:
    case ArgKind::kFrame:
    case ArgKind::kPath: break;
  }
}

/// Splits the line before the cursor into the words before the one being
/// typed and that one (empty when the line ends in a blank); false when it
/// does not split (an open quote).
bool SplitForCompletion(const std::string& before, std::vector<std::string>& words, std::string& text) {
  try {
    words = SplitCommandLine(before);
  } catch (const CommandError&) {
    return false;
  }
  const bool fresh = before.empty() || before.back() == ' ' || before.back() == '\t';
  text = fresh || words.empty() ? "" : words.back();
  if (!fresh && !words.empty()) words.pop_back();
  return true;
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
/// a positional the command declares a path (the dataset folder of `import`).
bool WantsPath(const std::string& before, const std::string& db, const CommandEnv& env) {
  std::vector<std::string> words;
  std::string text;
  if (!SplitForCompletion(before, words, text) || words.empty()) return false;
  static const std::set<std::string> path_options = {"--db", "-o", "--out", "--env", "--state", "--png"};
  if (path_options.count(words.back())) return true;
  const CommandWords line = ReadCommandWords(words);
  if (!line.args || !line.pending_option.empty()) return false;
  for (const auto& next : NextArgs(*line.args, line.positionals, env, ReadFacts(db)))
    if (next.arg->kind == ArgKind::kPath) return true;
  return false;
}

char** AttemptCompletion(const char* text, int /*start*/, int /*end*/) {
  const std::string before(rl_line_buffer, static_cast<size_t>(rl_point));
  // Paths complete as file names (readline's own completion); nothing else does.
  rl_attempted_completion_over = WantsPath(before, g_completion.db, *g_completion.env) ? 0 : 1;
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

int RunShellCommand(const std::string& db, bool echo, CommandEnv& env) {
  if (g_in_shell) throw CommandError("shell: already in the shell");
  g_in_shell = true;
  struct Reset {
    ~Reset() { g_in_shell = false; }
  } reset;
  if (isatty(STDIN_FILENO)) return RunInteractiveShell(db, env);
  CommandEnv script_env = env;
  script_env.progress = false;
  return RunShellScript(std::cin, db, script_env, echo);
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

int RunShellScript(std::istream& in, const std::string& db, CommandEnv& env, bool echo) {
  Shell shell(db, env);
  bool all_ok = true;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (echo && line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t\r")] != '#') {
      *env.out << shell.Prompt() << line << "\n";
      env.out->flush();
    }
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
  std::string text;
  if (!SplitForCompletion(line_before_cursor, words, text)) return {};

  std::vector<std::string> out;
  auto add = [&](const std::vector<std::string>& items, const std::string& suffix = "") {
    for (const auto& item : items) out.push_back(item + suffix);
  };
  auto finish = [&] {
    std::vector<std::string> matching;
    std::set<std::string> seen;
    for (const auto& c : out)
      if (c.rfind(text, 0) == 0 && seen.insert(c).second) matching.push_back(c);
    return matching;
  };

  if (words.empty()) {
    for (const auto& spec : CommandTable()) {
      if (spec.name == "shell") continue;
      out.push_back(spec.name);
      add(spec.aliases);
    }
    return finish();
  }
  const CommandWords line = ReadCommandWords(words);
  const DbFacts facts = ReadFacts(db);
  if (!line.pending_option.empty()) {
    const std::string& option = line.pending_option;
    if (option == "--demo") add(facts.demos);
    else if (option == "--object") add(facts.objects);
    else if (option == "--run") add(facts.runs);
    else if (option == "--set") add(ParamNames(), "=");
    return finish();
  }
  if (!text.empty() && text[0] == '-') {
    if (line.shape) add(line.shape->options);
    return finish();
  }
  if (line.args)
    for (const auto& next : NextArgs(*line.args, line.positionals, env, facts))
      AddCandidates(next, text, db, facts, out);
  // A command with verbs (segment set, ...): the verb.
  if (line.shape && line.verb.empty() && line.positionals.empty())
    for (const auto& [name, child] : line.shape->subcommands) out.push_back(name);
  return finish();
}

void AddShellCommands(std::vector<CommandSpec>& table) {
  table.push_back({"shell",
                   "an interactive session (history, Tab completion, open/seg/frame context) running these "
                   "commands; reads a script when standard input is not a terminal",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto db = std::make_shared<std::string>();
                     auto echo = std::make_shared<bool>(false);
                     AddDbOption(sub, *db, env);
                     sub.add_flag("--echo", *echo,
                                  "reading a script: print each command after its prompt before its output, "
                                  "as a session on a terminal reads (for transcripts)");
                     return [db, echo, &env] { return RunShellCommand(*db, *echo, env); };
                   }});
  // The shell's own verbs, in the order its help lists them.
  const auto verb = [&table](std::string name, std::string usage, std::string summary, std::vector<ArgSpec> args,
                             std::function<int(const std::vector<std::string>&, CommandEnv&)> run,
                             std::vector<std::string> aliases = {}) {
    CommandSpec spec;
    spec.name = std::move(name);
    spec.summary = std::move(summary);
    spec.args = std::move(args);
    spec.shell_only = true;
    spec.shell_run = std::move(run);
    spec.aliases = std::move(aliases);
    spec.usage = std::move(usage);
    table.push_back(std::move(spec));
  };
  verb("open", "open DEMO", "make DEMO the current demo (commands may leave it out)", {{"DEMO", ArgKind::kDemo}}, Open);
  verb("seg", "seg N", "make segment N of the current demo the current segment", {{"N", ArgKind::kSegment}}, Seg);
  verb("frame", "frame N", "make frame N the current frame", {{"N", ArgKind::kFrame}}, Frame);
  verb("context", "context | where", "the current demo, segment, frame and session parameters", {},
       [](const std::vector<std::string>&, CommandEnv& env) { return Context(env); }, {"where"});
  verb("set", "set NAME VALUE", "a parameter passed to `reason` as --set (unset NAME)",
       {{"NAME", ArgKind::kParam}, {"VALUE", ArgKind::kText}}, Set);
  verb("unset", "", "a session parameter back to its default", {{"NAME", ArgKind::kParam}}, Unset);
  verb("show", "show params", "every parameter with its value, default and range",
       {{"WHAT", ArgKind::kWord, false, {"params", "context"}}}, Show);
  verb("next", "next", "step to the next segment of the last `find`", {}, Next);
  verb("help", "help [COMMAND]", "this list, or a command's options", {{"COMMAND", ArgKind::kCommand}}, Help);
  verb("quit", "quit | exit", "leave (Ctrl-D too)", {}, Quit, {"exit"});
}

}  // namespace motive
