// The method's commands: segment, reason, explain, goal.
#include "app/cli.h"
#include "app/table.h"
#include "app/overlay_commands.h"
#include "app/pipeline.h"
#include "exporters/decisions_export.h"
#include "reasoning/atoms.h"
#include "reasoning/parallel.h"
#include "reasoning/text_format.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

std::string ReasonFixed(double value, int digits = 3) { return FormatFixed(value, digits, {"n/a", "∞", "−∞"}); }

std::string List(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out.empty() ? "none" : out;
}

// ------------------------------------------------------------------ segment

struct SegmentOptions {
  std::string db, demo;
  bool all = false;
  std::vector<std::string> set;
  bool json_output = false;
};

int RunSegment(const SegmentOptions& options, CommandEnv& env) {
  auto db = Database::Open(options.db, Database::Mode::kReadWrite);
  std::string demo = options.demo.empty() && !options.all ? env.current_demo : options.demo;
  const auto demos = SelectDemos(*db, demo, options.all, "segment");
  MethodConfig config = MethodConfig::Defaults("ours");
  config.Apply(options.set);
  const Domain domain = db->ReadDomain();
  Transaction tx(*db);
  const int written = SegmentDemos(*db, domain, demos, config.Segmentation(), false);
  json per_demo = json::array();
  for (const auto& d : demos) {
    const auto segments = db->ReadSegments(d.id);
    int edited = 0;
    for (const auto& s : segments) edited += s.origin == SegmentOrigin::kEdited ? 1 : 0;
    per_demo.push_back({{"demo", d.info.id}, {"segments", segments.size()}, {"edited", edited}});
  }
  tx.Commit();
  if (options.json_output) {
    *env.out << json{{"segments_written", written}, {"demos", per_demo}}.dump(2) << "\n";
  } else {
    *env.out << "segmented " << demos.size() << " demo" << (demos.size() == 1 ? "" : "s") << ": " << written
             << " automatic segments written (edited segments kept)\n";
    if (demos.size() == 1)
      *env.out << "demo " << demos[0].info.id << ": " << per_demo[0]["segments"].get<int>() << " segments, "
               << per_demo[0]["edited"].get<int>() << " edited\n";
  }
  return 0;
}

// ------------------------------------------------------------------- reason

struct ReasonOptions {
  std::string db, demo, method = "ours";
  bool all = false;
  uint64_t seed = 1;
  std::vector<std::string> set;
  std::vector<std::string> train_tasks;
  int jobs = 0;
  std::string shard;  ///< "K/N", or empty
  bool json_output = false;
};

