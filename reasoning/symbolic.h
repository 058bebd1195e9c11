// The symbolic side of goal-based imitation: a STRIPS model of the kitchen's
// operators (FORMATS.md "Operators": move, pour, cook) built from a Domain,
// a parser for the PDDL subset we write, and a small deterministic planner
// (A* over ground STRIPS states), so that a recognized goal can be handed to
// a robot in a different kitchen and checked end to end.
//
// The kitchen model (also written as comments into the exported PDDL):
// - Objects are `item`s; regions are objects too, so that any kitchen's
//   regions fit. Every region has a type named after the set of region
//   predicates that list it (its "signature"): `in_workspace_region`,
//   `on_stove_region`, `unlabeled_region` for a region no predicate lists.
// - `(at ?x ?r)`: item x rests in region r; each region predicate R of the
//   kitchen is a fluent `(R ?x)` that holds exactly when x is at a region R
//   lists. STRIPS has no conditional effects, so there is one move operator
//   per destination signature, `move_to_<signature type>(?x ?from ?to)`,
//   which adds the destination's R fluents and deletes all the others.
// - `pour(?x ?c)`: ingredient x into container c; the container must rest in
//   a workspace region (`in_workspace(c)`) where the kitchen has that
//   predicate, as in the demonstrations where the person pours into the bowl
//   in front of them. Holding x over c is not modelled symbolically. Adds
//   `(in ?x ?c)`, which stays true (FORMATS.md "Atoms").
// - `cook(?x ?c)`: pre `(in ?x ?c)`, `(on_stove ?c)`; adds `(cooked ?x)`. The
//   action stands for waiting cook_seconds. It exists only where the kitchen
//   has an `on_stove` predicate.
#pragma once

#include "reasoning/types.h"

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

/// A PDDL problem or domain that does not parse or does not make sense;
/// the message names the file, the line and what is wrong.
struct PddlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A name with its type, e.g. `?x - item` or `bowl - item`.
struct TypedName {
  std::string name;
  std::string type = "object";

  bool operator==(const TypedName& other) const { return name == other.name && type == other.type; }
};

/// A predicate applied to terms: variables (`?x`) in schemas, objects in
/// ground atoms. Written `(name a b)` in PDDL.
struct Literal {
  std::string predicate;
  std::vector<std::string> terms;
  bool negated = false;

  bool operator==(const Literal& other) const {
    return predicate == other.predicate && terms == other.terms && negated == other.negated;
  }
  bool operator<(const Literal& other) const;
};

struct PredicateSchema {
  std::string name;
  std::vector<TypedName> parameters;
};

/// A STRIPS operator: positive (and, where given, negated) preconditions,
/// add and delete effects.
struct ActionSchema {
  std::string name;
  std::vector<TypedName> parameters;
  std::vector<Literal> preconditions;
  std::vector<Literal> add_effects;
  std::vector<Literal> delete_effects;
  std::string comment;  ///< why the operator looks as it does (written before it in PDDL)
};

/// A lifted STRIPS domain with typing.
struct StripsDomain {
  std::string name;
  std::vector<std::string> requirements = {":strips", ":typing"};
  std::vector<TypedName> types;  ///< each type with its parent ("object" at the root)
  std::vector<PredicateSchema> predicates;
  std::vector<ActionSchema> actions;

  const ActionSchema* FindAction(std::string_view name) const;
  const PredicateSchema* FindPredicate(std::string_view name) const;
  /// Whether `type` is `ancestor` or one of its descendants.
  bool IsSubtype(const std::string& type, const std::string& ancestor) const;
};

/// A STRIPS problem: typed objects, the initial atoms and a conjunctive goal.
struct StripsProblem {
  std::string name;
  std::string domain_name;
  std::vector<TypedName> objects;
  std::vector<Literal> init;  ///< ground, positive
  std::vector<Literal> goal;  ///< ground; negated literals allowed

  const TypedName* FindObject(std::string_view name) const;
};

