// Annotation commands: the segment edit verbs (subcommands of `segment`),
// label, history, undo, redo, find and agreement. The demo and segment they
// work on are positionals the shell fills in from its context (the table's
// dispatcher, app/cli.cc); the `find` language is app/find_query.h, the
// agreement counts reasoning/agreement.h.
#include "app/cli.h"
#include "app/editing.h"
#include "app/find_query.h"
#include "app/pipeline.h"
#include "app/table.h"
#include "reasoning/agreement.h"
#include "reasoning/text_format.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <ostream>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

std::string EditFixed(double value, int digits = 3) { return FormatFixed(value, digits); }

json EditNumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

int ParseIndex(const std::string& text, const std::string& command) {
  size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 0 || text.empty())
    throw UsageError(command + ": a segment index is a whole number ≥ 0, not \"" + text + "\"");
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
    throw UsageError(command + ": " + option + " takes a number of frames such as +5 or -3, not \"" + text + "\"");
  return value;
}

struct Target {
  std::string demo;
  int segment = -1;
};

/// DEMO SEG (or DEMO); in the shell the dispatcher has filled in what the
/// context supplies (CommandSpec::args, from_context).
Target ResolveTarget(const std::vector<std::string>& positionals, const std::string& command, bool needs_segment) {
  const std::string usage = command + (needs_segment ? " DEMO SEG" : " DEMO");
  const size_t wanted = needs_segment ? 2 : 1;
  if (positionals.size() > wanted) throw UsageError(command + ": too many arguments (" + usage + ")");
  // Fewer only where no dispatcher ran (WithContextDefaults names what is missing).
  if (positionals.size() < wanted) throw UsageError(command + ": too few arguments (" + usage + ")");
  return {positionals[0], needs_segment ? ParseIndex(positionals[1], command) : -1};
}

/// The positionals of a command that works on one segment (or one demo),
/// filled in from the shell's context when left out.
std::vector<ArgSpec> TargetArgs(bool needs_segment) {
  std::vector<ArgSpec> args = {{"DEMO", ArgKind::kDemo, true}};
  if (needs_segment) args.push_back({"SEG", ArgKind::kSegment, true});
  return args;
}

/// Prints what an edit did and names the segment it leaves in focus (the
/// dispatcher points the shell's context at it).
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
  env.edit_focus = std::make_pair(outcome.demo, focus);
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

/// One edit verb of `segment`: its options, and the edit it makes on the
/// target (`command` names the verb in messages).
struct EditVerb {
  std::string name;
  std::string summary;
  bool needs_segment = true;  ///< DEMO SEG; else DEMO
  std::function<void(CLI::App&, EditArgs&)> options;
  std::function<EditOutcome(const EditArgs&, Database&, const Target&, const std::string& command)> edit;
  /// Refuses (UsageError) options the edit cannot run with, before the project is opened.
  std::function<void(const EditArgs&, const std::string& command)> check = [](const EditArgs&, const std::string&) {};
};

