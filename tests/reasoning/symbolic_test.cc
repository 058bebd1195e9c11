// The symbolic kitchen model, the PDDL parser and the planner: plans that
// reach the kitchen's goal, failures that say why, the same plan every time,
// and plans as short as breadth-first search finds.
#include "reasoning/symbolic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <set>

namespace motive {
namespace {

Polygon2 Box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Domain MockupKitchen() {
  Domain domain;
  domain.name = "mockup_kitchen";
  domain.table_min = {0.0, 0.0};
  domain.table_max = {1.2, 0.8};
  domain.regions = {{"stove_left", Box(0.0, 0.3, 0.25, 0.6)},
                    {"stove_right", Box(0.95, 0.3, 1.2, 0.6)},
                    {"storage", Box(0.3, 0.55, 0.9, 0.8)},
                    {"workspace", Box(0.3, 0.0, 0.9, 0.35)}};
  domain.region_predicates = {{"in_workspace", {"workspace"}},
                              {"in_storage", {"storage"}},
                              {"on_stove", {"stove_left", "stove_right"}}};
  ObjectModel box, can, bowl;
  box.name = "cracker_box";
  box.obj_id = 2;
  can.name = "tomato_soup_can";
  can.obj_id = 4;
  can.ingredient = true;
  bowl.name = "bowl";
  bowl.obj_id = 13;
  bowl.container = true;
  domain.objects = {box, can, bowl};
  return domain;
}

KitchenState AllIn(const Domain& domain, const std::string& region) {
  KitchenState state;
  for (const auto& o : domain.objects) state.region_of_object[o.name] = region;
  return state;
}

const std::vector<std::string> kCookGoal = {"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)",
                                            "in_storage(cracker_box)", "in_workspace(bowl)"};

std::vector<std::string> PlanText(const TaskPlanResult& result) {
  std::vector<std::string> out;
  for (const auto& a : result.plan) out.push_back(a.ToString());
  return out;
}

bool StateHas(const std::vector<Literal>& state, const std::string& atom) {
  return std::binary_search(state.begin(), state.end(), AtomToLiteral(atom));
}

/// Breadth-first search over the ground actions: the length of a shortest plan (-1: none).
int BreadthFirstLength(const StripsDomain& domain, const StripsProblem& problem) {
  const auto actions = GroundActions(domain, problem);
  std::set<Literal> init(problem.init.begin(), problem.init.end());
  std::deque<std::pair<std::set<Literal>, int>> queue = {{init, 0}};
  std::set<std::set<Literal>> seen = {init};
  while (!queue.empty()) {
    auto [state, depth] = queue.front();
    queue.pop_front();
    if (GoalHolds(problem, {state.begin(), state.end()})) return depth;
    for (const auto& a : actions) {
      bool ok = true;
      for (const auto& p : a.preconditions) ok = ok && state.count(p) == 1;
      if (!ok) continue;
      auto next = state;
      for (const auto& d : a.delete_effects) next.erase(d);
      for (const auto& e : a.add_effects) next.insert(e);
      if (seen.insert(next).second) queue.emplace_back(next, depth + 1);
    }
  }
  return -1;
}

TEST(KitchenPlanner, ReachesTheCookGoalFromAllInTheWorkspace) {
  const Domain kitchen = MockupKitchen();
  const StripsDomain domain = KitchenStripsDomain(kitchen);
  const StripsProblem problem = KitchenStripsProblem(kitchen, AllIn(kitchen, "workspace"), kCookGoal, "cook");
  const TaskPlanResult result = SolveTaskPlan(domain, problem);
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved) << result.reason;
  // pour, bowl to a stove, cook, bowl back, box to storage.
  EXPECT_EQ(result.plan.size(), 5u);
  const auto final_state = SimulatePlan(problem, result.plan);
  EXPECT_TRUE(GoalHolds(problem, final_state));
  for (const auto& atom : kCookGoal) EXPECT_TRUE(StateHas(final_state, atom)) << atom;
  // The region fluents follow the bowl: it left the stove again.
  EXPECT_FALSE(StateHas(final_state, "on_stove(bowl)"));
  EXPECT_FALSE(StateHas(final_state, "in_workspace(cracker_box)"));
}

TEST(KitchenPlanner, PoursOnlyIntoAContainerInTheWorkspace) {
  const Domain kitchen = MockupKitchen();
  KitchenState state = AllIn(kitchen, "workspace");
  state.region_of_object["bowl"] = "storage";
  const StripsDomain domain = KitchenStripsDomain(kitchen);
  const StripsProblem problem = KitchenStripsProblem(kitchen, state, {"in(tomato_soup_can,bowl)"}, "pour");
  const TaskPlanResult result = SolveTaskPlan(domain, problem);
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved) << result.reason;
  ASSERT_EQ(PlanText(result),
            (std::vector<std::string>{"(move_to_in_workspace_region bowl storage workspace)",
                                      "(pour tomato_soup_can bowl)"}));
}

