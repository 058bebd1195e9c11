// The goal as PDDL for another kitchen: the written files parse back to what
// was meant, and the round trip holds end to end: the exported problem, read
// back from disk, is solved by the planner and the plan reaches the goal in
// the other kitchen (its own region names and polygons).
#include "exporters/pddl.h"

#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;

// Another kitchen: a long counter, a shelf above it, two hobs; the source
// kitchen's predicates map onto its own regions.
const char* kOtherKitchenJson = R"js({
  "name": "kitchen_b",
  "table": {"min": [0.0, 0.0], "max": [2.0, 1.0]},
  "regions": {
    "counter": [[0.0, 0.0], [1.2, 0.0], [1.2, 0.4], [0.0, 0.4]],
    "shelf":   [[0.0, 0.7], [2.0, 0.7], [2.0, 1.0], [0.0, 1.0]],
    "hob_1":   [[1.4, 0.0], [1.7, 0.0], [1.7, 0.3], [1.4, 0.3]],
    "hob_2":   [[1.7, 0.3], [2.0, 0.3], [2.0, 0.6], [1.7, 0.6]]
  },
  "region_predicates": {
    "in_workspace": ["counter"],
    "in_storage": ["shelf"],
    "on_stove": ["hob_1", "hob_2"]
  },
  "objects": {
    "cracker_box":     {"obj_id": 21},
    "tomato_soup_can": {"obj_id": 24, "ingredient": true},
    "bowl":            {"obj_id": 33, "container": true},
    "mug":             {"obj_id": 40}
  }
})js";

const std::vector<std::string> kRecognizedGoal = {"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)",
                                                  "in_storage(cracker_box)", "in_workspace(bowl)"};

Domain OtherKitchen() { return ParseDomainJson(kOtherKitchenJson, "other/domain.json"); }

PddlExportSource PddlSource(const std::string& state_file = "") {
  return {"000001", 3, "ours", "kitchen.db", "other/domain.json", state_file};
}

const char* kStateJson = R"js({
  "format": "motive.state/1",
  "objects": {
    "bowl": {"region": "shelf"},
    "tomato_soup_can": {"xy": [0.5, 0.2]},
    "cracker_box": {"xy": [1.55, 0.15]},
    "mug": {"xy": [1.3, 0.5]}
  }
})js";

bool Has(const std::vector<Literal>& atoms, const std::string& atom) {
  return std::find(atoms.begin(), atoms.end(), AtomToLiteral(atom)) != atoms.end();
}

TEST(PddlExport, RoundTripPlanReachesTheGoalInTheOtherKitchen) {
  const Domain kitchen = OtherKitchen();
  const KitchenState state = ParseStateJson(kStateJson, "state.json", kitchen);
  const PddlFiles files = MakePddlExport(kitchen, state, kRecognizedGoal, PddlSource("state.json"));
  const fs::path dir = testing::MakeTempDir("pddl_roundtrip") / "out";
  WritePddlFiles(dir, files, false);

  // Read back from disk, as `motive plan DIR` does.
  const StripsDomain domain = ParsePddlDomain(testing::ReadFile(dir / "domain.pddl"), "domain.pddl");
  const StripsProblem problem = ParsePddlProblem(testing::ReadFile(dir / "problem.pddl"), "problem.pddl", domain);
  EXPECT_EQ(domain.name, "kitchen_b");
  EXPECT_EQ(problem.domain_name, "kitchen_b");
  // The other kitchen's state: its regions, the xy placements mapped by its polygons.
  EXPECT_TRUE(Has(problem.init, "at(bowl,shelf)"));
  EXPECT_TRUE(Has(problem.init, "in_storage(bowl)"));
  EXPECT_TRUE(Has(problem.init, "at(tomato_soup_can,counter)"));
  EXPECT_TRUE(Has(problem.init, "at(cracker_box,hob_1)"));
  EXPECT_TRUE(Has(problem.init, "on_stove(cracker_box)"));
  EXPECT_TRUE(Has(problem.init, "at(mug,elsewhere)"));
  std::vector<std::string> goal;
  for (const auto& l : problem.goal) goal.push_back(LiteralToAtom(l));
  EXPECT_EQ(goal, kRecognizedGoal);

  const TaskPlanResult result = SolveTaskPlan(domain, problem);
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved) << result.reason;
  // Bowl from the shelf to the counter, pour, to a hob, cook, back; the box to the shelf.
  EXPECT_EQ(result.plan.size(), 6u);
  const std::vector<Literal> final_state = SimulatePlan(problem, result.plan);
  EXPECT_TRUE(GoalHolds(problem, final_state));
  EXPECT_TRUE(Has(final_state, "at(cracker_box,shelf)"));
  EXPECT_TRUE(Has(final_state, "at(bowl,counter)"));
  EXPECT_TRUE(Has(final_state, "cooked(tomato_soup_can)"));
  for (const auto& action : result.plan)
    for (const auto& argument : action.arguments)
      EXPECT_TRUE(argument != "workspace" && argument != "storage" && argument.rfind("stove", 0) != 0)
          << "a region of the source kitchen in " << action.ToString();
}

