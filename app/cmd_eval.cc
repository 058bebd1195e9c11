// eval: the paper's protocol (Table I) on the project's demos: random splits
// of the tasks, every method trained or tuned on one half and scored on the
// other, as a table, Markdown, JSON or CSV, and a bar chart.
#include "app/cli.h"
#include "app/pipeline.h"
#include "app/progress.h"
#include "exporters/decisions_export.h"
#include "exporters/eval_export.h"
#include "exporters/output_files.h"
#include "reasoning/atoms.h"
#include "reasoning/evaluation.h"
#include "reasoning/parallel.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <set>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

struct EvalOptions {
  std::string db;
  int splits = 10;
  uint64_t seed = 0;
  std::string methods = "all";
  std::string format = "table";
  std::string output;
  std::string chart;
  bool force = false;
  bool by_task = false;
  double max_missing = 0.2;
  std::vector<std::string> set;
  int jobs = 0;
  std::string prefix;  ///< --prefix F1,F2,...; empty for none
};

std::vector<std::string> ParseMethods(const std::string& text) {
  if (text == "all") return MethodNames();
  std::vector<std::string> methods;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) continue;
    if (!IsMethodName(name)) {
      std::string known;
      for (const auto& m : MethodNames()) known += (known.empty() ? "" : ", ") + m;
      throw UsageError("eval: unknown method \"" + name + "\" (known: " + known + ", or all)");
    }
    if (std::find(methods.begin(), methods.end(), name) == methods.end()) methods.push_back(name);
  }
  if (methods.empty()) throw UsageError("eval: --methods names no method");
  // The paper's order, whatever order they were named in.
  std::vector<std::string> ordered;
  for (const auto& m : MethodNames())
    if (std::find(methods.begin(), methods.end(), m) != methods.end()) ordered.push_back(m);
  return ordered;
}