int RunReason(const ReasonOptions& options, CommandEnv& env) {
  std::optional<Shard> shard;
  if (!options.shard.empty()) {
    shard = ParseShard(options.shard, "reason");
    if (!options.all)
      throw UsageError("reason: --shard " + options.shard + " takes --all (it reasons a share of every demo)");
  }
  auto db = Database::Open(options.db, Database::Mode::kReadWrite);
  std::string demo = options.demo.empty() && !options.all ? env.current_demo : options.demo;
  std::vector<DemoRecord> demos = SelectDemos(*db, demo, options.all, "reason");
  const size_t all_demos = demos.size();
  if (shard) {
    demos = ShardDemos(std::move(demos), *shard);
    if (demos.empty()) {
      *env.err << "reason: shard " << shard->Text() << " has no demos (the project has "
               << Counted(static_cast<long long>(all_demos), "demo") << "); nothing to do\n";
      if (options.json_output)
        *env.out << json{{"run", nullptr}, {"demos", 0}, {"shard", shard->Text()}}.dump(2) << "\n";
      return 0;
    }
  }
  MethodConfig config = MethodConfig::Defaults(options.method);
  config.seed = options.seed;
  config.train_tasks = options.train_tasks;
  config.Apply(options.set);
  const int jobs = JobsOrAllCores(options.jobs);
  const ReasonReport report = RunMethod(*db, demos, config, jobs, env.progress && !options.json_output);
  if (!report.note.empty()) *env.err << report.note << "\n";
  if (report.attempts > 1)
    *env.err << "reason: other commands changed what it had read meanwhile; that was read and computed again ("
             << report.attempts << " attempts)\n";
  if (report.failed_queries > 0) {
    const auto plural = [](int n, const char* one, const char* many) {
      return std::to_string(n) + " " + (n == 1 ? one : many);
    };
    const int iterations = config.Reasoning().planner.iterations;
    const int suggested = std::max(PlannerOptions().iterations, 2 * iterations);
    *env.err << "reason: warning: " << plural(report.failed_queries, "planner query", "planner queries")
             << " failed (the planner did not reach the goal region) in "
             << plural(report.failed_segments, "segment", "segments") << " of "
             << plural(report.failed_demos, "demo", "demos")
             << "; their decisions are marked unreliable (motive find unreliable=1): raise planner_iterations (now "
             << iterations << "), e.g. --set planner_iterations=" << suggested << ", and reason again\n";
  }
  if (options.json_output) {
    *env.out << json{{"run", report.run_id},
                     {"reused_run", report.reused_run},
                     {"demos", report.demos},
                     {"demos_recomputed", report.demos_recomputed},
                     {"segments_recomputed", report.segments_recomputed},
                     {"segments_kept", report.segments_kept},
                     {"segments_written", report.segments_written_by_segmentation},
                     {"planner_queries", report.planner_queries},
                     {"planner_queries_failed", report.failed_queries},
                     {"unreliable_segments", report.failed_segments},
                     {"unreliable_demos", report.failed_demos},
                     {"method", config.method},
                     {"training_demos", report.training_demos},
                     {"note", report.note},
                     {"attempts", report.attempts},
                     {"shard", shard ? json(shard->Text()) : json(nullptr)}}
                    .dump(2)
             << "\n";
  } else {
    *env.out << "run " << report.run_id << " (" << config.method << ", seed " << config.seed << "): "
             << Counted(report.demos, "demo")
             << (shard ? " (shard " + shard->Text() + " of " + Counted(static_cast<long long>(all_demos), "demo") + ")"
                       : "")
             << ", " << Counted(report.segments_recomputed, "segment decision")
             << " computed, " << report.segments_kept << " kept, " << Counted(report.planner_queries, "planner query", "planner queries");
    if (report.segments_written_by_segmentation > 0)
      *env.out << "; " << report.segments_written_by_segmentation << " segments found by segmentation";
    *env.out << "\n";
  }
  return 0;
}

// ------------------------------------------------------------------ explain

struct ExplainOptions {
  std::string db, demo;
  int segment = -1;
  int64_t run = 0;
  bool json_output = false;
  std::string png;
  bool force = false;
};

// A cost: "0.130 m", or "none" (no path, or not planned).
// When the motion gave the decision away (Eq. 2 on every prefix): the frame
// and fraction from which the decided hypothesis stayed the most probable,
// and its posterior at each quarter of the segment.
std::string RecognitionInWords(const SegmentDecision& d) {
  const Recognition& r = *d.recognition;
  const bool task = d.decision == "task";
  const HypothesisKind kind = task ? HypothesisKind::kTask : HypothesisKind::kMotion;
  std::string name = task ? "task hypothesis" : "motion hypothesis";
  if (task) {
    // The task predicate that leads at the end.
    const RecognitionCurve* best = nullptr;
    for (const RecognitionCurve& c : r.curves)
      if (c.kind == HypothesisKind::kTask && (!best || c.posterior.back() > best->posterior.back())) best = &c;
    if (best) name += " (" + best->atom + ")";
  }
  std::ostringstream out;
  out << "Recognition: the " << name;
  if (r.recognized_frame) {
    out << " became and stayed the most probable at frame " << *r.recognized_frame << ", "
        << static_cast<int>(std::lround(100.0 * r.recognized_fraction.value_or(0.0))) << " % into the segment";
  } else {
    out << " was not the most probable at the segment's end";
  }
  const std::vector<double> posterior = r.KindPosterior(kind);
  out << "; P(" << (task ? "task" : "motion") << " | ξ_{s→t}) =";
  for (int quarter = 0; quarter <= 4; ++quarter) {
    const int frame = r.start_frame + static_cast<int>(std::lround(quarter * (r.end_frame - r.start_frame) / 4.0));
    out << (quarter == 0 ? " " : ", ") << ReasonFixed(posterior[r.FrameIndexAtOrBefore(frame)], 2) << " at "
        << 25 * quarter << " %";
  }
  out << " (Eq. 2 on " << r.frames.size() << " prefixes; C*(ξ(t)→g) from the " << r.cost_source << ").";
  return out.str();
}

