// Annotation commands: the segment edit verbs (subcommands of `segment`),
// label, history, undo, redo, find and agreement.
#include "app/cli.h"
#include "app/editing.h"
#include "app/pipeline.h"
#include "app/table.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

std::string Fixed(double value, int digits = 3) {
  if (std::isnan(value)) return "-";
  if (!std::isfinite(value)) return value > 0 ? "∞" : "−∞";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

json NumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

std::string ObjectName(const Domain& domain, int obj_id) {
  const ObjectModel* o = domain.FindObjectById(obj_id);
  return o ? o->name : "object " + std::to_string(obj_id);
}

int ParseIndex(const std::string& text, const std::string& command) {
  size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 0 || text.empty())
    throw CommandError(command + ": a segment index is a whole number ≥ 0, not \"" + text + "\"");
  return value;
}

/// A signed number of frames such as "+5", "-3" or "2".
int ParseDelta(const std::string& text, const std::string& option, const std::string& command) {
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size())
    throw CommandError(command + ": " + option + " takes a number of frames such as +5 or -3, not \"" + text + "\"");
  return value;
}

struct Target {
  std::string demo;
  int segment = -1;
};

/// DEMO SEG, SEG (of the shell's current demo) or nothing (the current segment).
Target ResolveTarget(const std::vector<std::string>& positionals, const CommandEnv& env, const std::string& command,
                     bool needs_segment) {
  Target target;
  const std::string usage = command + (needs_segment ? " DEMO SEG" : " DEMO");
  if (!needs_segment) {
    if (positionals.size() > 1) throw CommandError(command + ": too many arguments (" + usage + ")");
    target.demo = positionals.empty() ? env.current_demo : positionals[0];
    if (target.demo.empty())
      throw CommandError(command + ": name the demo (" + usage + "), or `open` one in the shell");
    return target;
  }
  if (positionals.size() > 2) throw CommandError(command + ": too many arguments (" + usage + ")");
  if (positionals.size() == 2) return {positionals[0], ParseIndex(positionals[1], command)};
  target.demo = env.current_demo;
  if (target.demo.empty())
    throw CommandError(command + ": name the demo and segment (" + usage +
                       "), or choose them with `open` and `seg` in the shell");
  if (positionals.size() == 1) {
    target.segment = ParseIndex(positionals[0], command);
  } else {
    target.segment = env.current_segment;
    if (target.segment < 0)
      throw CommandError(command + ": name the segment (" + usage + "), or choose one with `seg N` in the shell");
  }
  return target;
}

/// Prints what an edit did and points the shell's context at its segment.
int ReportEdit(const EditOutcome& outcome, Database& db, CommandEnv& env, bool json_output) {
  const auto demo = db.ReadDemo(outcome.demo);
  const std::vector<Segment> segments = demo ? db.ReadSegments(demo->id) : std::vector<Segment>{};
  auto index_of = [&](int64_t id) {
    for (size_t i = 0; i < segments.size(); ++i)
      if (segments[i].id == id) return static_cast<int>(i);
    return -1;
  };
  std::vector<int> stale;
  for (int64_t id : outcome.stale_segments) stale.push_back(index_of(id));
  std::sort(stale.begin(), stale.end());
  const int focus = outcome.focus_segment_id ? index_of(outcome.focus_segment_id) : -1;
  if (!env.current_demo.empty() && env.current_demo == outcome.demo) env.current_segment = focus;
  for (const auto& w : outcome.warnings) *env.err << "warning: " << w << "\n";
  if (json_output) {
    *env.out << json{{"edit", outcome.edit_id},     {"kind", outcome.kind},         {"demo", outcome.demo},
                     {"summary", outcome.summary},  {"warnings", outcome.warnings}, {"stale_segments", stale},
                     {"segment", focus < 0 ? json(nullptr) : json(focus)}}
                    .dump(2)
             << "\n";
    return 0;
  }
  const bool replayed = outcome.summary.rfind("undid ", 0) == 0 || outcome.summary.rfind("redid ", 0) == 0;
  *env.out << (replayed ? "" : "edit " + std::to_string(outcome.edit_id) + ": ") << outcome.summary << "\n";
  if (!stale.empty()) {
    *env.out << "stale: segment" << (stale.size() == 1 ? " " : "s ");
    for (size_t i = 0; i < stale.size(); ++i) *env.out << (i ? ", " : "") << stale[i];
    *env.out << " and the goal of demo " << outcome.demo << " (`reason` recomputes only these)\n";
  }
  return 0;
}