/// Parses a PDDL domain of the subset we write: (define (domain N)
/// (:requirements ...) (:types ...) (:predicates ...) (:action N :parameters
/// (...) :precondition (and ...) :effect (and ... (not ...)))); comments
/// after ';'. Names are kept as written. `file` names the text in errors.
StripsDomain ParsePddlDomain(const std::string& text, const std::string& file);
/// Parses a PDDL problem: (define (problem N) (:domain D) (:objects ...)
/// (:init ...) (:goal (and ...))), checked against `domain` (known
/// predicates with the right arity and types, known objects).
StripsProblem ParsePddlProblem(const std::string& text, const std::string& file, const StripsDomain& domain);

/// "(pour tomato_soup_can bowl)".
std::string FormatLiteral(const Literal& literal);

/// A ground action: the operator and its arguments, with the ground atoms
/// it needs, adds and deletes.
struct GroundAction {
  std::string name;
  std::vector<std::string> arguments;
  std::vector<Literal> preconditions;
  std::vector<Literal> add_effects;
  std::vector<Literal> delete_effects;

  /// "(move_to_on_stove_region bowl counter hob_1)".
  std::string ToString() const;
};

/// Every ground action of `problem` whose static preconditions (atoms no
/// operator changes) hold initially, in a deterministic order (operators in
/// domain order, arguments in object order). Throws PddlError past
/// `max_ground_actions`.
std::vector<GroundAction> GroundActions(const StripsDomain& domain, const StripsProblem& problem,
                                        int64_t max_ground_actions = 2'000'000);

enum class TaskPlanStatus { kSolved, kUnreachable, kExpansionLimit };
std::string ToString(TaskPlanStatus status);

struct TaskPlannerOptions {
  int64_t max_expansions = 200'000;  ///< states taken off the open list before giving up
};

struct TaskPlanResult {
  TaskPlanStatus status = TaskPlanStatus::kUnreachable;
  std::vector<GroundAction> plan;  ///< shortest plan when solved
  int64_t expansions = 0;
  int64_t generated = 0;
  int64_t ground_actions = 0;
  std::string reason;  ///< one sentence: why there is no plan (empty when solved)
};

/// A* over ground STRIPS states with unit action costs and the admissible,
/// consistent heuristic ⌈unsatisfied goal atoms / most goal atoms one action
/// adds⌉, so the plan is a shortest one. Ties go to the deeper state, then
/// to the state generated first: the same problem gives the same plan.
TaskPlanResult SolveTaskPlan(const StripsDomain& domain, const StripsProblem& problem, const TaskPlannerOptions& options = {});

/// The ground atoms (sorted) after applying `plan` to `problem`'s initial
/// state; throws PddlError naming the first step whose preconditions fail.
std::vector<Literal> SimulatePlan(const StripsProblem& problem, const std::vector<GroundAction>& plan);
/// Whether every goal literal holds in `state` (sorted ground atoms).
bool GoalHolds(const StripsProblem& problem, const std::vector<Literal>& state);

// ------------------------------------------------------------ the kitchen

/// The symbolic state of a kitchen: each object's region (kOffRegions when
/// it rests on the table outside every region) and the latched atoms
/// (in(X,C), cooked(X)) that already hold.
struct KitchenState {
  std::map<std::string, std::string> region_of_object;
  std::vector<std::string> latched_atoms;  ///< atom strings, FORMATS.md "Atoms"
};

/// The region object of items outside every region of the kitchen.
inline constexpr std::string_view kOffRegions = "elsewhere";

/// The STRIPS domain of `domain`'s kitchen (see the top of this file).
/// Throws std::invalid_argument when a region or object name is not a PDDL
/// name, two names collide, or a region is named kOffRegions.
StripsDomain KitchenStripsDomain(const Domain& domain);

/// A problem in `domain`'s kitchen: every object and region, the initial
/// state `state` (every object placed; region fluents derived from the
/// placements) and the conjunctive `goal` (atom strings). Throws
/// std::invalid_argument naming the atom or object that the kitchen cannot
/// express.
StripsProblem KitchenStripsProblem(const Domain& domain, const KitchenState& state,
                                   const std::vector<std::string>& goal, const std::string& problem_name);

/// The PDDL literal of an atom string: "in(x,c)" → (in x c).
Literal AtomToLiteral(std::string_view atom);
/// The atom string of a ground literal: (in x c) → "in(x,c)".
std::string LiteralToAtom(const Literal& literal);

}  // namespace motive