std::string Metres(double value) { return std::isfinite(value) ? ReasonFixed(value) + " m" : "none"; }

// The exact planar optimum beside a planned hypothesis's C*(s→g), and how far
// the planner's estimate is from it.
std::string ExactBeside(const Hypothesis& h) {
  if (!WasPlanned(h)) return "";
  const double exact = h.exact_cost_from_start, planned = h.cost_from_start;
  if (!std::isfinite(exact)) return " (exact planar optimum: none, the query is not planar or has no exact planar path)";
  std::string text = " (exact planar optimum " + ReasonFixed(exact) + " m";
  if (std::isfinite(planned)) {
    if (exact > 0.0) {
      const double percent = 100.0 * (planned - exact) / exact;  // below only by corner cutting (planning.h)
      text += ", planner " + std::string(percent <= -0.05 ? "−" : "+") + ReasonFixed(std::abs(percent), 1) + " %";
    } else {
      text += ", planner +" + ReasonFixed(planned) + " m";
    }
  }
  return text + ")";
}

/// `stale_hint`: empty for a current decision, else how to recompute it (ReasonHintForRun).
void ExplainInWords(std::ostream& out, const DemoRecord& demo, const std::vector<Segment>& segments,
                    const SegmentDecision& d, const Domain& domain, const RunRecord& run,
                    const std::string& stale_hint) {
  const Segment& s = segments.at(static_cast<size_t>(d.segment_index));
  const std::string object = domain.ObjectName(s.obj_id);
  const double fps = demo.info.fps > 0 ? demo.info.fps : 30.0;
  out << "Demo " << demo.info.id << ", segment " << d.segment_index << ": " << object << " moved over frames "
      << s.start_frame << "–" << s.end_frame << " (" << ReasonFixed((s.end_frame - s.start_frame + 1) / fps, 1) << " s, "
      << (s.origin == SegmentOrigin::kEdited ? "edited by hand" : "found automatically") << ").\n";
  out << "Task predicates achieved: " << List(d.task_predicates) << ".\n";
  if (d.blocked.empty()) {
    out << "At its start the " << object << " blocked no later motion.\n";
  } else {
    for (int j : d.blocked) {
      const Segment& later = segments.at(static_cast<size_t>(j));
      const bool cleared = std::find(d.unblocks.begin(), d.unblocks.end(), j) != d.unblocks.end();
      out << "At its start it stood in the way of segment " << j << " (" << domain.ObjectName(later.obj_id)
          << ", frames " << later.start_frame << "–" << later.end_frame << "): the convex hull of that motion "
          << "intersects it; at its end it " << (cleared ? "no longer does" : "still does") << ".\n";
    }
  }
  out << "Observed path length C(ξ) = "
      << (std::isfinite(d.observed_cost) ? ReasonFixed(d.observed_cost) + " m" : std::string("not known (no observed path)"))
      << ".\n";
  double best = -std::numeric_limits<double>::infinity();
  std::vector<double> scores;
  for (const auto& h : d.hypotheses) scores.push_back(h.log_likelihood + h.log_prior);
  for (double v : scores) best = std::max(best, v);
  double normalizer = 0;
  for (double v : scores) normalizer += std::isfinite(v) ? std::exp(v - best) : 0.0;
  for (size_t i = 0; i < d.hypotheses.size(); ++i) {
    const auto& h = d.hypotheses[i];
    out << "Hypothesis " << (h.kind == HypothesisKind::kTask ? "task " + h.atom : std::string("motion (clear the way)"))
        << ": C*(s→g) = " << Metres(h.cost_from_start) << ExactBeside(h) << ", C*(q→g) = "
        << Metres(h.cost_from_end) << ", log P(ξ|g) = β·(C*(s→g) − C(ξ) − C*(q→g)) = " << ReasonFixed(h.log_likelihood)
        << ", log P(g) = " << ReasonFixed(h.log_prior);
    // A posterior from a failed query's estimate would read as certainty.
    if (std::isfinite(scores[i]) && normalizer > 0 && !d.unreliable)
      out << ", posterior " << ReasonFixed(std::exp(scores[i] - best) / normalizer);
    out << " [" << h.planner_status << "]";
    if (h.failed_queries > 0)
      out << " — the planner did not solve " << (h.failed_queries == 1 ? "one of its queries" : "its two queries")
          << ": these costs are estimates, not C*";
    out << ".\n";
  }
  out << "Decision: " << d.decision;
  if (d.decision == "motion")
    out << " — the " << object << " was moved out of the way; "
        << (d.task_predicates.empty() ? "it achieved no task predicate" : List(d.task_predicates) + " is not part of the goal");
  else if (d.decision == "task")
    out << " — intended: " << List(d.intended);
  else
    out << " — the segment achieved nothing the goal could contain";
  if (d.unreliable)
    out << " (no margin: it rests on a failed planner query).\n";
  else
    out << " (margin " << ReasonFixed(d.margin) << ").\n";
  if (!d.reason.empty()) out << "Why: " << d.reason << "\n";
  if (d.recognition) out << RecognitionInWords(d) << "\n";
  if (d.unreliable)
    out << "Unreliable: the decision rests on a planner query that failed, not on evidence; raise "
           "planner_iterations (--set planner_iterations=N) and reason again.\n";
  // The measured tracking noise: could it flip the decision?
  if (!d.uncertainty.empty())
    out << (d.uncertain ? "Uncertain: " : "Certain: ") << d.uncertainty << "\n";
  else
    out << "Uncertainty: not estimated for this decision" << (d.uncertain ? " (marked uncertain)" : "") << ".\n";
  out << "Run " << run.id << " (" << RunConfigText(run) << ")"
      << (stale_hint.empty() ? "" : "; STALE: the segments changed since (" + stale_hint + ")") << ".\n";
}