const std::vector<EditVerb>& EditVerbs() {
  static const std::vector<EditVerb> verbs = {
      {"set", "set a segment's first and/or last frame (inclusive)", true,
       [](CLI::App& v, EditArgs& a) {
         a.start_option = v.add_option("--start", a.start, "the first frame");
         a.end_option = v.add_option("--end", a.end, "the last frame");
       },
       [](const EditArgs& a, Database& db, const Target& t, const std::string&) {
         return SetSegmentFrames(db, t.demo, t.segment,
                                 a.start_option->count() ? std::optional<int>(a.start) : std::nullopt,
                                 a.end_option->count() ? std::optional<int>(a.end) : std::nullopt);
       },
       [](const EditArgs& a, const std::string& command) {
         if (!a.start_option->count() && !a.end_option->count())
           throw UsageError(command + ": give --start and/or --end");
       }},
      {"nudge", "move a segment's boundaries by some frames (--end +5, --start -3)", true,
       [](CLI::App& v, EditArgs& a) {
         v.add_option("--start", a.start_delta, "frames to move the first frame by (+N later, -N earlier)");
         v.add_option("--end", a.end_delta, "frames to move the last frame by (+N later, -N earlier)");
       },
       [](const EditArgs& a, Database& db, const Target& t, const std::string& command) {
         const int start = a.start_delta.empty() ? 0 : ParseDelta(a.start_delta, "--start", command);
         const int end = a.end_delta.empty() ? 0 : ParseDelta(a.end_delta, "--end", command);
         return NudgeSegment(db, t.demo, t.segment, start, end);
       },
       [](const EditArgs& a, const std::string& command) {
         const int start = a.start_delta.empty() ? 0 : ParseDelta(a.start_delta, "--start", command);
         const int end = a.end_delta.empty() ? 0 : ParseDelta(a.end_delta, "--end", command);
         if (start == 0 && end == 0) throw UsageError(command + ": give --start ±N and/or --end ±N");
       }},
      {"split", "split a segment in two: [start, F-1] and [F, end]", true,
       [](CLI::App& v, EditArgs& a) { v.add_option("--at", a.at, "the first frame of the second part")->required(); },
       [](const EditArgs& a, Database& db, const Target& t, const std::string&) {
         return SplitSegment(db, t.demo, t.segment, a.at);
       }},
      {"merge", "merge a segment with the next segment of the same object", true, [](CLI::App&, EditArgs&) {},
       [](const EditArgs&, Database& db, const Target& t, const std::string&) {
         return MergeSegment(db, t.demo, t.segment);
       }},
      {"delete", "delete a segment (its decisions and label go with it; undo brings them back)", true,
       [](CLI::App&, EditArgs&) {},
       [](const EditArgs&, Database& db, const Target& t, const std::string&) {
         return DeleteSegmentEdit(db, t.demo, t.segment);
       }},
      {"add", "add a segment of an object over frames [start, end]", false,
       [](CLI::App& v, EditArgs& a) {
         v.add_option("--object", a.object, "the object that moves")->required();
         a.start_option = v.add_option("--start", a.start, "the first frame")->required();
         a.end_option = v.add_option("--end", a.end, "the last frame")->required();
       },
       [](const EditArgs& a, Database& db, const Target& t, const std::string&) {
         return AddSegment(db, t.demo, a.object, a.start, a.end);
       }},
  };
  return verbs;
}

}  // namespace

std::shared_ptr<std::function<int()>> AddSegmentEditSubcommands(CLI::App& segment, std::shared_ptr<std::string> db,
                                                                 CommandEnv& env) {
  auto chosen = std::make_shared<std::function<int()>>();
  for (const EditVerb& spec : EditVerbs()) {
    CLI::App* verb = segment.add_subcommand(spec.name, spec.summary);
    verb->fallthrough();  // --db before the verb is segment's
    AddDbOption(*verb, *db, env);  // and after it the verb's own (both are the same file name)
    auto args = std::make_shared<EditArgs>();
    verb->add_option("TARGET", args->targets,
                     spec.needs_segment ? "DEMO SEG: the demo and the segment index (in the shell: the current ones)"
                                        : "the demo (in the shell: the current one)")
        ->expected(0, spec.needs_segment ? 2 : 1);
    spec.options(*verb, *args);
    verb->add_flag("--json", args->json_output, "print what was done as JSON");
    verb->callback([chosen, args, db, &env, &spec] {
      *chosen = [args, db, &env, &spec] {
        const std::string command = "segment " + spec.name;
        const Target target = ResolveTarget(args->targets, command, spec.needs_segment);
        spec.check(*args, command);
        auto database = Database::Open(*db, Database::Mode::kReadWrite);
        return ReportEdit(spec.edit(*args, *database, target, command), *database, env, args->json_output);
      };
    });
  }
  return chosen;
}