/// --prefix's fractions, increasing and without repeats; each must be a number in (0, 1].
std::vector<double> ParsePrefixes(const std::string& text) {
  std::vector<double> fractions;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t first = item.find_first_not_of(" \t");
    const std::string value =
        first == std::string::npos ? "" : item.substr(first, item.find_last_not_of(" \t") - first + 1);
    char* end = nullptr;
    const double f = value.empty() ? 0.0 : std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(f) || !(f > 0.0 && f <= 1.0))
      throw UsageError("eval: --prefix \"" + value + "\" is not a fraction in (0, 1] (e.g. --prefix 0.25,0.5,0.75,1)");
    fractions.push_back(f);
  }
  if (fractions.empty()) throw UsageError("eval: --prefix names no fraction (e.g. --prefix 0.25,0.5,0.75,1)");
  std::sort(fractions.begin(), fractions.end());
  fractions.erase(std::unique(fractions.begin(), fractions.end()), fractions.end());
  return fractions;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int RunEval(const EvalOptions& o, CommandEnv& env) {
  const auto started = std::chrono::steady_clock::now();
  const std::vector<std::string> methods = ParseMethods(o.methods);
  const std::vector<double> fractions = o.prefix.empty() ? std::vector<double>{} : ParsePrefixes(o.prefix);
  RefuseProjectFileAsOutput(o.output, o.db, "eval");
  RefuseProjectFileAsOutput(o.chart, o.db, "eval");
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const Domain domain = db->ReadDomain();
  MethodConfig config = MethodConfig::Defaults("ours");
  config.seed = o.seed;
  config.Apply(o.set);
  const int jobs = JobsOrAllCores(o.jobs);

  // Which demos take part: a task and a ground-truth goal, and not too many missing poses.
  std::vector<DemoRecord> demos;
  int no_truth = 0, too_many_missing = 0;
  for (const auto& d : db->ReadAllDemos()) {
    if (!d.info.has_goal || d.info.task.empty()) {
      ++no_truth;
      continue;
    }
    const PoseCounts counts = db->CountPoses(d.id);
    const double missing =
        counts.expected > 0
            ? 1.0 - static_cast<double>(counts.observed + counts.interpolated) / static_cast<double>(counts.expected)
            : 1.0;
    if (missing > o.max_missing) {
      ++too_many_missing;
      continue;
    }
    // Ground truth the domain does not have (imported before import checked
    // it, or the domain replaced since) would stop the scoring half-way (a
    // malformed atom) or skew it (an atom no method can predict; the F1_blk
    // of a blocking object no atom names is 1): refuse it before any work.
    if (const std::string problem = GroundTruthProblem(domain, d.info); !problem.empty())
      throw CommandError("eval: demo " + d.info.id + ": " + problem +
                         " (correct its demo.json and import it again with --replace)");
    demos.push_back(d);
  }
  std::set<std::string> tasks;
  for (const auto& d : demos) tasks.insert(d.info.task);
  if (tasks.size() < 2)
    throw CommandError("eval: " + o.db + " has " + std::to_string(tasks.size()) +
                       " task(s) with usable demos; the splits need at least two");

  const ReasoningParams reasoning = config.Reasoning();
  const bool plan = std::any_of(methods.begin(), methods.end(),
                                [&](const std::string& m) { return MakeGoalMethod(m, reasoning)->NeedsPlanning(); });
  const bool progress = env.progress;
  const auto cases = PrepareCases(*db, domain, demos, config, plan, jobs, progress);
  const double prepare_seconds = Seconds(started);
  int planner_queries = 0;
  std::vector<const DemoCase*> case_list;
  for (const auto& c : cases) {
    case_list.push_back(c.get());
    planner_queries += c->planner_queries;
  }

  EvaluationOptions options;
  options.splits = o.splits;
  options.seed = o.seed;
  options.methods = methods;
  options.jobs = jobs;

  // --prefix: the demos cut at each fraction below 1 for the methods that run
  // on a cut demo (every one but ours, which decides on the prefix from its
  // own decisions), planned with the run's seed where such a method plans.
  // At 1 the cut demo is the demo.
  const auto cut_started = std::chrono::steady_clock::now();
  bool cut_needed = false, cut_plan = false;
  for (const std::string& m : fractions.empty() ? std::vector<std::string>{} : methods) {
    const auto method = MakeGoalMethod(m, reasoning);
    if (method->DecidesOnPrefixes()) continue;
    cut_needed = true;
    cut_plan = cut_plan || method->NeedsPlanning();
  }
  std::vector<std::vector<std::unique_ptr<DemoCase>>> cut_cases(fractions.size());
  std::vector<std::pair<size_t, size_t>> to_cut;  // (fraction, demo)
  for (size_t k = 0; k < fractions.size(); ++k) {
    PrefixDemos prefix;
    prefix.fraction = fractions[k];
    if (cut_needed && fractions[k] < 1.0) {
      cut_cases[k].resize(case_list.size());
      for (size_t i = 0; i < case_list.size(); ++i) to_cut.emplace_back(k, i);
    } else if (cut_needed) {
      prefix.demos = case_list;
    }
    options.prefixes.push_back(std::move(prefix));
  }
  int cut_planner_queries = 0;
  if (!to_cut.empty()) {
    ProgressBar bar(cut_plan ? "cutting and planning prefixes" : "cutting prefixes",
                    static_cast<int64_t>(to_cut.size()), progress);
    ParallelFor(to_cut.size(), jobs, [&](size_t j) {
      const auto [k, i] = to_cut[j];
      const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
      try {
        cut_cases[k][i] = PrefixCase(*case_list[i], fractions[k], reasoning, cut_plan, config.seed, geometry);
      } catch (const std::exception& e) {
        std::ostringstream what;
        what << "demo " << case_list[i]->info.id << " cut at prefix " << fractions[k] << ": " << e.what();
        throw CommandError(what.str());
      }
      bar.Advance();
    });
    bar.Finish();
    for (size_t k = 0; k < fractions.size(); ++k) {
      if (cut_cases[k].empty()) continue;
      for (const auto& c : cut_cases[k]) {
        options.prefixes[k].demos.push_back(c.get());
        cut_planner_queries += c->planner_queries;
      }
    }
  }
  const double cut_seconds = Seconds(cut_started);
  const auto evaluate_started = std::chrono::steady_clock::now();
  const EvaluationResult result =
      Evaluate(case_list, options, [&](const std::string& name) { return MakeGoalMethod(name, reasoning); });
  const double evaluate_seconds = Seconds(evaluate_started);

  std::string left_out;
  if (too_many_missing > 0 || no_truth > 0) {
    left_out = "left out: " + std::to_string(too_many_missing) + " demo" + (too_many_missing == 1 ? "" : "s") +
               " with more than " + std::to_string(static_cast<int>(std::lround(o.max_missing * 100))) +
               " % of poses missing after interpolation, " + std::to_string(no_truth) +
               " without a task or ground-truth goal";
  } else {
    left_out = "left out: none (no demo has more than " +
               std::to_string(static_cast<int>(std::lround(o.max_missing * 100))) + " % of poses missing)";
  }

  std::string text;
  if (o.format == "json") {
    json j = EvalJson(result);
    j["left_out"] = {{"missing_poses", too_many_missing},
                     {"no_ground_truth", no_truth},
                     {"max_missing_fraction", o.max_missing}};
    j["planner_queries"] = planner_queries;
    if (!fractions.empty()) j["prefix"]["planner_queries"] = cut_planner_queries;
    text = j.dump(2) + "\n";
  } else if (o.format == "csv") {
    text = EvalCsv(result);
  } else {
    text = o.format == "markdown" ? EvalMarkdown(result) : EvalTable(result);
    text += left_out + "\n";
    if (!fractions.empty())
      text += "\n" + (o.format == "markdown" ? EvalPrefixMarkdown(result) : EvalPrefixTable(result));
    if (o.by_task) text += "\n" + EvalPerTaskTable(result);
  }
  if (o.output.empty() || o.output == "-") {
    *env.out << text;
  } else {
    WriteOutputFile(o.output, text, o.force);
    *env.err << "wrote " << o.output << "\n";
  }
  if (o.format == "csv" || o.format == "json") *env.err << left_out << "\n";
  if (o.format == "csv") *env.err << EvalPrefixNote(result);
  if (!o.chart.empty()) {
    WriteEvalChart(result, o.chart, o.force);
    *env.err << "wrote " << o.chart << "\n";
  }
  std::ostringstream cut_timing;
  if (!to_cut.empty())
    cut_timing << std::fixed << std::setprecision(1) << cut_seconds << " s cutting " << to_cut.size()
               << " prefix demos"
               << (cut_plan ? " with " + std::to_string(cut_planner_queries) + " planner queries" : "") << ", ";
  std::ostringstream timing;
  timing << std::fixed << std::setprecision(1) << "eval: " << demos.size() << " demos, " << methods.size()
         << " methods, " << o.splits << " splits in " << Seconds(started) << " s (" << prepare_seconds
         << " s preparing" << (plan ? " and " + std::to_string(planner_queries) + " planner queries" : "") << ", "
         << cut_timing.str() << evaluate_seconds << " s training and testing; " << jobs << " threads)";
  *env.err << timing.str() << "\n";
  return 0;
}