int RunExplain(ExplainOptions options, CommandEnv& env) {
  if (options.demo.empty()) options.demo = env.current_demo;
  if (options.segment < 0) options.segment = env.current_segment;
  if (options.demo.empty() || options.segment < 0)
    throw UsageError("explain: name a demo and a segment (explain DEMO SEGMENT)");
  auto db = Database::Open(options.db, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo(options.demo);
  if (!demo) throw CommandError("explain: no demo \"" + options.demo + "\" in " + options.db);
  const auto segments = db->ReadSegments(demo->id);
  if (segments.empty()) {
    // Reasoning segments a demo that has none; one a run covers has been reasoned without segments (segmentation
    // found none, or they were deleted since).
    if (const auto run = db->ReadLatestRunCovering(demo->id, RunCoverage::kAny))
      throw CommandError("explain: demo " + options.demo + " has no segments; run " + std::to_string(run->id) +
                         " reasoned about it (`motive segment add --help" + DbOptionText(options.db, env) +
                         "` says how to add one by hand)");
    throw CommandError("explain: demo " + options.demo + " has no segments yet (" +
                       ReasonHintForUncovered(*db, env, options.demo, RunCoverage::kDecisions) + ")");
  }
  if (options.segment >= static_cast<int>(segments.size()))
    throw CommandError("explain: demo " + options.demo + " has " + std::to_string(segments.size()) +
                       " segments (0.." + std::to_string(static_cast<int>(segments.size()) - 1) + "), not " +
                       std::to_string(options.segment));
  const RunRecord run = SelectDemoRun(*db, env, options.run, *demo, RunCoverage::kDecisions, "explain");
  const auto decisions = db->ReadDecisions(run.id, demo->id);
  const StoredDecision* found = nullptr;
  for (const auto& d : decisions)
    if (d.decision.segment_index == options.segment) found = &d;
  if (found == nullptr)
    throw CommandError("explain: run " + std::to_string(run.id) + " (" + RunConfigText(run) +
                       ") has no decision for segment " + std::to_string(options.segment) + " of demo " +
                       options.demo + " (" + ReasonHintForRun(*db, env, run, *demo, options.run > 0) + ")");
  const Domain domain = db->ReadDomain();
  if (!options.png.empty())
    WriteExplanationPng(options.db, options.demo, options.segment, run.id, options.png, options.force, env);
  const bool stale = found->stale || found->segment_revision != segments[static_cast<size_t>(options.segment)].revision;
  if (options.json_output) {
    json j = SegmentDecisionJson(found->decision, segments[static_cast<size_t>(options.segment)], domain);
    j["demo"] = demo->info.id;
    j["run"] = run.id;
    j["stale"] = stale;
    *env.out << j.dump(2) << "\n";
  } else {
    ExplainInWords(*env.out, *demo, segments, found->decision, domain, run,
                   stale ? ReasonHintForRun(*db, env, run, *demo, options.run > 0) : std::string());
  }
  return 0;
}

// --------------------------------------------------------------------- goal

struct GoalOptions {
  std::string db, demo;
  int64_t run = 0;
  bool json_output = false;
};

int RunGoal(const GoalOptions& options, CommandEnv& env) {
  const auto [demo, run, goal] = ReadDemoGoal(options.db, options.demo, options.run, env, "goal", "goal DEMO");
  const auto& truth = demo.info.goal;
  if (options.json_output) {
    json j = {{"demo", demo.info.id}, {"run", run.id}, {"method", run.method}, {"goal", goal.atoms},
              {"stale", goal.stale}};
    if (demo.info.has_goal) {
      j["true_goal"] = truth;
      j["missing"] = SetDifference(truth, goal.atoms);
      j["extra"] = SetDifference(goal.atoms, truth);
      j["exact"] = goal.atoms == truth;
    }
    *env.out << j.dump(2) << "\n";
    return 0;
  }
  std::ostream& out = *env.out;
  out << "demo " << demo.info.id << (demo.info.task.empty() ? "" : " (" + demo.info.task + ")") << ", run "
      << run.id << " (" << RunConfigText(run) << ")" << (goal.stale ? " [stale]" : "") << "\n";
  std::vector<std::string> all = SetUnion(goal.atoms, demo.info.has_goal ? truth : std::vector<std::string>{});
  size_t width = 10;
  for (const auto& a : all) width = std::max(width, a.size());
  out << std::left << std::setw(static_cast<int>(width) + 2) << "atom" << "recognized  true\n";
  for (const auto& atom : all) {
    out << std::left << std::setw(static_cast<int>(width) + 2) << atom << std::setw(12)
        << (SetContains(goal.atoms, atom) ? "yes" : "-")
        << (demo.info.has_goal ? (SetContains(truth, atom) ? "yes" : "-") : "?") << "\n";
  }
  if (demo.info.has_goal)
    out << (goal.atoms == truth ? "the recognized goal equals the true goal\n"
                                : "the recognized goal differs from the true goal\n");
  return 0;
}

}  // namespace

