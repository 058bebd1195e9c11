#include "reasoning/pddl_parser.h"

#include "reasoning/sexpr.h"

#include <algorithm>
#include <functional>
#include <set>
#include <stdexcept>

namespace motive {
namespace {

using pddl::IsPddlName;
using pddl::Lower;
using pddl::SExpr;
using pddl::SExprReader;

bool IsVariable(std::string_view term) { return term.size() > 1 && term[0] == '?' && IsPddlName(term.substr(1)); }

/// A typed list: `a b - t c - u d` (d has type object).
std::vector<TypedName> ReadTypedList(const SExprReader& reader, const std::vector<SExpr>& items, size_t from,
                                     bool variables, const std::string& what) {
  std::vector<TypedName> out;
  size_t pending_from = 0;
  for (size_t i = from; i < items.size(); ++i) {
    const SExpr& item = items[i];
    if (item.is_list) reader.Fail(item.line, what + ": unexpected list (\"either\" types are not supported)");
    if (item.token == "-") {
      if (i + 1 >= items.size() || items[i + 1].is_list)
        reader.Fail(item.line, what + ": '-' must be followed by a type name");
      if (pending_from == out.size()) reader.Fail(item.line, what + ": a type without names before it");
      const std::string type = items[i + 1].token;
      if (!IsPddlName(type)) reader.Fail(item.line, what + ": \"" + type + "\" is not a type name");
      for (size_t k = pending_from; k < out.size(); ++k) out[k].type = type;
      pending_from = out.size();
      ++i;
      continue;
    }
    const bool ok = variables ? IsVariable(item.token) : IsPddlName(item.token);
    if (!ok)
      reader.Fail(item.line, what + ": \"" + item.token + "\" is not a " + (variables ? "variable (?name)" : "name"));
    out.push_back({item.token, "object"});
  }
  return out;
}

Literal ReadAtomicFormula(const SExprReader& reader, const SExpr& expr, const std::string& what) {
  if (!expr.is_list || expr.items.empty() || expr.items[0].is_list)
    reader.Fail(expr.line, what + ": expected (predicate term ...)");
  Literal literal;
  literal.predicate = expr.items[0].token;
  for (size_t i = 1; i < expr.items.size(); ++i) {
    if (expr.items[i].is_list) reader.Fail(expr.items[i].line, what + ": a term may not be a list");
    literal.terms.push_back(expr.items[i].token);
  }
  return literal;
}

Literal ReadLiteral(const SExprReader& reader, const SExpr& expr, const std::string& what, bool allow_negation,
                    const std::string& negation_hint) {
  if (expr.is_list && !expr.items.empty() && expr.items[0].IsToken("not")) {
    if (!allow_negation) reader.Fail(expr.line, what + ": (not ...) " + negation_hint);
    if (expr.items.size() != 2) reader.Fail(expr.line, what + ": (not ...) takes one atom");
    Literal literal = ReadAtomicFormula(reader, expr.items[1], what);
    literal.negated = true;
    return literal;
  }
  if (expr.is_list && !expr.items.empty() && !expr.items[0].is_list) {
    const std::string head = Lower(expr.items[0].token);
    if (head == "or" || head == "imply" || head == "exists" || head == "forall" || head == "when" || head == "=")
      reader.Fail(expr.line, what + ": (" + head + " ...) is outside the STRIPS subset this planner reads");
  }
  return ReadAtomicFormula(reader, expr, what);
}

/// `(and l ...)`, a single literal, or `()`.
std::vector<Literal> ReadConjunction(const SExprReader& reader, const SExpr& expr, const std::string& what,
                                     bool allow_negation, const std::string& negation_hint) {
  std::vector<Literal> out;
  if (expr.is_list && expr.items.empty()) return out;
  if (expr.is_list && expr.items[0].IsToken("and")) {
    for (size_t i = 1; i < expr.items.size(); ++i)
      out.push_back(ReadLiteral(reader, expr.items[i], what, allow_negation, negation_hint));
    return out;
  }
  out.push_back(ReadLiteral(reader, expr, what, allow_negation, negation_hint));
  return out;
}

const SExpr& ExpectDefine(const SExprReader& reader, const SExpr& root, const char* kind) {
  if (!root.is_list || root.items.size() < 2 || !root.items[0].IsToken("define"))
    reader.Fail(root.line, std::string("expected (define (") + kind + " NAME) ...)");
  const SExpr& head = root.items[1];
  if (!head.is_list || head.items.size() != 2 || !head.items[0].IsToken(kind) || head.items[1].is_list)
    reader.Fail(head.line, std::string("expected (") + kind + " NAME) after define");
  return head.items[1];
}

/// Checks a literal's predicate, arity and argument types; `type_of` gives a
/// term's type (throws through `reader` for unknown terms).
void CheckLiteral(const SExprReader& reader, int line, const StripsDomain& domain, const Literal& literal,
                  const std::function<std::string(const std::string&)>& type_of, const std::string& what) {
  const PredicateSchema* predicate = domain.FindPredicate(literal.predicate);
  if (predicate == nullptr) reader.Fail(line, what + ": unknown predicate \"" + literal.predicate + "\"");
  if (predicate->parameters.size() != literal.terms.size())
    reader.Fail(line, what + ": " + FormatLiteral(literal) + " has " + std::to_string(literal.terms.size()) +
                          " arguments; " + predicate->name + " takes " +
                          std::to_string(predicate->parameters.size()));
  for (size_t i = 0; i < literal.terms.size(); ++i) {
    const std::string type = type_of(literal.terms[i]);
    if (!domain.IsSubtype(type, predicate->parameters[i].type))
      reader.Fail(line, what + ": in " + FormatLiteral(literal) + ", " + literal.terms[i] + " is a " + type + ", but " +
                            predicate->name + " expects a " + predicate->parameters[i].type);
  }
}

/// The keyword (lower case) of a section `(:keyword ...)` of a define;
/// `example` is a section of this kind of file, for the error.
std::string SectionKeyword(const SExprReader& reader, const SExpr& section, const char* example) {
  if (!section.is_list || section.items.empty() || section.items[0].is_list)
    reader.Fail(section.line, std::string("expected a section such as ") + example);
  return Lower(section.items[0].token);
}

}  // namespace

StripsDomain ParsePddlDomain(const std::string& text, const std::string& file) {
  SExprReader reader(text, file);
  const SExpr root = reader.ReadDocument();
  StripsDomain domain;
  const SExpr& name = ExpectDefine(reader, root, "domain");
  domain.name = name.token;
  domain.requirements.clear();
  bool negative_preconditions = false;
  std::vector<const SExpr*> action_sections;
  for (size_t i = 2; i < root.items.size(); ++i) {
    const SExpr& section = root.items[i];
    const std::string keyword = SectionKeyword(reader, section, "(:predicates ...)");
    if (keyword == ":requirements") {
      for (size_t k = 1; k < section.items.size(); ++k) {
        const std::string requirement = Lower(section.items[k].token);
        if (requirement != ":strips" && requirement != ":typing" && requirement != ":negative-preconditions")
          reader.Fail(section.items[k].line, "unsupported requirement " + section.items[k].token +
                                                 " (this planner reads :strips, :typing, :negative-preconditions)");
        if (requirement == ":negative-preconditions") negative_preconditions = true;
        domain.requirements.push_back(requirement);
      }
    } else if (keyword == ":types") {
      domain.types = ReadTypedList(reader, section.items, 1, false, "(:types ...)");
    } else if (keyword == ":predicates") {
      for (size_t k = 1; k < section.items.size(); ++k) {
        const SExpr& p = section.items[k];
        if (!p.is_list || p.items.empty() || p.items[0].is_list || !IsPddlName(p.items[0].token))
          reader.Fail(p.line, "(:predicates ...): expected (name ?param - type ...)");
        PredicateSchema predicate;
        predicate.name = p.items[0].token;
        predicate.parameters = ReadTypedList(reader, p.items, 1, true, "predicate " + predicate.name);
        if (domain.FindPredicate(predicate.name))
          reader.Fail(p.line, "predicate " + predicate.name + " is declared twice");
        domain.predicates.push_back(std::move(predicate));
      }
    } else if (keyword == ":action") {
      action_sections.push_back(&section);
    } else {
      reader.Fail(section.line, "unsupported section " + section.items[0].token +
                                    " (this planner reads :requirements, :types, :predicates, :action)");
    }
  }

  // Types: parents that are not declared are children of object; no cycles.
  std::set<std::string> declared = {"object"};
  for (const auto& t : domain.types) {
    if (t.name == "object") reader.Fail(root.line, "(:types ...): object is built in");
    if (!declared.insert(t.name).second) reader.Fail(root.line, "(:types ...): type " + t.name + " is declared twice");
  }
  for (size_t k = 0; k < domain.types.size(); ++k)
    if (!declared.count(domain.types[k].type)) {
      domain.types.push_back({domain.types[k].type, "object"});
      declared.insert(domain.types[k].type);
    }
  for (const auto& t : domain.types) {
    std::string current = t.name;
    for (size_t steps = 0; current != "object"; ++steps) {
      if (steps > domain.types.size())
        reader.Fail(root.line, "(:types ...): type " + t.name + " is its own ancestor");
      current = std::find_if(domain.types.begin(), domain.types.end(),
                             [&](const TypedName& u) { return u.name == current; })->type;
    }
  }
  for (const auto& p : domain.predicates)
    for (const auto& parameter : p.parameters)
      if (!declared.count(parameter.type))
        reader.Fail(root.line, "predicate " + p.name + ": unknown type " + parameter.type);

  const std::string negation_hint = "needs (:requirements ... :negative-preconditions)";
  for (const SExpr* section : action_sections) {
    const auto& items = section->items;
    if (items.size() < 2 || items[1].is_list || !IsPddlName(items[1].token))
      reader.Fail(section->line, "(:action NAME ...): missing action name");
    ActionSchema action;
    action.name = items[1].token;
    if (domain.FindAction(action.name)) reader.Fail(section->line, "action " + action.name + " is defined twice");
    const std::string what = "action " + action.name;
    int precondition_line = section->line, effect_line = section->line;
    for (size_t k = 2; k < items.size(); k += 2) {
      if (items[k].is_list || k + 1 >= items.size())
        reader.Fail(items[k].line, what + ": expected :parameters, :precondition or :effect followed by a list");
      const std::string key = Lower(items[k].token);
      const SExpr& value = items[k + 1];
      if (!value.is_list) reader.Fail(value.line, what + ": " + key + " must be followed by a list");
      if (key == ":parameters") {
        action.parameters = ReadTypedList(reader, value.items, 0, true, what + " :parameters");
      } else if (key == ":precondition") {
        action.preconditions = ReadConjunction(reader, value, what + " :precondition", negative_preconditions,
                                               negation_hint);
        precondition_line = value.line;
      } else if (key == ":effect") {
        for (Literal& literal : ReadConjunction(reader, value, what + " :effect", true, ""))
          (literal.negated ? action.delete_effects : action.add_effects).push_back(literal);
        for (Literal& literal : action.delete_effects) literal.negated = false;
        effect_line = value.line;
      } else {
        reader.Fail(items[k].line, what + ": unsupported key " + items[k].token);
      }
    }
    std::set<std::string> names;
    for (const auto& parameter : action.parameters) {
      if (!declared.count(parameter.type))
        reader.Fail(section->line, what + ": parameter " + parameter.name + " has unknown type " + parameter.type);
      if (!names.insert(parameter.name).second)
        reader.Fail(section->line, what + ": parameter " + parameter.name + " is declared twice");
    }
    const auto type_of = [&](const std::string& term) {
      for (const auto& parameter : action.parameters)
        if (parameter.name == term) return parameter.type;
      reader.Fail(section->line, what + ": \"" + term + "\" is not one of its parameters");
    };
    for (const auto& literal : action.preconditions)
      CheckLiteral(reader, precondition_line, domain, literal, type_of, what + " :precondition");
    for (const auto* effects : {&action.add_effects, &action.delete_effects})
      for (const auto& literal : *effects) CheckLiteral(reader, effect_line, domain, literal, type_of, what + " :effect");
    domain.actions.push_back(std::move(action));
  }
  if (domain.actions.empty()) reader.Fail(root.line, "domain " + domain.name + " has no (:action ...)");
  return domain;
}

StripsProblem ParsePddlProblem(const std::string& text, const std::string& file, const StripsDomain& domain) {
  SExprReader reader(text, file);
  const SExpr root = reader.ReadDocument();
  StripsProblem problem;
  problem.name = ExpectDefine(reader, root, "problem").token;
  const bool negative_goals = std::find(domain.requirements.begin(), domain.requirements.end(),
                                        ":negative-preconditions") != domain.requirements.end();
  const SExpr* init_section = nullptr;
  const SExpr* goal_section = nullptr;
  for (size_t i = 2; i < root.items.size(); ++i) {
    const SExpr& section = root.items[i];
    const std::string keyword = SectionKeyword(reader, section, "(:objects ...)");
    if (keyword == ":domain") {
      if (section.items.size() != 2 || section.items[1].is_list) reader.Fail(section.line, "expected (:domain NAME)");
      problem.domain_name = section.items[1].token;
      if (Lower(problem.domain_name) != Lower(domain.name))
        reader.Fail(section.line, "the problem is for domain " + problem.domain_name + ", not " + domain.name);
    } else if (keyword == ":objects") {
      problem.objects = ReadTypedList(reader, section.items, 1, false, "(:objects ...)");
      std::set<std::string> names;
      for (const auto& object : problem.objects) {
        if (!names.insert(object.name).second)
          reader.Fail(section.line, "(:objects ...): " + object.name + " is declared twice");
        const bool known_type = object.type == "object" ||
                                std::any_of(domain.types.begin(), domain.types.end(),
                                            [&](const TypedName& t) { return t.name == object.type; });
        if (!known_type) reader.Fail(section.line, "(:objects ...): " + object.name + " has unknown type " + object.type);
      }
    } else if (keyword == ":init") {
      init_section = &section;
    } else if (keyword == ":goal") {
      if (section.items.size() != 2) reader.Fail(section.line, "expected (:goal (and ...))");
      goal_section = &section;
    } else {
      reader.Fail(section.line, "unsupported section " + section.items[0].token +
                                    " (this planner reads :domain, :objects, :init, :goal)");
    }
  }
  if (problem.domain_name.empty()) reader.Fail(root.line, "missing (:domain NAME)");
  if (goal_section == nullptr) reader.Fail(root.line, "missing (:goal ...)");
  const auto type_of = [&](const std::string& term) -> std::string {
    const TypedName* object = problem.FindObject(term);
    if (object == nullptr) reader.Fail(root.line, "unknown object \"" + term + "\" (not in :objects)");
    return object->type;
  };
  if (init_section != nullptr) {
    std::set<Literal> seen;
    for (size_t k = 1; k < init_section->items.size(); ++k) {
      const SExpr& item = init_section->items[k];
      Literal literal = ReadLiteral(reader, item, "(:init ...)", false, "is not allowed: the initial state lists true atoms");
      CheckLiteral(reader, item.line, domain, literal,
                   [&](const std::string& term) {
                     if (!problem.FindObject(term))
                       reader.Fail(item.line, "(:init ...): unknown object \"" + term + "\" (not in :objects)");
                     return problem.FindObject(term)->type;
                   },
                   "(:init ...)");
      if (seen.insert(literal).second) problem.init.push_back(std::move(literal));
    }
  }
  const SExpr& goal = goal_section->items[1];
  problem.goal = ReadConjunction(reader, goal, "(:goal ...)", negative_goals,
                                 "needs (:requirements ... :negative-preconditions) in the domain");
  for (const auto& literal : problem.goal) {
    CheckLiteral(reader, goal.line, domain, literal,
                 [&](const std::string& term) {
                   if (!problem.FindObject(term))
                     reader.Fail(goal.line, "(:goal ...): unknown object \"" + term + "\" in " + FormatLiteral(literal));
                   return type_of(term);
                 },
                 "(:goal ...)");
  }
  return problem;
}

}  // namespace motive