TEST(KitchenPlanner, CooksOnEitherStoveOfAPredicateWithTwoRegions) {
  const Domain kitchen = MockupKitchen();
  KitchenState state = AllIn(kitchen, "workspace");
  state.latched_atoms = {"in(tomato_soup_can,bowl)"};
  const StripsProblem problem =
      KitchenStripsProblem(kitchen, state, {"cooked(tomato_soup_can)"}, "cook_only");
  const TaskPlanResult result = SolveTaskPlan(KitchenStripsDomain(kitchen), problem);
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved) << result.reason;
  ASSERT_EQ(result.plan.size(), 2u);
  EXPECT_EQ(result.plan[0].name, "move_to_on_stove_region");
  EXPECT_EQ(result.plan[1].ToString(), "(cook tomato_soup_can bowl)");
}

TEST(KitchenPlanner, AStarFindsPlansAsShortAsBreadthFirstSearch) {
  const Domain kitchen = MockupKitchen();
  const StripsDomain domain = KitchenStripsDomain(kitchen);
  for (const std::string start : {"workspace", "storage", "stove_left"}) {
    for (const auto& goal : std::vector<std::vector<std::string>>{
             kCookGoal, {"in_storage(bowl)", "in(tomato_soup_can,bowl)"}, {"on_stove(bowl)", "in_storage(cracker_box)"}}) {
      const StripsProblem problem = KitchenStripsProblem(kitchen, AllIn(kitchen, start), goal, "p");
      const TaskPlanResult result = SolveTaskPlan(domain, problem);
      ASSERT_EQ(result.status, TaskPlanStatus::kSolved) << start;
      EXPECT_EQ(static_cast<int>(result.plan.size()), BreadthFirstLength(domain, problem)) << "start " << start;
      EXPECT_TRUE(GoalHolds(problem, SimulatePlan(problem, result.plan)));
    }
  }
}

TEST(KitchenPlanner, TheSameProblemGivesTheSamePlan) {
  const Domain kitchen = MockupKitchen();
  const StripsDomain domain = KitchenStripsDomain(kitchen);
  const StripsProblem problem = KitchenStripsProblem(kitchen, AllIn(kitchen, "storage"), kCookGoal, "cook");
  const TaskPlanResult first = SolveTaskPlan(domain, problem);
  for (int i = 0; i < 3; ++i) {
    const TaskPlanResult again = SolveTaskPlan(domain, problem);
    EXPECT_EQ(PlanText(again), PlanText(first));
    EXPECT_EQ(again.expansions, first.expansions);
  }
}

TEST(KitchenPlanner, UnreachableGoalIsAFailureWithAReason) {
  Domain kitchen = MockupKitchen();
  // The stove predicate lists no region: nothing can ever be on a stove.
  kitchen.region_predicates[2].regions.clear();
  kitchen.regions.erase(kitchen.regions.begin(), kitchen.regions.begin() + 2);
  const StripsProblem problem = KitchenStripsProblem(kitchen, AllIn(kitchen, "workspace"), kCookGoal, "cook");
  const TaskPlanResult result = SolveTaskPlan(KitchenStripsDomain(kitchen), problem);
  EXPECT_EQ(result.status, TaskPlanStatus::kUnreachable);
  EXPECT_TRUE(result.plan.empty());
  EXPECT_NE(result.reason.find("reachable states were searched"), std::string::npos) << result.reason;
}

TEST(KitchenPlanner, StopsAtTheExpansionLimit) {
  const Domain kitchen = MockupKitchen();
  const StripsProblem problem = KitchenStripsProblem(kitchen, AllIn(kitchen, "storage"), kCookGoal, "cook");
  TaskPlannerOptions options;
  options.max_expansions = 2;
  const TaskPlanResult result = SolveTaskPlan(KitchenStripsDomain(kitchen), problem, options);
  EXPECT_EQ(result.status, TaskPlanStatus::kExpansionLimit);
  EXPECT_NE(result.reason.find("--max-expansions"), std::string::npos);
}

TEST(KitchenModel, RefusesGoalsTheKitchenCannotExpress) {
  Domain kitchen = MockupKitchen();
  const KitchenState state = AllIn(kitchen, "workspace");
  EXPECT_THROW(KitchenStripsProblem(kitchen, state, {"in_pantry(bowl)"}, "p"), std::invalid_argument);
  EXPECT_THROW(KitchenStripsProblem(kitchen, state, {"in_storage(mustard_bottle)"}, "p"), std::invalid_argument);
  kitchen.region_predicates.pop_back();  // no on_stove
  try {
    KitchenStripsProblem(kitchen, state, {"cooked(tomato_soup_can)"}, "p");
    FAIL() << "cooked() without stoves was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cooked(tomato_soup_can)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(KitchenStripsDomain(kitchen).FindAction("cook"), nullptr);
}

TEST(KitchenModel, ObjectsOutsideEveryRegionAreElsewhere) {
  const Domain kitchen = MockupKitchen();
  KitchenState state = AllIn(kitchen, "workspace");
  state.region_of_object["cracker_box"] = std::string(kOffRegions);
  const StripsProblem problem = KitchenStripsProblem(kitchen, state, {"in_storage(cracker_box)"}, "p");
  ASSERT_NE(problem.FindObject(kOffRegions), nullptr);
  EXPECT_EQ(problem.FindObject(kOffRegions)->type, "unlabeled_region");
  const TaskPlanResult result = SolveTaskPlan(KitchenStripsDomain(kitchen), problem);
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved);
  EXPECT_EQ(PlanText(result), std::vector<std::string>{"(move_to_in_storage_region cracker_box elsewhere storage)"});
}