std::tuple<DemoRecord, RunRecord, StoredGoal> ReadDemoGoal(const std::string& db_path, const std::string& demo,
                                                           int64_t run_id, const CommandEnv& env,
                                                           const std::string& command, const std::string& usage) {
  const std::string name = demo.empty() ? env.current_demo : demo;
  if (name.empty()) throw UsageError(command + ": name a demo (" + usage + ")");
  auto db = Database::Open(db_path, Database::Mode::kReadOnly);
  const auto record = db->ReadDemo(name);
  if (!record) throw CommandError(command + ": no demo \"" + name + "\" in " + db_path);
  const RunRecord run = SelectDemoRun(*db, env, run_id, *record, RunCoverage::kGoal, command);
  const auto goal = db->ReadGoal(run.id, record->id);
  if (!goal)
    throw CommandError(command + ": run " + std::to_string(run.id) + " (" + RunConfigText(run) +
                       ") has no goal for demo " + name + " (" + ReasonHintForRun(*db, env, run, *record, run_id > 0) +
                       ")");
  return {*record, run, *goal};
}

void AddReasonCommands(std::vector<CommandSpec>& table) {
  table.push_back({"segment",
                   "segment demos into single-object manipulation segments (edited segments are kept), "
                   "or edit one segment (set, nudge, split, merge, delete, add)",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto o = std::make_shared<SegmentOptions>();
                     AddDbOption(sub, o->db, env);
                     auto* demo = sub.add_option("--demo", o->demo, "the demo to segment");
                     sub.add_flag("--all", o->all, "segment every demo")->excludes(demo);
                     sub.add_option("--set", o->set, "a segmentation parameter (seg_*), repeatable");
                     sub.add_flag("--json", o->json_output, "print the summary as JSON");
                     // The edit verbs (app/cmd_edit.cc) share this command's --db.
                     auto edit = AddSegmentEditSubcommands(sub, std::shared_ptr<std::string>(o, &o->db), env);
                     return [o, edit, &env] { return *edit ? (*edit)() : RunSegment(*o, env); };
                   }});
  table.push_back(DbCommand<ReasonOptions>(
      "reason", "decide for each segment whether its task predicate was intended, and pool the goals", {},
      [](CLI::App& sub, ReasonOptions& o) {
        auto* demo = sub.add_option("--demo", o.demo, "the demo to reason about");
        sub.add_flag("--all", o.all, "reason about every demo")->excludes(demo);
        sub.add_option("--method", o.method,
                       "the method: ours or a baseline (final-state, task-predicates, rnn, dgm, ours-no-motion)")
            ->check(CLI::IsMember(MethodNames()))
            ->capture_default_str();
        sub.add_option("--train-tasks", o.train_tasks,
                       "comma-separated tasks: the methods that learn or tune train on their demos (default: "
                       "every demo with a ground-truth goal)")
            ->delimiter(',');
        sub.add_option("--seed", o.seed, "the run's seed (every planner query derives its own from it)")
            ->capture_default_str();
        sub.add_option("--set", o.set, "a reasoning parameter, repeatable (e.g. beta=10)");
        sub.add_option("--jobs", o.jobs, "demos reasoned in parallel (default: all cores)")->check(InRange(1, 256));
        sub.add_option("--shard", o.shard,
                       "with --all: only the K-th of N shares of the demos (K/N: those whose position in name order, "
                       "from 0, is K-1 modulo N), on a copy of the project; `motive merge` joins the copies")
            ->excludes(demo);
        sub.add_flag("--json", o.json_output, "print the summary as JSON");
      },
      RunReason));
  table.push_back(DbCommand<ExplainOptions>(
      "explain", "why a segment was judged as it was: predicates, blocked motions, costs, likelihoods",
      {{"DEMO", ArgKind::kDemo, true}, {"SEGMENT", ArgKind::kSegment, true}},
      [](CLI::App& sub, ExplainOptions& o) {
        sub.add_option("DEMO", o.demo, "the demo (in the shell: the current one)");
        sub.add_option("SEGMENT", o.segment, "the segment's index in the demo (in the shell: the current one)")
            ->check(NonNegativeInteger());
        sub.add_option("--run", o.run, "the run (default: the newest complete run with decisions for the demo)");
        sub.add_flag("--json", o.json_output, "print the segment object of the decisions export");
        sub.add_option("--png", o.png, "also draw the segment's evidence and numbers at its start frame (PNG)");
        sub.add_flag("--force", o.force, "overwrite an existing --png picture");
      },
      RunExplain));
  table.push_back(DbCommand<GoalOptions>(
      "goal", "the recognized goal of a demo beside the true one", {{"DEMO", ArgKind::kDemo, true}},
      [](CLI::App& sub, GoalOptions& o) {
        sub.add_option("DEMO", o.demo, "the demo (in the shell: the current one)");
        sub.add_option("--run", o.run, "the run (default: the newest complete run with a goal for the demo)");
        sub.add_flag("--json", o.json_output, "print as JSON");
      },
      RunGoal));
}

}  // namespace motive