// ------------------------------------------------------------ segment edits

struct EditArgs {
  std::vector<std::string> targets;
  int start = 0, end = 0, at = 0;
  std::string start_delta, end_delta, object;
  bool json_output = false;
  CLI::Option* start_option = nullptr;
  CLI::Option* end_option = nullptr;
};

using EditRunner = std::function<int(EditArgs&, Database&, CommandEnv&)>;

void AddEditVerb(CLI::App& segment, const std::string& name, const std::string& summary,
                 const std::shared_ptr<std::string>& db, CommandEnv& env,
                 const std::shared_ptr<std::function<int()>>& chosen, bool needs_segment,
                 const std::function<void(CLI::App&, EditArgs&)>& options, const EditRunner& run) {
  CLI::App* verb = segment.add_subcommand(name, summary);
  verb->fallthrough();  // --db before or after the verb
  auto args = std::make_shared<EditArgs>();
  verb->add_option("TARGET", args->targets,
                   needs_segment ? "DEMO SEG: the demo and the segment index (in the shell: the current ones)"
                                 : "the demo (in the shell: the current one)")
      ->expected(0, needs_segment ? 2 : 1);
  options(*verb, *args);
  verb->add_flag("--json", args->json_output, "print what was done as JSON");
  verb->callback([chosen, args, db, &env, run] {
    *chosen = [args, db, &env, run] {
      auto database = Database::Open(*db, Database::Mode::kReadWrite);
      return run(*args, *database, env);
    };
  });
}

}  // namespace

std::shared_ptr<std::function<int()>> AddSegmentEditSubcommands(CLI::App& segment, std::shared_ptr<std::string> db,
                                                                 CommandEnv& env) {
  auto chosen = std::make_shared<std::function<int()>>();
  auto none = [](CLI::App&, EditArgs&) {};
  AddEditVerb(
      segment, "set", "set a segment's first and/or last frame (inclusive)", db, env, chosen, true,
      [](CLI::App& v, EditArgs& a) {
        a.start_option = v.add_option("--start", a.start, "the first frame");
        a.end_option = v.add_option("--end", a.end, "the last frame");
      },
      [](EditArgs& a, Database& database, CommandEnv& e) {
        const Target t = ResolveTarget(a.targets, e, "segment set", true);
        const auto outcome = SetSegmentFrames(database, t.demo, t.segment,
                                              a.start_option->count() ? std::optional<int>(a.start) : std::nullopt,
                                              a.end_option->count() ? std::optional<int>(a.end) : std::nullopt);
        return ReportEdit(outcome, database, e, a.json_output);
      });
  AddEditVerb(
      segment, "nudge", "move a segment's boundaries by some frames (--end +5, --start -3)", db, env, chosen, true,
      [](CLI::App& v, EditArgs& a) {
        v.add_option("--start", a.start_delta, "frames to move the first frame by (+N later, -N earlier)");
        v.add_option("--end", a.end_delta, "frames to move the last frame by (+N later, -N earlier)");
      },
      [](EditArgs& a, Database& database, CommandEnv& e) {
        const Target t = ResolveTarget(a.targets, e, "segment nudge", true);
        const int start = a.start_delta.empty() ? 0 : ParseDelta(a.start_delta, "--start", "segment nudge");
        const int end = a.end_delta.empty() ? 0 : ParseDelta(a.end_delta, "--end", "segment nudge");
        return ReportEdit(NudgeSegment(database, t.demo, t.segment, start, end), database, e, a.json_output);
      });
  AddEditVerb(
      segment, "split", "split a segment in two: [start, F-1] and [F, end]", db, env, chosen, true,
      [](CLI::App& v, EditArgs& a) { v.add_option("--at", a.at, "the first frame of the second part")->required(); },
      [](EditArgs& a, Database& database, CommandEnv& e) {
        const Target t = ResolveTarget(a.targets, e, "segment split", true);
        return ReportEdit(SplitSegment(database, t.demo, t.segment, a.at), database, e, a.json_output);
      });
  AddEditVerb(
      segment, "merge", "merge a segment with the next segment of the same object", db, env, chosen, true, none,
      [](EditArgs& a, Database& database, CommandEnv& e) {
        const Target t = ResolveTarget(a.targets, e, "segment merge", true);
        return ReportEdit(MergeSegment(database, t.demo, t.segment), database, e, a.json_output);
      });
  AddEditVerb(
      segment, "delete", "delete a segment (its decisions and label go with it; undo brings them back)", db, env,
      chosen, true, none, [](EditArgs& a, Database& database, CommandEnv& e) {
        const Target t = ResolveTarget(a.targets, e, "segment delete", true);
        return ReportEdit(DeleteSegmentEdit(database, t.demo, t.segment), database, e, a.json_output);
      });
  AddEditVerb(
      segment, "add", "add a segment of an object over frames [start, end]", db, env, chosen, false,
      [](CLI::App& v, EditArgs& a) {
        v.add_option("--object", a.object, "the object that moves")->required();
        a.start_option = v.add_option("--start", a.start, "the first frame")->required();
        a.end_option = v.add_option("--end", a.end, "the last frame")->required();
      },
      [](EditArgs& a, Database& database, CommandEnv& e) {
        const Target t = ResolveTarget(a.targets, e, "segment add", false);
        return ReportEdit(AddSegment(database, t.demo, a.object, a.start, a.end), database, e, a.json_output);
      });
  return chosen;
}

