// The STRIPS data model of the symbolic side (symbolic.h): typed names,
// literals, lifted operators, domains and problems, as the PDDL parser
// (pddl_parser.h) reads them and the kitchen model (kitchen_model.h) builds
// them; and the name rules they share (namespace motive::pddl).
#pragma once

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

/// "(pour tomato_soup_can bowl)".
std::string FormatLiteral(const Literal& literal);

namespace pddl {

/// `text` in ASCII lower case (PDDL keywords and names ignore case).
std::string Lower(std::string text);

/// Whether `name` is a PDDL name: a letter, then letters, digits, '_' or '-'.
bool IsPddlName(std::string_view name);

/// `items` with `separator` between them.
std::string Join(const std::vector<std::string>& items, const std::string& separator);

}  // namespace pddl
}  // namespace motive