/// Declares the options of `eval` (but --db) on `sub`.
void DeclareEvalOptions(CLI::App& sub, EvalOptions& o) {
  sub.add_option("--splits", o.splits, "random splits of the tasks (half train, half test)")
      ->check(InRange(1, 1000))
      ->capture_default_str();
  sub.add_option("--seed", o.seed, "seed of the splits, the planner queries and the RNN")->capture_default_str();
  sub.add_option("--methods", o.methods,
                 "all, or a comma-separated list of final-state, task-predicates, rnn, dgm, "
                 "ours-no-motion, ours")
      ->capture_default_str();
  sub.add_option("--format", o.format, "the output's format")
      ->check(CLI::IsMember({"table", "markdown", "json", "csv"}))
      ->capture_default_str();
  sub.add_option("-o,--output", o.output, "the output file (default: standard output)");
  sub.add_option("--chart", o.chart, "also draw F1_blk and success per method into this PNG");
  sub.add_flag("--force", o.force, "overwrite existing output files");
  sub.add_flag("--by-task", o.by_task, "table and markdown: add success and F1_blk per task");
  sub.add_option("--max-missing", o.max_missing,
                 "leave out demos with more than this fraction of poses missing after interpolation")
      ->check(InRange(0, 1))
      ->capture_default_str();
  sub.add_option("--set", o.set, "a reasoning parameter, repeatable (e.g. planner_iterations=300)");
  sub.add_option("--jobs", o.jobs, "threads (default: all cores)")->check(InRange(1, 256));
  sub.add_option("--prefix", o.prefix,
                 "also score every method with each segment seen only up to these fractions of its frames "
                 "(comma-separated, in (0, 1], e.g. 0.25,0.5,0.75,1)");
}

}  // namespace

void AddEvalCommands(std::vector<CommandSpec>& table) {
  table.push_back(DbCommand<EvalOptions>(
      "eval", "compare ours with the baselines on random splits of the tasks (the paper's Table I)", {},
      DeclareEvalOptions, RunEval));
}

}  // namespace motive