namespace {

// -------------------------------------------------------------------- label

struct LabelOptions {
  std::string db, note;
  std::vector<std::string> positionals;
  bool json_output = false;
};

int RunLabel(LabelOptions& o, CommandEnv& env) {
  if (o.positionals.empty())
    throw CommandError("label: give the judgement: label DEMO SEG intended|unintended|unsure");
  const std::string judgement = o.positionals.back();
  std::vector<std::string> targets(o.positionals.begin(), o.positionals.end() - 1);
  const Target t = ResolveTarget(targets, env, "label", true);
  auto db = Database::Open(o.db, Database::Mode::kReadWrite);
  return ReportEdit(LabelSegment(*db, t.demo, t.segment, judgement, o.note), *db, env, o.json_output);
}

// --------------------------------------------------------- history, undo, redo

struct HistoryOptions {
  std::string db, demo;
  bool json_output = false;
};

int RunHistory(const HistoryOptions& o, CommandEnv& env) {
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  std::optional<int64_t> demo_id;
  if (!o.demo.empty()) {
    const auto demo = db->ReadDemo(o.demo);
    if (!demo) throw CommandError("history: no demo \"" + o.demo + "\" in " + o.db);
    demo_id = demo->id;
  }
  std::map<int64_t, std::string> names;
  for (const auto& d : db->ReadAllDemos()) names[d.id] = d.info.id;
  const auto edits = db->ReadEdits(demo_id);
  if (o.json_output) {
    json rows = json::array();
    for (const auto& e : edits)
      rows.push_back({{"id", e.id},
                      {"demo", names[e.demo_id]},
                      {"kind", e.kind},
                      {"at", e.at},
                      {"undone", e.undone},
                      {"summary", EditSummary(e)},
                      {"before", json::parse(e.before_json)},
                      {"after", json::parse(e.after_json)}});
    *env.out << rows.dump(2) << "\n";
    return 0;
  }
  if (edits.empty()) {
    *env.out << "no edits" << (o.demo.empty() ? "" : " of demo " + o.demo) << "\n";
    return 0;
  }
  Table table({"edit", "at", "demo", "kind", "state", "what"});
  for (const auto& e : edits)
    table.AddRow({std::to_string(e.id), e.at, names[e.demo_id], e.kind, e.undone ? "undone" : "done", EditSummary(e)});
  table.Print(*env.out);
  return 0;
}

struct UndoOptions {
  std::string db;
  bool json_output = false;
};

int RunUndoRedo(const UndoOptions& o, CommandEnv& env, bool undo) {
  auto db = Database::Open(o.db, Database::Mode::kReadWrite);
  const EditOutcome outcome = undo ? UndoEdit(*db) : RedoEdit(*db);
  return ReportEdit(outcome, *db, env, o.json_output);
}

// --------------------------------------------------------------------- find

/// One segment with what `find` and `agreement` ask about it.
struct SegmentRow {
  std::string demo;
  int index = 0;
  int64_t segment_id = 0;
  std::string object;
  int start = 0, end = 0;
  std::string origin;
  std::string decision = "-";  ///< "-" when the run has no decision for it
  double margin = std::numeric_limits<double>::quiet_NaN();
  bool stale = false;          ///< marked stale, for an older revision, or missing
  /// 1 when the demo's measured tracking noise could flip the decision, 0
  /// when not (and for decisions made before motive measured it); NaN
  /// without a decision.
  double uncertain = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> task_predicates;
  std::string label = "-";
  std::string note;
};

std::vector<SegmentRow> CollectRows(Database& db, const std::optional<RunRecord>& run) {
  std::vector<SegmentRow> rows;
  if (!db.HasDomain()) return rows;
  const Domain domain = db.ReadDomain();
  for (const auto& demo : db.ReadAllDemos()) {
    const auto segments = db.ReadSegments(demo.id);
    std::map<int64_t, StoredDecision> decisions;
    if (run)
      for (auto& d : db.ReadDecisions(run->id, demo.id)) decisions[d.segment_id] = std::move(d);
    std::map<int64_t, LabelRecord> labels;
    for (auto& l : db.ReadLabels(demo.id)) labels[l.segment_id] = l;
    for (size_t i = 0; i < segments.size(); ++i) {
      const Segment& s = segments[i];
      SegmentRow row;
      row.demo = demo.info.id;
      row.index = static_cast<int>(i);
      row.segment_id = s.id;
      row.object = ObjectName(domain, s.obj_id);
      row.start = s.start_frame;
      row.end = s.end_frame;
      row.origin = s.origin == SegmentOrigin::kEdited ? "edited" : "automatic";
      const auto d = decisions.find(s.id);
      if (d != decisions.end()) {
        row.decision = d->second.decision.decision;
        row.margin = d->second.decision.margin;
        row.stale = d->second.stale || d->second.segment_revision != s.revision;
        row.task_predicates = d->second.decision.task_predicates;
        row.uncertain = d->second.decision.uncertain ? 1.0 : 0.0;
      } else {
        row.stale = true;
      }
      const auto l = labels.find(s.id);
      if (l != labels.end()) {
        row.label = l->second.judgement;
        row.note = l->second.note;
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

enum class Op { kEq, kNe, kLt, kGt, kLe, kGe, kContains };

struct Term {
  std::string key;
  Op op = Op::kEq;
  std::string text;
  double number = 0.0;
};

const std::vector<std::string>& NumericKeys() {
  static const std::vector<std::string> keys = {"margin", "start", "end", "length", "stale", "uncertain"};
  return keys;
}
const std::vector<std::string>& TextKeys() {
  static const std::vector<std::string> keys = {"demo", "object", "decision", "label", "origin", "task"};
  return keys;
}

bool IsNumericKey(const std::string& key) {
  return std::find(NumericKeys().begin(), NumericKeys().end(), key) != NumericKeys().end();
}

std::string KeyList() {
  std::string list;
  for (const auto* keys : {&TextKeys(), &NumericKeys()})
    for (const auto& k : *keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

Term ParseTerm(const std::string& text) {
  const size_t at = text.find_first_of("=!<>~");
  if (at == std::string::npos || at == 0)
    throw CommandError("find: \"" + text + "\" is not KEY OP VALUE (OP: = != < > <= >= ~; keys: " + KeyList() + ")");
  Term term;
  term.key = text.substr(0, at);
  const std::string rest = text.substr(at);
  static const std::vector<std::pair<std::string, Op>> ops = {{"!=", Op::kNe}, {"<=", Op::kLe}, {">=", Op::kGe},
                                                              {"=", Op::kEq},  {"<", Op::kLt},  {">", Op::kGt},
                                                              {"~", Op::kContains}};
  std::string op_text;
  for (const auto& [name, op] : ops)
    if (rest.rfind(name, 0) == 0) {
      term.op = op;
      op_text = name;
      break;
    }
  if (op_text.empty() || (rest.size() > op_text.size() && std::string("=!<>~").find(rest[op_text.size()]) != std::string::npos))
    throw CommandError("find: unknown operator in \"" + text + "\" (use = != < > <= >= ~)");
  term.text = rest.substr(op_text.size());
  const bool known = IsNumericKey(term.key) ||
                     std::find(TextKeys().begin(), TextKeys().end(), term.key) != TextKeys().end();
  if (!known) throw CommandError("find: unknown key \"" + term.key + "\" in \"" + text + "\" (keys: " + KeyList() + ")");
  if (IsNumericKey(term.key)) {
    if (term.op == Op::kContains)
      throw CommandError("find: " + term.key + " is a number; compare it with = != < > <= >=, not ~");
    std::string value = term.text;
    const bool flag = term.key == "stale" || term.key == "uncertain";
    if (flag && (value == "yes" || value == "true")) value = "1";
    if (flag && (value == "no" || value == "false")) value = "0";
    if (value == "inf" || value == "∞") {
      term.number = std::numeric_limits<double>::infinity();
    } else {
      size_t used = 0;
      try {
        term.number = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (value.empty() || used != value.size())
        throw CommandError("find: " + term.key + " is a number, not \"" + term.text + "\" (in \"" + text + "\")");
    }
  } else if (term.op != Op::kEq && term.op != Op::kNe && term.op != Op::kContains) {
    throw CommandError("find: " + term.key + " is text; compare it with =, != or ~ (substring), not " + op_text);
  }
  return term;
}

bool Compare(double value, const Term& t) {
  if (std::isnan(value)) return t.op == Op::kNe;
  switch (t.op) {
    case Op::kEq: return value == t.number;
    case Op::kNe: return value != t.number;
    case Op::kLt: return value < t.number;
    case Op::kGt: return value > t.number;
    case Op::kLe: return value <= t.number;
    case Op::kGe: return value >= t.number;
    case Op::kContains: return false;
  }
  return false;
}

bool Matches(const SegmentRow& row, const Term& t) {
  if (t.key == "margin") return Compare(row.margin, t);
  if (t.key == "start") return Compare(row.start, t);
  if (t.key == "end") return Compare(row.end, t);
  if (t.key == "length") return Compare(row.end - row.start + 1, t);
  if (t.key == "stale") return Compare(row.stale ? 1.0 : 0.0, t);
  if (t.key == "uncertain") return Compare(row.uncertain, t);
  // Absent decisions and labels read as "-" (find label=- lists unlabelled segments).
  const std::string wanted = t.text.empty() ? "-" : t.text;
  if (t.key == "task") {
    bool any = false;
    for (const auto& atom : row.task_predicates)
      any = any || (t.op == Op::kContains ? atom.find(t.text) != std::string::npos : atom == wanted);
    if (t.op == Op::kEq && wanted == "-") any = row.task_predicates.empty();
    return t.op == Op::kNe ? !any : any;
  }
  const std::string& value = t.key == "demo"       ? row.demo
                             : t.key == "object"   ? row.object
                             : t.key == "decision" ? row.decision
                             : t.key == "label"    ? row.label
                                                   : row.origin;
  switch (t.op) {
    case Op::kEq: return value == wanted;
    case Op::kNe: return value != wanted;
    case Op::kContains: return value.find(t.text) != std::string::npos;
    default: return false;
  }
}

json RowJson(const SegmentRow& r) {
  return {{"demo", r.demo},         {"segment", r.index},        {"segment_id", r.segment_id},
          {"object", r.object},     {"start_frame", r.start},    {"end_frame", r.end},
          {"origin", r.origin},     {"decision", r.decision == "-" ? json(nullptr) : json(r.decision)},
          {"margin", NumberOrNull(r.margin)},
          {"stale", r.stale},       {"task_predicates", r.task_predicates},
          {"uncertain", std::isnan(r.uncertain) ? json(nullptr) : json(r.uncertain != 0.0)},
          {"label", r.label == "-" ? json(nullptr) : json(r.label)}, {"note", r.note}};
}

std::vector<std::string> RowCells(const SegmentRow& r) {
  return {r.demo,     std::to_string(r.index), r.object, std::to_string(r.start) + "–" + std::to_string(r.end),
          r.decision, Fixed(r.margin),         r.label,
          std::string(r.stale ? "stale" : "") + (r.stale && r.uncertain == 1.0 ? ", " : "") +
              (r.uncertain == 1.0 ? "uncertain" : "")};
}

const std::vector<std::string> kRowHeader = {"demo", "#", "object", "frames", "decision", "margin", "label", ""};

struct FindOptions {
  std::string db;
  std::vector<std::string> terms;
  int64_t run = 0;
  bool json_output = false;
};

int RunFind(const FindOptions& o, CommandEnv& env) {
  std::vector<Term> terms;
  for (const auto& t : o.terms) terms.push_back(ParseTerm(t));
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  std::optional<RunRecord> run;
  if (o.run > 0) run = SelectRun(*db, o.run, "find");
  else run = db->ReadLatestRun();
  std::vector<SegmentRow> found;
  for (auto& row : CollectRows(*db, run)) {
    bool all = true;
    for (const auto& t : terms) all = all && Matches(row, t);
    if (all) found.push_back(std::move(row));
  }
  env.found_segments.clear();
  for (const auto& r : found) env.found_segments.emplace_back(r.demo, r.segment_id);
  env.found_next = 0;
  if (o.json_output) {
    json rows = json::array();
    for (const auto& r : found) rows.push_back(RowJson(r));
    *env.out << json{{"run", run ? json(run->id) : json(nullptr)}, {"segments", rows}}.dump(2) << "\n";
    return 0;
  }
  if (!found.empty()) {
    Table table(kRowHeader);
    for (const auto& r : found) table.AddRow(RowCells(r));
    table.Print(*env.out);
  }
  *env.out << found.size() << " segment" << (found.size() == 1 ? "" : "s")
           << (run ? " (decisions of run " + std::to_string(run->id) + ")" : " (no run yet)")
           << (found.empty() ? "" : "; `next` in the shell steps through them") << "\n";
  return 0;
}

// ---------------------------------------------------------------- agreement

struct AgreementOptions {
  std::string db;
  int64_t run = 0;
  bool json_output = false;
};

/// Whether the person and the method agree: "intended" with a task decision,
/// "unintended" with motion (moved out of the way) or none (nothing the goal
/// could contain). Unsure labels and undecided segments are not compared.
std::optional<bool> Agrees(const SegmentRow& r) {
  if (r.label == "unsure" || r.decision == "-") return std::nullopt;
  if (r.label == "intended") return r.decision == "task";
  return r.decision == "motion" || r.decision == "none";
}

int RunAgreement(const AgreementOptions& o, CommandEnv& env) {
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const RunRecord run = SelectRun(*db, o.run, "agreement");
  const std::vector<std::string> labels = {"intended", "unintended", "unsure"};
  const std::vector<std::string> decisions = {"task", "motion", "none", "-"};
  std::map<std::string, std::map<std::string, int>> confusion;
  std::vector<SegmentRow> disagreements;
  int labelled = 0, compared = 0, agreed = 0;
  for (const auto& r : CollectRows(*db, run)) {
    if (r.label == "-") continue;
    ++labelled;
    confusion[r.label][r.decision] += 1;
    const auto agrees = Agrees(r);
    if (!agrees) continue;
    ++compared;
    if (*agrees) ++agreed;
    else disagreements.push_back(r);
  }
  if (o.json_output) {
    json table = json::object();
    for (const auto& l : labels)
      for (const auto& d : decisions) table[l][d == "-" ? "undecided" : d] = confusion[l][d];
    json rows = json::array();
    for (const auto& r : disagreements) rows.push_back(RowJson(r));
    *env.out << json{{"run", run.id},
                     {"labelled", labelled},
                     {"compared", compared},
                     {"agreed", agreed},
                     {"agreement", compared ? json(static_cast<double>(agreed) / compared) : json(nullptr)},
                     {"confusion", table},
                     {"disagreements", rows}}
                    .dump(2)
             << "\n";
    return 0;
  }
  std::ostream& out = *env.out;
  out << "labels against the decisions of run " << run.id << " (" << run.method << ", seed " << run.seed << ")\n";
  if (labelled == 0) {
    out << "no segment is labelled yet (label DEMO SEG intended|unintended|unsure)\n";
    return 0;
  }
  Table table({"label \\ decision", "task", "motion", "none", "undecided"});
  for (const auto& l : labels) {
    std::vector<std::string> row = {l};
    for (const auto& d : decisions) row.push_back(std::to_string(confusion[l][d]));
    table.AddRow(row);
  }
  table.Print(out);
  out << "agreement: " << agreed << " of " << compared << " compared segments";
  if (compared) out << " (" << Fixed(100.0 * agreed / compared, 1) << "%)";
  out << "; intended agrees with task, unintended with motion or none; unsure and undecided are not compared\n";
  if (!disagreements.empty()) {
    out << "\ndisagreements:\n";
    std::vector<std::string> header = kRowHeader;
    header.push_back("note");
    Table list(header);
    for (const auto& r : disagreements) {
      auto cells = RowCells(r);
      cells.push_back(r.note);
      list.AddRow(cells);
    }
    list.Print(out);
  }
  return 0;
}

}  // namespace

void AddEditCommands(std::vector<CommandSpec>& table) {
  table.push_back({"label", "label a segment: intended, unintended or unsure (with --note)",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<LabelOptions>();
                     AddDbOption(sub, o->db, env);
                     sub.add_option("ARGS", o->positionals,
                                    "DEMO SEG JUDGEMENT: the demo, the segment and intended|unintended|unsure (in the shell DEMO and SEG "
                                    "may be left out)")
                         ->expected(1, 3);
                     sub.add_option("--note", o->note, "why");
                     sub.add_flag("--json", o->json_output, "print what was done as JSON");
                     return [o, &env] { return RunLabel(*o, env); };
                   }});
  table.push_back({"history", "the edit history (segment edits and labels), oldest first",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<HistoryOptions>();
                     AddDbOption(sub, o->db, env);
                     sub.add_option("DEMO", o->demo, "only this demo's edits");
                     sub.add_flag("--json", o->json_output, "print the edits with their before/after states");
                     return [o, &env] { return RunHistory(*o, env); };
                   }});
  table.push_back({"undo", "undo the newest edit that is not undone",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<UndoOptions>();
                     AddDbOption(sub, o->db, env);
                     sub.add_flag("--json", o->json_output, "print what was done as JSON");
                     return [o, &env] { return RunUndoRedo(*o, env, true); };
                   }});
  table.push_back({"redo", "redo the oldest undone edit",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<UndoOptions>();
                     AddDbOption(sub, o->db, env);
                     sub.add_flag("--json", o->json_output, "print what was done as JSON");
                     return [o, &env] { return RunUndoRedo(*o, env, false); };
                   }});
  table.push_back({"find",
                   "list segments matching KEY=VALUE terms (e.g. decision=motion margin<0.1 object=cracker_box; "
                   "uncertain=1: decisions the measured tracking noise could flip)",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<FindOptions>();
                     AddDbOption(sub, o->db, env);
                     sub.add_option("FILTER", o->terms,
                                    "terms KEY OP VALUE, all must hold; OP: = != < > <= >= ~ (substring); keys: " +
                                        KeyList());
                     sub.add_option("--run", o->run, "the run whose decisions to use (default: the newest complete run)");
                     sub.add_flag("--json", o->json_output, "print as JSON");
                     return [o, &env] { return RunFind(*o, env); };
                   }});
  table.push_back({"agreement", "how the method's decisions agree with the labels: confusion table and disagreements",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<AgreementOptions>();
                     AddDbOption(sub, o->db, env);
                     sub.add_option("--run", o->run, "the run (default: the newest complete run)");
                     sub.add_flag("--json", o->json_output, "print as JSON");
                     return [o, &env] { return RunAgreement(*o, env); };
                   }});
}

}  // namespace motive