TEST(PddlExport, WrittenPddlParsesBackToTheSameModel) {
  const Domain kitchen = OtherKitchen();
  const PddlFiles files = MakePddlExport(kitchen, DefaultKitchenState(kitchen), kRecognizedGoal, PddlSource());
  const StripsDomain domain = ParsePddlDomain(files.domain_text, "domain.pddl");
  ASSERT_EQ(domain.actions.size(), files.domain.actions.size());
  for (size_t i = 0; i < domain.actions.size(); ++i) {
    const ActionSchema& read = domain.actions[i];
    const ActionSchema& written = files.domain.actions[i];
    EXPECT_EQ(read.name, written.name);
    EXPECT_EQ(read.parameters, written.parameters) << read.name;
    EXPECT_EQ(read.preconditions, written.preconditions) << read.name;
    EXPECT_EQ(read.add_effects, written.add_effects) << read.name;
    EXPECT_EQ(read.delete_effects, written.delete_effects) << read.name;
  }
  EXPECT_EQ(domain.types, files.domain.types);
  ASSERT_EQ(domain.predicates.size(), files.domain.predicates.size());
  const StripsProblem problem = ParsePddlProblem(files.problem_text, "problem.pddl", domain);
  EXPECT_EQ(problem.name, "demo_000001");
  EXPECT_EQ(problem.objects, files.problem.objects);
  EXPECT_EQ(problem.init, files.problem.init);
  EXPECT_EQ(problem.goal, files.problem.goal);
  // The operators the kitchen names: a move per region type, pour, cook.
  EXPECT_NE(domain.FindAction("move_to_in_workspace_region"), nullptr);
  EXPECT_NE(domain.FindAction("move_to_on_stove_region"), nullptr);
  EXPECT_NE(domain.FindAction("pour"), nullptr);
  EXPECT_NE(domain.FindAction("cook"), nullptr);
  // The header says where the files came from.
  EXPECT_NE(files.problem_text.find("; PDDL problem: the recognized goal of demo 000001"), std::string::npos);
  EXPECT_NE(files.domain_text.find("other/domain.json"), std::string::npos);
}

