// plan: solves an exported PDDL problem (DIR/domain.pddl, DIR/problem.pddl)
// with the built-in planner, so that `export pddl` is checked end to end.
#include "app/cli.h"
#include "reasoning/symbolic.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct PlanOptions {
  std::string dir;
  bool json_output = false;
  int64_t max_expansions = TaskPlannerOptions{}.max_expansions;
};

std::string ReadPddlFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw CommandError("plan: " + path.string() + ": " + (fs::exists(path) ? "cannot be read" : "missing") +
                       " (write it with `motive export pddl`)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int RunPlan(const PlanOptions& o, CommandEnv& env) {
  const fs::path domain_path = fs::path(o.dir) / "domain.pddl";
  const fs::path problem_path = fs::path(o.dir) / "problem.pddl";
  const StripsDomain domain = ParsePddlDomain(ReadPddlFile(domain_path), domain_path.string());
  const StripsProblem problem = ParsePddlProblem(ReadPddlFile(problem_path), problem_path.string(), domain);
  TaskPlannerOptions options;
  options.max_expansions = o.max_expansions;
  const TaskPlanResult result = SolveTaskPlan(domain, problem, options);
  bool goal_reached = false;
  if (result.status == TaskPlanStatus::kSolved) {
    // The planner's answer is checked by replaying it on the parsed problem.
    goal_reached = GoalHolds(problem, SimulatePlan(problem, result.plan));
    if (!goal_reached) throw std::logic_error("plan: the plan found does not reach the goal when replayed");
  }
  if (o.json_output) {
    json steps = json::array();
    for (const auto& action : result.plan) steps.push_back(action.ToString());
    json out = {{"domain", domain.name},         {"problem", problem.name},
                {"status", ToString(result.status)}, {"length", result.plan.size()},
                {"plan", steps},                 {"expansions", result.expansions},
                {"generated", result.generated}, {"ground_actions", result.ground_actions}};
    if (!result.reason.empty()) out["reason"] = result.reason;
    *env.out << out.dump(2) << "\n";
  } else if (result.status == TaskPlanStatus::kSolved) {
    std::ostream& out = *env.out;
    for (const auto& action : result.plan) out << action.ToString() << "\n";
    out << "; " << result.plan.size() << " action" << (result.plan.size() == 1 ? "" : "s") << " reach the goal of "
        << problem.name << " (domain " << domain.name << "); shortest plan, " << result.expansions
        << " states expanded\n";
  }
  if (result.status != TaskPlanStatus::kSolved) {
    *env.err << "error: plan: no plan for " << problem.name << " in " << o.dir << ": " << result.reason << "\n";
    return 1;
  }
  return 0;
}

/// Declares the options of `plan` on `sub`.
void DeclarePlanOptions(CLI::App& sub, PlanOptions& o, const CommandEnv&) {
  sub.add_option("dir", o.dir, "the folder `motive export pddl` wrote")->required();
  sub.add_flag("--json", o.json_output, "print the plan as JSON");
  sub.add_option("--max-expansions", o.max_expansions, "states the search may expand before it gives up")
      ->check(AtLeast(1))
      ->capture_default_str();
}

}  // namespace

void AddPlanCommands(std::vector<CommandSpec>& table) {
  table.push_back(OptionsCommand<PlanOptions>(
      "plan", "solve an exported PDDL problem (DIR/domain.pddl, DIR/problem.pddl) and print the plan", {},
      DeclarePlanOptions, RunPlan));
}

}  // namespace motive