namespace {

// -------------------------------------------------------------------- label

struct LabelOptions {
  std::string db, note;
  std::vector<std::string> positionals;
  bool json_output = false;
};

int RunLabel(const LabelOptions& o, CommandEnv& env) {
  if (o.positionals.empty())
    throw UsageError("label: give the judgement: label DEMO SEG intended|unintended|unsure");
  const std::string judgement = o.positionals.back();
  const std::vector<std::string>& judgements = AgreementJudgements();
  if (std::find(judgements.begin(), judgements.end(), judgement) == judgements.end())
    throw UsageError("label: the judgement is intended, unintended or unsure, not \"" + judgement + "\"");
  std::vector<std::string> targets(o.positionals.begin(), o.positionals.end() - 1);
  const Target t = ResolveTarget(targets, "label", true);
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

/// The runs rows read their decisions from, by id, and the demos each is used for.
struct RowRuns {
  std::map<int64_t, RunRecord> runs;
  std::map<int64_t, std::vector<std::string>> demos;
  std::vector<std::string> without_run;  ///< demos no run has decisions for
};

/// Every segment of the project with its decision and its label: for each demo, the decision of run `run_id`
/// (> 0), else of the newest complete run with decisions for the demo (none where no run has any).
std::vector<SegmentRow> CollectRows(Database& db, const CommandEnv& env, int64_t run_id, const std::string& command,
                                    RowRuns& used) {
  std::vector<SegmentRow> rows;
  if (run_id > 0) ReadNamedRun(db, env, run_id, command);  // a run that is not there is an error, domain or not
  if (!db.HasDomain()) return rows;
  const Domain domain = db.ReadDomain();
  for (const auto& demo : db.ReadAllDemos()) {
    const auto segments = db.ReadSegments(demo.id);
    const auto run = FindDemoRun(db, env, run_id, demo, RunCoverage::kDecisions, command);
    std::map<int64_t, StoredDecision> decisions;
    if (run) {
      for (auto& d : db.ReadDecisions(run->id, demo.id)) decisions[d.segment_id] = std::move(d);
      used.runs[run->id] = *run;
      used.demos[run->id].push_back(demo.info.id);
    } else {
      used.without_run.push_back(demo.info.id);
    }
    std::map<int64_t, LabelRecord> labels;
    for (auto& l : db.ReadLabels(demo.id)) labels[l.segment_id] = l;
    for (size_t i = 0; i < segments.size(); ++i) {
      const Segment& s = segments[i];
      SegmentRow row;
      row.demo = demo.info.id;
      row.index = static_cast<int>(i);
      row.segment_id = s.id;
      row.object = domain.ObjectName(s.obj_id);
      row.start = s.start_frame;
      row.end = s.end_frame;
      row.origin = s.origin == SegmentOrigin::kEdited ? "edited" : "automatic";
      row.run = run ? run->id : 0;
      const auto d = decisions.find(s.id);
      if (d != decisions.end()) {
        row.decision = d->second.decision.decision;
        row.margin = d->second.decision.margin;
        row.stale = d->second.stale || d->second.segment_revision != s.revision;
        row.task_predicates = d->second.decision.task_predicates;
        row.uncertain = d->second.decision.uncertain ? 1.0 : 0.0;
        row.unreliable = d->second.decision.unreliable ? 1.0 : 0.0;
        if (const auto& r = d->second.decision.recognition; r && r->recognized_fraction)
          row.recognized_fraction = *r->recognized_fraction;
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

/// Which runs the decisions come from: "run 1", or "run 1 (000001, 000003) and run 2 (000002)"; `with_config`
/// adds each run's configuration: "run 2 (ours, seed 5, beta=5: 000002)".
std::string RowRunsText(const RowRuns& used, bool with_config) {
  if (used.runs.empty()) return "no run yet";
  std::string text;
  for (const auto& [id, run] : used.runs) {
    if (!text.empty()) text += " and ";
    text += "run " + std::to_string(id);
    const std::string config = with_config ? RunConfigText(run) : "";
    if (used.runs.size() > 1 || !used.without_run.empty())
      text += " (" + (config.empty() ? "" : config + ": ") + CompactDemoList(used.demos.at(id)) + ")";
    else if (!config.empty())
      text += " (" + config + ")";
  }
  if (!used.without_run.empty()) text += "; none for " + CompactDemoList(used.without_run);
  return text;
}

/// The runs that decided `rows`: those of `all` that rows use, with the demos of the rows.
RowRuns RunsOfRows(const RowRuns& all, const std::vector<SegmentRow>& rows) {
  RowRuns used;
  std::set<std::pair<int64_t, std::string>> seen;
  for (const auto& r : rows) {
    if (!seen.insert({r.run, r.demo}).second) continue;
    if (r.run == 0) {
      used.without_run.push_back(r.demo);
    } else {
      used.runs[r.run] = all.runs.at(r.run);
      used.demos[r.run].push_back(r.demo);
    }
  }
  return used;
}

json RowJson(const SegmentRow& r) {
  return {{"demo", r.demo},         {"segment", r.index},        {"segment_id", r.segment_id},
          {"run", r.run > 0 ? json(r.run) : json(nullptr)},
          {"object", r.object},     {"start_frame", r.start},    {"end_frame", r.end},
          {"origin", r.origin},     {"decision", r.decision == "-" ? json(nullptr) : json(r.decision)},
          {"margin", EditNumberOrNull(r.margin)},
          {"stale", r.stale},       {"task_predicates", r.task_predicates},
          {"uncertain", std::isnan(r.uncertain) ? json(nullptr) : json(r.uncertain != 0.0)},
          {"unreliable", std::isnan(r.unreliable) ? json(nullptr) : json(r.unreliable != 0.0)},
          {"recognized_fraction", EditNumberOrNull(r.recognized_fraction)},
          {"label", r.label == "-" ? json(nullptr) : json(r.label)}, {"note", r.note}};
}

std::vector<std::string> RowCells(const SegmentRow& r) {
  return {r.demo,     std::to_string(r.index), r.object, std::to_string(r.start) + "–" + std::to_string(r.end),
          r.decision, EditFixed(r.margin),         r.label,
          std::string(r.stale ? "stale" : "") + (r.stale && r.uncertain == 1.0 ? ", " : "") +
              (r.uncertain == 1.0 ? "uncertain" : "") +
              ((r.stale || r.uncertain == 1.0) && r.unreliable == 1.0 ? ", " : "") +
              (r.unreliable == 1.0 ? "unreliable" : "")};
}

// The last column flags what a person should know before trusting the row (stale, uncertain).
const std::vector<std::string> kRowHeader = {"demo", "#", "object", "frames", "decision", "margin", "label", "flags"};

struct FindOptions {
  std::string db;
  std::vector<std::string> terms;
  int64_t run = 0;
  bool json_output = false;
};

int RunFind(const FindOptions& o, CommandEnv& env) {
  std::vector<FindTerm> terms;
  for (const auto& t : o.terms) terms.push_back(ParseFindTerm(t));
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  RowRuns all;
  std::vector<SegmentRow> found;
  for (auto& row : CollectRows(*db, env, o.run, "find", all))
    if (MatchesAll(row, terms)) found.push_back(std::move(row));
  env.found_segments.clear();
  for (const auto& r : found) env.found_segments.emplace_back(r.demo, r.segment_id);
  env.found_next = 0;
  const RowRuns used = RunsOfRows(all, found);
  if (o.json_output) {
    json rows = json::array();
    for (const auto& r : found) rows.push_back(RowJson(r));
    // `run`: --run's, else the newest the rows read; `runs`: every run they read.
    json run = nullptr, runs = json::array();
    if (o.run > 0) run = o.run;
    for (const auto& [id, r] : used.runs) {
      runs.push_back(id);
      if (o.run <= 0) run = id;
    }
    *env.out << json{{"run", run}, {"runs", runs}, {"segments", rows}}.dump(2) << "\n";
    return 0;
  }
  if (!found.empty()) {
    Table table(kRowHeader);
    for (const auto& r : found) table.AddRow(RowCells(r));
    table.Print(*env.out);
  }
  const RowRuns& shown = found.empty() ? all : used;
  *env.out << found.size() << " segment" << (found.size() == 1 ? "" : "s") << " ("
           << (shown.runs.empty() ? "no run yet" : "decisions of " + RowRunsText(shown, false)) << ")";
  *env.out << (found.empty() ? "" : "; `next` in the shell steps through them") << "\n";
  return 0;
}

// ---------------------------------------------------------------- agreement

struct AgreementOptions {
  std::string db;
  int64_t run = 0;
  bool json_output = false;
};

int RunAgreement(const AgreementOptions& o, CommandEnv& env) {
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const std::vector<std::string>& labels = AgreementJudgements();
  const std::vector<std::string>& decisions = AgreementDecisions();
  AgreementTally tally;
  std::vector<SegmentRow> disagreements;
  RowRuns used;
  const std::vector<SegmentRow> rows = CollectRows(*db, env, o.run, "agreement", used);
  if (used.runs.empty() && o.run <= 0)
    throw CommandError("agreement: no complete run has decisions in " + db->path() + " yet (" +
                       ReasonHintForUncovered(*db, env, "", RunCoverage::kDecisions) + ")");
  if (used.runs.empty()) {  // --run, and no demo
    used.runs[o.run] = ReadNamedRun(*db, env, o.run, "agreement");
    used.demos[o.run] = {};
  }
  for (const auto& r : rows)
    if (const auto agrees = tally.Add(r.label, r.decision); agrees && !*agrees) disagreements.push_back(r);
  // --run's, else the newest run the rows read.
  const RunRecord& run = o.run > 0 ? used.runs.at(o.run) : used.runs.rbegin()->second;
  const int labelled = tally.labelled, compared = tally.compared, agreed = tally.agreed;
  if (o.json_output) {
    json table = json::object();
    for (const auto& l : labels)
      for (const auto& d : decisions) table[l][d == "-" ? "undecided" : d] = tally.Count(l, d);
    json rows = json::array();
    for (const auto& r : disagreements) rows.push_back(RowJson(r));
    json runs = json::array();
    for (const auto& [id, r] : used.runs) runs.push_back(id);
    PrintJson(env, json{{"run", run.id},
                        {"runs", runs},
                        {"labelled", labelled},
                        {"compared", compared},
                        {"agreed", agreed},
                        {"agreement", tally.Rate() ? json(*tally.Rate()) : json(nullptr)},
                        {"confusion", table},
                        {"disagreements", rows}});
    return 0;
  }
  std::ostream& out = *env.out;
  out << "labels against the decisions of " << RowRunsText(used, true) << "\n";
  if (labelled == 0) {
    out << "no segment is labelled yet (label DEMO SEG intended|unintended|unsure)\n";
    return 0;
  }
  Table table({"label \\ decision", "task", "motion", "none", "undecided"});
  for (const auto& l : labels) {
    std::vector<std::string> row = {l};
    for (const auto& d : decisions) row.push_back(std::to_string(tally.Count(l, d)));
    table.AddRow(row);
  }
  table.Print(out);
  out << "agreement: " << agreed << " of " << compared << " compared segments";
  if (compared) out << " (" << EditFixed(100.0 * agreed / compared, 1) << "%)";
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
  // The edit verbs are subcommands of `segment` (app/cmd_reason.cc); their positionals are declared here.
  for (auto& spec : table)
    if (spec.name == "segment")
      for (const EditVerb& verb : EditVerbs()) spec.verb_args[verb.name] = TargetArgs(verb.needs_segment);
  const auto json_flag = [](CLI::App& sub, bool& json_output, const std::string& what) {
    sub.add_flag("--json", json_output, what);
  };
  const auto run_option = [](CLI::App& sub, int64_t& run, const std::string& what) {
    sub.add_option("--run", run, what);
  };
  std::vector<ArgSpec> label_args = TargetArgs(true);
  label_args.push_back({"JUDGEMENT", ArgKind::kJudgement});
  table.push_back(DbCommand<LabelOptions>(
      "label", "label a segment: intended, unintended or unsure (with --note)", label_args,
      [json_flag](CLI::App& sub, LabelOptions& o) {
        sub.add_option("ARGS", o.positionals,
                       "DEMO SEG JUDGEMENT: the demo, the segment and intended|unintended|unsure (in the shell "
                       "DEMO and SEG may be left out)")
            ->expected(1, 3);
        sub.add_option("--note", o.note, "why, kept with the label (history and agreement show it)");
        json_flag(sub, o.json_output, "print what was done as JSON");
      },
      RunLabel));
  table.push_back(DbCommand<HistoryOptions>(
      "history", "the edit history (segment edits, labels and pose corrections), oldest first", {{"DEMO", ArgKind::kDemo}},
      [json_flag](CLI::App& sub, HistoryOptions& o) {
        sub.add_option("DEMO", o.demo, "only this demo's edits");
        json_flag(sub, o.json_output, "print the edits with their before/after states");
      },
      RunHistory));
  for (const bool undo : {true, false})
    table.push_back(DbCommand<UndoOptions>(
        undo ? "undo" : "redo", undo ? "undo the newest edit that is not undone" : "redo the oldest undone edit", {},
        [json_flag](CLI::App& sub, UndoOptions& o) { json_flag(sub, o.json_output, "print what was done as JSON"); },
        [undo](const UndoOptions& o, CommandEnv& env) { return RunUndoRedo(o, env, undo); }));
  table.push_back(DbCommand<FindOptions>(
      "find",
      "list segments matching KEY=VALUE terms (e.g. decision=motion margin<0.1 object=cracker_box; "
      "uncertain=1: decisions the measured tracking noise could flip; unreliable=1: decisions resting on a failed "
      "planner query; recognized_fraction>0.8: decisions the motion gave away late)",
      {{"FILTER", ArgKind::kFindTerm, false, {}, true}},
      [json_flag, run_option](CLI::App& sub, FindOptions& o) {
        sub.add_option("FILTER", o.terms,
                       "terms KEY OP VALUE, all must hold; OP: = != < > <= >= ~ (substring); keys: " + FindKeyList());
        run_option(sub, o.run,
                   "the run whose decisions to use (default: for each demo, the newest complete run with decisions "
                   "for it)");
        json_flag(sub, o.json_output, "print as JSON");
      },
      RunFind));
  table.push_back(DbCommand<AgreementOptions>(
      "agreement", "how the method's decisions agree with the labels: confusion table and disagreements", {},
      [json_flag, run_option](CLI::App& sub, AgreementOptions& o) {
        run_option(sub, o.run, "the run (default: for each demo, the newest complete run with decisions for it)");
        json_flag(sub, o.json_output, "print as JSON");
      },
      RunAgreement));
}

}  // namespace motive