TEST(PddlExport, DefaultStatePutsEverythingInTheWorkspace) {
  const Domain kitchen = OtherKitchen();
  EXPECT_EQ(DefaultRegion(kitchen), "counter");
  const KitchenState state = DefaultKitchenState(kitchen);
  for (const auto& object : kitchen.objects) EXPECT_EQ(state.region_of_object.at(object.name), "counter");
  const PddlFiles files = MakePddlExport(kitchen, state, kRecognizedGoal, PddlSource());
  const StripsDomain domain = ParsePddlDomain(files.domain_text, "domain.pddl");
  const TaskPlanResult result = SolveTaskPlan(domain, ParsePddlProblem(files.problem_text, "problem.pddl", domain));
  ASSERT_EQ(result.status, TaskPlanStatus::kSolved);
  EXPECT_EQ(result.plan.size(), 5u);
  // A state file may choose another default.
  const KitchenState shelf = ParseStateJson(R"js({"format": "motive.state/1", "default_region": "shelf",
      "atoms": ["in(tomato_soup_can,bowl)"]})js", "s.json", kitchen);
  EXPECT_EQ(shelf.region_of_object.at("mug"), "shelf");
  EXPECT_EQ(shelf.latched_atoms, std::vector<std::string>{"in(tomato_soup_can,bowl)"});
}

void ExpectExportError(const Domain& kitchen, const std::vector<std::string>& goal, const std::string& part) {
  try {
    MakePddlExport(kitchen, DefaultKitchenState(kitchen), goal, PddlSource());
    FAIL() << "accepted a goal the kitchen cannot express";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PddlExport, GoalAtomsTheOtherKitchenCannotExpressAreNamed) {
  const Domain kitchen = OtherKitchen();
  ExpectExportError(kitchen, {"in_workspace(bowl)", "in_storage(sugar_box)"}, "in_storage(sugar_box)");
  ExpectExportError(kitchen, {"in_pantry(bowl)"}, "in_pantry(bowl)");
  ExpectExportError(kitchen, {"in(mug,bowl)"}, "in(mug,bowl)");
  std::string no_storage = kOtherKitchenJson;
  const std::string storage_line = "\"in_storage\": [\"shelf\"],";
  no_storage.replace(no_storage.find(storage_line), storage_line.size(), "");
  ExpectExportError(ParseDomainJson(no_storage, "d.json"), kRecognizedGoal, "in_storage(cracker_box)");
}

void ExpectStateError(const std::string& text, const std::string& part) {
  try {
    ParseStateJson(text, "state.json", OtherKitchen());
    FAIL() << "accepted " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("state.json: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PddlExport, StateFileErrorsNameTheKey) {
  ExpectStateError(R"js({"objects": {}})js", "motive.state/1");
  ExpectStateError(R"js({"format": "motive.state/1", "objects": {"plate": {"region": "shelf"}}})js", "objects.plate");
  ExpectStateError(R"js({"format": "motive.state/1", "objects": {"bowl": {"region": "pantry"}}})js", "pantry");
  ExpectStateError(R"js({"format": "motive.state/1", "objects": {"bowl": {"xy": [5.0, 0.2]}}})js", "off the table");
  ExpectStateError(R"js({"format": "motive.state/1", "objects": {"bowl": {"xy": [0.2]}}})js", "objects.bowl.xy");
  ExpectStateError(R"js({"format": "motive.state/1", "atoms": ["in_storage(bowl)"]})js", "follow from the placements");
  ExpectStateError(R"js({"format": "motive.state/1", "atoms": ["cooked(mug)"]})js", "atoms[0]");
  ExpectStateError(R"js({"format": "motive.state/1", "colour": "red"})js", "unknown key \"colour\"");
}

TEST(PddlExport, RefusesToOverwriteWithoutForce) {
  const Domain kitchen = OtherKitchen();
  const PddlFiles files = MakePddlExport(kitchen, DefaultKitchenState(kitchen), kRecognizedGoal, PddlSource());
  const fs::path dir = testing::MakeTempDir("pddl_force");
  testing::WriteFile(dir / "problem.pddl", "old");
  EXPECT_THROW(WritePddlFiles(dir, files, false), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "domain.pddl"));  // nothing written when one file is refused
  EXPECT_EQ(testing::ReadFile(dir / "problem.pddl"), "old");
  WritePddlFiles(dir, files, true);
  EXPECT_EQ(testing::ReadFile(dir / "problem.pddl"), files.problem_text);
}

}  // namespace
}  // namespace motive
