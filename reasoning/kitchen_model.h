// The kitchen model of the symbolic side (symbolic.h): a STRIPS domain of
// the kitchen's operators (FORMATS.md "Operators": move, pour, cook) built
// from a Domain, and problems in it from a kitchen's symbolic state and a goal.
//
// The model (also written as comments into the exported PDDL):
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
#pragma once

#include "reasoning/strips.h"
#include "reasoning/types.h"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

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