TEST(KitchenModel, RefusesNamesThatAreNotPddlNames) {
  Domain kitchen = MockupKitchen();
  kitchen.regions[0].name = "stove left";
  kitchen.region_predicates[2].regions[0] = "stove left";
  EXPECT_THROW(KitchenStripsDomain(kitchen), std::invalid_argument);
}

// ------------------------------------------------------------ the parser

const char* kDomainText = R"(; a two-room robot
(define (domain rooms)
  (:requirements :strips :typing)
  (:types room ball - object  bigroom - room)
  (:predicates (at ?b - ball ?r - room) (open ?r - room))
  (:action carry
    :parameters (?b - ball ?from - room ?to - room)
    :precondition (and (at ?b ?from) (open ?to))
    :effect (and (at ?b ?to) (not (at ?b ?from)))))
)";

const char* kProblemText = R"((define (problem carry_one)
  (:domain rooms)
  (:objects a b - room hall - bigroom ball1 - ball)
  (:init (at ball1 a) (open hall) (open b))
  (:goal (and (at ball1 b))))
)";

TEST(PddlParser, ReadsDomainAndProblemAndPlans) {
  const StripsDomain domain = ParsePddlDomain(kDomainText, "domain.pddl");
  EXPECT_EQ(domain.name, "rooms");
  ASSERT_EQ(domain.actions.size(), 1u);
  EXPECT_EQ(domain.actions[0].delete_effects.size(), 1u);
  EXPECT_TRUE(domain.IsSubtype("bigroom", "room"));
  const StripsProblem problem = ParsePddlProblem(kProblemText, "problem.pddl", domain);
  EXPECT_EQ(problem.objects.size(), 4u);
  const TaskPlanResult result = SolveTaskPlan(domain, problem);
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved);
  EXPECT_EQ(PlanText(result), std::vector<std::string>{"(carry ball1 a b)"});
}

void ExpectDomainError(const std::string& text, const std::string& part) {
  try {
    ParsePddlDomain(text, "d.pddl");
    FAIL() << "accepted: " << text;
  } catch (const PddlError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("d.pddl: line ", 0), 0u) << e.what();
  }
}

TEST(PddlParser, ErrorsNameTheLineAndTheProblem) {
  const std::string text = kDomainText;
  ExpectDomainError(text.substr(0, text.size() - 3), "never closed");
  std::string unknown = text;
  unknown.replace(unknown.find("(open ?to)"), 10, "(shut ?to)");
  ExpectDomainError(unknown, "unknown predicate \"shut\"");
  std::string arity = text;
  arity.replace(arity.find("(open ?to)"), 10, "(open ?to ?b)");
  ExpectDomainError(arity, "takes 1");
  std::string requirement = text;
  requirement.replace(requirement.find(":typing"), 7, ":fluents");
  ExpectDomainError(requirement, "unsupported requirement :fluents");
  std::string negative = text;
  negative.replace(negative.find("(open ?to)"), 10, "(not (open ?to))");
  ExpectDomainError(negative, "negative-preconditions");
  std::string disjunction = text;
  disjunction.replace(disjunction.find("(and (at ?b ?from) (open ?to))"), 30, "(or (at ?b ?from) (open ?to))");
  ExpectDomainError(disjunction, "outside the STRIPS subset");
  std::string type = text;
  type.replace(type.find("?to - room"), 10, "?to - ball");
  ExpectDomainError(type, "expects a room");
}

TEST(PddlParser, ProblemErrorsNameTheObjectOrDomain) {
  const StripsDomain domain = ParsePddlDomain(kDomainText, "domain.pddl");
  std::string other = kProblemText;
  other.replace(other.find("(:domain rooms)"), 15, "(:domain kitchen)");
  EXPECT_THROW(ParsePddlProblem(other, "p.pddl", domain), PddlError);
  std::string unknown = kProblemText;
  unknown.replace(unknown.find("(at ball1 b)"), 12, "(at ball2 b)");
  try {
    ParsePddlProblem(unknown, "p.pddl", domain);
    FAIL();
  } catch (const PddlError& e) {
    EXPECT_NE(std::string(e.what()).find("ball2"), std::string::npos) << e.what();
  }
}

TEST(PddlParser, GoalNoActionCanReachIsNamed) {
  const StripsDomain domain = ParsePddlDomain(kDomainText, "domain.pddl");
  std::string text = kProblemText;
  text.replace(text.find("(at ball1 b)"), 12, "(open a)");
  const TaskPlanResult result = SolveTaskPlan(domain, ParsePddlProblem(text, "p.pddl", domain));
  EXPECT_EQ(result.status, TaskPlanStatus::kUnreachable);
  EXPECT_NE(result.reason.find("(open a)"), std::string::npos) << result.reason;
}

}  // namespace
}  // namespace motive
