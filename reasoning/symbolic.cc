#include "reasoning/symbolic.h"

#include "reasoning/atoms.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <queue>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace motive {
namespace {

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// ------------------------------------------------------------ S-expressions

struct SExpr {
  bool is_list = false;
  std::string token;  ///< for an atom
  std::vector<SExpr> items;
  int line = 1;

  bool IsToken(std::string_view keyword) const { return !is_list && Lower(token) == keyword; }
};

class SExprReader {
 public:
  SExprReader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  SExpr ReadDocument() {
    SkipSpace();
    if (at_ >= text_.size()) Fail(line_, "empty file: expected (define ...)");
    SExpr root = Read();
    SkipSpace();
    if (at_ < text_.size()) Fail(line_, "unexpected text after the closing parenthesis of (define ...)");
    return root;
  }

  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw PddlError(file_ + ": line " + std::to_string(line) + ": " + what);
  }

 private:
  void SkipSpace() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        ++line_;
        ++at_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++at_;
      } else if (c == ';') {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else {
        return;
      }
    }
  }

  SExpr Read() {
    SkipSpace();
    SExpr expr;
    expr.line = line_;
    if (at_ >= text_.size()) Fail(line_, "unexpected end of file (a parenthesis is not closed)");
    const char c = text_[at_];
    if (c == ')') Fail(line_, "unexpected ')'");
    if (c == '(') {
      ++at_;
      expr.is_list = true;
      for (;;) {
        SkipSpace();
        if (at_ >= text_.size())
          Fail(expr.line, "the parenthesis opened here is never closed");
        if (text_[at_] == ')') {
          ++at_;
          return expr;
        }
        expr.items.push_back(Read());
      }
    }
    while (at_ < text_.size()) {
      const char d = text_[at_];
      if (d == '(' || d == ')' || d == ';' || std::isspace(static_cast<unsigned char>(d))) break;
      expr.token.push_back(d);
      ++at_;
    }
    return expr;
  }

  const std::string& text_;
  const std::string& file_;
  size_t at_ = 0;
  int line_ = 1;
};

bool IsPddlName(std::string_view name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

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

// ------------------------------------------------------------ ground atoms

using Bits = std::vector<uint64_t>;

struct BitsHash {
  size_t operator()(const Bits& bits) const {
    uint64_t hash = 1469598103934665603ull;
    for (uint64_t word : bits) {
      hash ^= word;
      hash *= 1099511628211ull;
      hash ^= hash >> 29;
    }
    return static_cast<size_t>(hash);
  }
};

bool Test(const Bits& bits, int index) { return (bits[static_cast<size_t>(index) / 64] >> (index % 64)) & 1u; }
void Set(Bits& bits, int index, bool value) {
  const uint64_t mask = uint64_t{1} << (index % 64);
  if (value)
    bits[static_cast<size_t>(index) / 64] |= mask;
  else
    bits[static_cast<size_t>(index) / 64] &= ~mask;
}

class AtomIndex {
 public:
  int Id(const Literal& literal) {
    Literal positive = literal;
    positive.negated = false;
    const auto [it, inserted] = ids_.emplace(std::move(positive), static_cast<int>(ids_.size()));
    return it->second;
  }
  int size() const { return static_cast<int>(ids_.size()); }

 private:
  std::map<Literal, int> ids_;
};

struct CompiledAction {
  std::vector<int> positive_pre, negative_pre, add, del;
};

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

}  // namespace

// ------------------------------------------------------------ data types

bool Literal::operator<(const Literal& other) const {
  return std::tie(predicate, terms, negated) < std::tie(other.predicate, other.terms, other.negated);
}

const ActionSchema* StripsDomain::FindAction(std::string_view action_name) const {
  for (const auto& a : actions)
    if (a.name == action_name) return &a;
  return nullptr;
}

const PredicateSchema* StripsDomain::FindPredicate(std::string_view predicate_name) const {
  for (const auto& p : predicates)
    if (p.name == predicate_name) return &p;
  return nullptr;
}

bool StripsDomain::IsSubtype(const std::string& type, const std::string& ancestor) const {
  std::string current = type;
  for (size_t steps = 0; steps <= types.size() + 1; ++steps) {
    if (current == ancestor) return true;
    if (current == "object") return false;
    const auto it = std::find_if(types.begin(), types.end(), [&](const TypedName& t) { return t.name == current; });
    if (it == types.end()) return false;
    current = it->type;
  }
  return false;  // a cycle; the parser refuses those
}

const TypedName* StripsProblem::FindObject(std::string_view object_name) const {
  for (const auto& o : objects)
    if (o.name == object_name) return &o;
  return nullptr;
}

std::string FormatLiteral(const Literal& literal) {
  std::string out = "(" + literal.predicate;
  for (const auto& term : literal.terms) out += " " + term;
  out += ")";
  return literal.negated ? "(not " + out + ")" : out;
}

std::string GroundAction::ToString() const {
  std::string out = "(" + name;
  for (const auto& a : arguments) out += " " + a;
  return out + ")";
}

std::string ToString(TaskPlanStatus status) {
  switch (status) {
    case TaskPlanStatus::kSolved: return "solved";
    case TaskPlanStatus::kUnreachable: return "unreachable";
    case TaskPlanStatus::kExpansionLimit: return "expansion limit";
  }
  return "unknown";
}

// ------------------------------------------------------------ parsing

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
    if (!section.is_list || section.items.empty() || section.items[0].is_list)
      reader.Fail(section.line, "expected a section such as (:predicates ...)");
    const std::string keyword = Lower(section.items[0].token);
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
    if (!section.is_list || section.items.empty() || section.items[0].is_list)
      reader.Fail(section.line, "expected a section such as (:objects ...)");
    const std::string keyword = Lower(section.items[0].token);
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

// ------------------------------------------------------------ grounding

std::vector<GroundAction> GroundActions(const StripsDomain& domain, const StripsProblem& problem,
                                        int64_t max_ground_actions) {
  std::set<std::string> changed;
  for (const auto& action : domain.actions) {
    for (const auto& l : action.add_effects) changed.insert(l.predicate);
    for (const auto& l : action.delete_effects) changed.insert(l.predicate);
  }
  const std::set<Literal> init(problem.init.begin(), problem.init.end());
  std::vector<GroundAction> out;
  for (const auto& action : domain.actions) {
    const size_t n = action.parameters.size();
    std::vector<std::vector<std::string>> candidates(n);
    for (size_t i = 0; i < n; ++i)
      for (const auto& object : problem.objects)
        if (domain.IsSubtype(object.type, action.parameters[i].type)) candidates[i].push_back(object.name);
    // Static preconditions are checked as soon as their last variable is bound.
    std::vector<std::vector<const Literal*>> static_checks(n + 1);
    std::map<std::string, size_t> position;
    for (size_t i = 0; i < n; ++i) position[action.parameters[i].name] = i;
    for (const auto& l : action.preconditions) {
      if (changed.count(l.predicate)) continue;
      size_t last = 0;
      for (const auto& term : l.terms) last = std::max(last, position.at(term) + 1);
      static_checks[last].push_back(&l);
    }
    std::vector<std::string> binding(n);
    const auto substitute = [&](const Literal& l) {
      Literal ground = l;
      for (auto& term : ground.terms) term = binding[position.at(term)];
      return ground;
    };
    const auto statics_hold = [&](size_t level) {
      for (const Literal* l : static_checks[level]) {
        Literal ground = substitute(*l);
        const bool negated = ground.negated;
        ground.negated = false;
        if (init.count(ground) == (negated ? 1u : 0u)) return false;
      }
      return true;
    };
    std::function<void(size_t)> bind = [&](size_t i) {
      if (i == n) {
        GroundAction ground;
        ground.name = action.name;
        ground.arguments = binding;
        for (const auto& l : action.preconditions) ground.preconditions.push_back(substitute(l));
        for (const auto& l : action.add_effects) ground.add_effects.push_back(substitute(l));
        for (const auto& l : action.delete_effects) ground.delete_effects.push_back(substitute(l));
        out.push_back(std::move(ground));
        if (static_cast<int64_t>(out.size()) > max_ground_actions)
          throw PddlError("the problem has more than " + std::to_string(max_ground_actions) +
                          " ground actions; it is too large for this planner");
        return;
      }
      for (const auto& object : candidates[i]) {
        binding[i] = object;
        if (statics_hold(i + 1)) bind(i + 1);
      }
    };
    if (statics_hold(0)) bind(0);
  }
  return out;
}

// ------------------------------------------------------------ search

TaskPlanResult SolveTaskPlan(const StripsDomain& domain, const StripsProblem& problem, const TaskPlannerOptions& options) {
  TaskPlanResult result;
  const std::vector<GroundAction> actions = GroundActions(domain, problem);
  result.ground_actions = static_cast<int64_t>(actions.size());

  AtomIndex index;
  std::vector<int> init_ids;
  for (const auto& l : problem.init) init_ids.push_back(index.Id(l));
  std::vector<int> goal_positive, goal_negative;
  for (const auto& l : problem.goal) (l.negated ? goal_negative : goal_positive).push_back(index.Id(l));
  std::vector<CompiledAction> compiled(actions.size());
  for (size_t a = 0; a < actions.size(); ++a) {
    for (const auto& l : actions[a].preconditions) (l.negated ? compiled[a].negative_pre : compiled[a].positive_pre).push_back(index.Id(l));
    for (const auto& l : actions[a].add_effects) compiled[a].add.push_back(index.Id(l));
    for (const auto& l : actions[a].delete_effects) compiled[a].del.push_back(index.Id(l));
  }
  const size_t words = static_cast<size_t>(index.size()) / 64 + 1;
  Bits start(words, 0);
  for (int id : init_ids) Set(start, id, true);

  const auto unsatisfied = [&](const Bits& state) {
    int count = 0;
    for (int id : goal_positive) count += Test(state, id) ? 0 : 1;
    for (int id : goal_negative) count += Test(state, id) ? 1 : 0;
    return count;
  };

  // A goal atom that is false now and that no action can change is a reason
  // worth naming, rather than a search that exhausts the state space.
  std::set<int> added, deleted;
  for (const auto& c : compiled) {
    added.insert(c.add.begin(), c.add.end());
    deleted.insert(c.del.begin(), c.del.end());
  }
  std::vector<std::string> impossible;
  for (const auto& l : problem.goal) {
    const int id = index.Id(l);
    if (!l.negated && !Test(start, id) && !added.count(id)) impossible.push_back(FormatLiteral(l));
    if (l.negated && Test(start, id) && !deleted.count(id)) impossible.push_back(FormatLiteral(l));
  }
  if (!impossible.empty()) {
    result.status = TaskPlanStatus::kUnreachable;
    result.reason = "no action can achieve " + Join(impossible, ", ") + " and " +
                    (impossible.size() == 1 ? "it does" : "they do") + " not hold initially";
    return result;
  }

  // The most goal literals a single action can achieve: dividing by it keeps
  // the count of unsatisfied goal literals admissible and consistent.
  int most_per_action = 1;
  {
    const std::set<int> positive(goal_positive.begin(), goal_positive.end());
    const std::set<int> negative(goal_negative.begin(), goal_negative.end());
    for (const auto& c : compiled) {
      int achieved = 0;
      for (int id : c.add) achieved += positive.count(id) ? 1 : 0;
      for (int id : c.del) achieved += negative.count(id) ? 1 : 0;
      most_per_action = std::max(most_per_action, achieved);
    }
  }
  const auto heuristic = [&](const Bits& state) { return (unsatisfied(state) + most_per_action - 1) / most_per_action; };

  struct Node {
    Bits state;
    int64_t parent = -1;
    int action = -1;
    int g = 0;
  };
  std::vector<Node> nodes;
  std::unordered_map<Bits, int64_t, BitsHash> best;  // state → node with the lowest g so far
  std::unordered_set<Bits, BitsHash> closed;
  using Entry = std::tuple<int, int, int64_t>;  // f, −g (deeper first), node index (generated first)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  nodes.push_back({start, -1, -1, 0});
  best.emplace(start, 0);
  open.emplace(heuristic(start), 0, 0);
  result.generated = 1;

  while (!open.empty()) {
    const auto [f, negative_g, node_index] = open.top();
    open.pop();
    (void)f;
    (void)negative_g;
    const Bits state = nodes[static_cast<size_t>(node_index)].state;
    if (closed.count(state)) continue;
    if (best.at(state) != node_index) continue;  // a shorter way here was found later
    closed.insert(state);
    const int g = nodes[static_cast<size_t>(node_index)].g;
    if (unsatisfied(state) == 0) {
      for (int64_t at = node_index; nodes[static_cast<size_t>(at)].parent >= 0; at = nodes[static_cast<size_t>(at)].parent)
        result.plan.push_back(actions[static_cast<size_t>(nodes[static_cast<size_t>(at)].action)]);
      std::reverse(result.plan.begin(), result.plan.end());
      result.status = TaskPlanStatus::kSolved;
      return result;
    }
    if (result.expansions >= options.max_expansions) {
      result.status = TaskPlanStatus::kExpansionLimit;
      result.reason = "stopped after " + std::to_string(result.expansions) +
                      " expansions without reaching the goal (raise --max-expansions)";
      return result;
    }
    ++result.expansions;
    for (size_t a = 0; a < compiled.size(); ++a) {
      const CompiledAction& c = compiled[a];
      bool applicable = true;
      for (int id : c.positive_pre) applicable = applicable && Test(state, id);
      for (int id : c.negative_pre) applicable = applicable && !Test(state, id);
      if (!applicable) continue;
      Bits next = state;
      for (int id : c.del) Set(next, id, false);
      for (int id : c.add) Set(next, id, true);
      if (next == state || closed.count(next)) continue;
      const auto it = best.find(next);
      if (it != best.end() && nodes[static_cast<size_t>(it->second)].g <= g + 1) continue;
      nodes.push_back({next, node_index, static_cast<int>(a), g + 1});
      const int64_t next_index = static_cast<int64_t>(nodes.size()) - 1;
      best[next] = next_index;
      open.emplace(g + 1 + heuristic(next), -(g + 1), next_index);
      ++result.generated;
    }
  }
  result.status = TaskPlanStatus::kUnreachable;
  result.reason = "all " + std::to_string(closed.size()) + " reachable states were searched; none satisfies the goal";
  return result;
}

std::vector<Literal> SimulatePlan(const StripsProblem& problem, const std::vector<GroundAction>& plan) {
  std::set<Literal> state(problem.init.begin(), problem.init.end());
  for (size_t step = 0; step < plan.size(); ++step) {
    const GroundAction& action = plan[step];
    for (const auto& l : action.preconditions) {
      Literal positive = l;
      positive.negated = false;
      if (state.count(positive) == (l.negated ? 1u : 0u))
        throw PddlError("step " + std::to_string(step + 1) + " " + action.ToString() + ": precondition " +
                        FormatLiteral(l) + " does not hold");
    }
    for (const auto& l : action.delete_effects) state.erase(l);
    for (const auto& l : action.add_effects) state.insert(l);
  }
  return {state.begin(), state.end()};
}

bool GoalHolds(const StripsProblem& problem, const std::vector<Literal>& state) {
  for (const auto& l : problem.goal) {
    Literal positive = l;
    positive.negated = false;
    if (std::binary_search(state.begin(), state.end(), positive) == l.negated) return false;
  }
  return true;
}

// ------------------------------------------------------------ the kitchen

Literal AtomToLiteral(std::string_view text) {
  const Atom atom = ParseAtom(text);
  return {atom.name, atom.args, false};
}

std::string LiteralToAtom(const Literal& literal) {
  return FormatAtom(Atom{literal.predicate, literal.terms});
}

namespace {

constexpr const char* kItemType = "item";
constexpr const char* kRegionType = "region";
constexpr const char* kUnlabeledRegionType = "unlabeled_region";

/// The region predicates that list `region`, sorted.
std::vector<std::string> Signature(const Domain& domain, const std::string& region) {
  std::vector<std::string> names;
  for (const auto& predicate : domain.region_predicates)
    if (std::find(predicate.regions.begin(), predicate.regions.end(), region) != predicate.regions.end())
      names.push_back(predicate.name);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string SignatureType(const std::vector<std::string>& signature) {
  return signature.empty() ? kUnlabeledRegionType : Join(signature, "_and_") + "_region";
}

void CheckKitchenNames(const Domain& domain) {
  std::map<std::string, std::string> objects;  // lower-case name → what it is
  const auto add = [&](const std::string& name, const std::string& what) {
    if (!IsPddlName(name))
      throw std::invalid_argument(what + " \"" + name +
                                  "\" is not a PDDL name (a letter, then letters, digits, '_' or '-')");
    const auto [it, inserted] = objects.emplace(Lower(name), what + " \"" + name + "\"");
    if (!inserted)
      throw std::invalid_argument(what + " \"" + name + "\" has the same PDDL name as " + it->second +
                                  " (PDDL names ignore case)");
  };
  add(std::string(kOffRegions), "the region of items outside every region");
  for (const auto& object : domain.objects) add(object.name, "object");
  for (const auto& region : domain.regions) {
    if (region.name == kOffRegions)
      throw std::invalid_argument("region \"" + region.name + "\": the name is reserved for items outside every region");
    add(region.name, "region");
  }
  std::set<std::string> predicates = {"at", "ingredient", "container", std::string(kInPredicate),
                                      std::string(kCookedPredicate)};
  for (const auto& predicate : domain.region_predicates) {
    if (!IsPddlName(predicate.name))
      throw std::invalid_argument("region predicate \"" + predicate.name + "\" is not a PDDL name");
    if (!predicates.insert(Lower(predicate.name)).second)
      throw std::invalid_argument("region predicate \"" + predicate.name +
                                  "\" has the name of another predicate of the kitchen model");
  }
}

}  // namespace

StripsDomain KitchenStripsDomain(const Domain& domain) {
  CheckKitchenNames(domain);
  StripsDomain strips;
  strips.name = domain.name.empty() ? "kitchen" : domain.name;
  if (!IsPddlName(strips.name)) throw std::invalid_argument("domain name \"" + strips.name + "\" is not a PDDL name");
  strips.types = {{kItemType, "object"}, {kRegionType, "object"}};
  std::vector<std::vector<std::string>> signatures = {{}};  // unlabeled first: also the type of kOffRegions
  for (const auto& region : domain.regions) {
    const auto signature = Signature(domain, region.name);
    if (std::find(signatures.begin(), signatures.end(), signature) == signatures.end()) signatures.push_back(signature);
  }
  std::set<std::string> type_names = {kItemType, kRegionType, "object"};
  for (const auto& signature : signatures) {
    const std::string type = SignatureType(signature);
    if (!type_names.insert(type).second)
      throw std::invalid_argument("region type " + type + " is made twice from the region predicates");
    strips.types.push_back({type, kRegionType});
  }

  strips.predicates = {{"at", {{"?x", kItemType}, {"?r", kRegionType}}},
                       {"ingredient", {{"?x", kItemType}}},
                       {"container", {{"?x", kItemType}}},
                       {std::string(kInPredicate), {{"?x", kItemType}, {"?c", kItemType}}},
                       {std::string(kCookedPredicate), {{"?x", kItemType}}}};
  std::vector<std::string> region_predicates;
  for (const auto& predicate : domain.region_predicates) region_predicates.push_back(predicate.name);
  std::sort(region_predicates.begin(), region_predicates.end());
  for (const auto& name : region_predicates) strips.predicates.push_back({name, {{"?x", kItemType}}});

  for (const auto& signature : signatures) {
    const std::string type = SignatureType(signature);
    ActionSchema move;
    move.name = "move_to_" + type;
    move.parameters = {{"?x", kItemType}, {"?from", kRegionType}, {"?to", type}};
    move.preconditions = {{"at", {"?x", "?from"}}};
    move.add_effects = {{"at", {"?x", "?to"}}};
    move.delete_effects = {{"at", {"?x", "?from"}}};
    for (const auto& name : region_predicates) {
      const bool holds = std::find(signature.begin(), signature.end(), name) != signature.end();
      (holds ? move.add_effects : move.delete_effects).push_back({name, {"?x"}});
    }
    move.comment = signature.empty()
                       ? "move(X, from, to) onto a region no region predicate lists (or outside every region)"
                       : "move(X, from, to) into a region where " + Join(signature, " and ") +
                             " holds; the other region predicates stop holding";
    strips.actions.push_back(std::move(move));
  }

  ActionSchema pour;
  pour.name = "pour";
  pour.parameters = {{"?x", kItemType}, {"?c", kItemType}};
  pour.preconditions = {{"ingredient", {"?x"}}, {"container", {"?c"}}};
  const bool has_workspace = domain.FindRegionPredicate("in_workspace") != nullptr;
  if (has_workspace) pour.preconditions.push_back({"in_workspace", {"?c"}});
  pour.add_effects = {{std::string(kInPredicate), {"?x", "?c"}}};
  pour.comment = has_workspace ? "pour(X, C): ingredient X held over container C resting in the workspace; in(X,C) stays true"
                               : "pour(X, C): ingredient X held over container C; in(X,C) stays true";
  strips.actions.push_back(std::move(pour));

  if (domain.FindRegionPredicate(kOnStovePredicate) != nullptr) {
    ActionSchema cook;
    cook.name = "cook";
    cook.parameters = {{"?x", kItemType}, {"?c", kItemType}};
    cook.preconditions = {{std::string(kInPredicate), {"?x", "?c"}}, {std::string(kOnStovePredicate), {"?c"}}};
    cook.add_effects = {{std::string(kCookedPredicate), {"?x"}}};
    cook.comment = "cook(X, C): X in container C on a stove for the cooking time";
    strips.actions.push_back(std::move(cook));
  }
  return strips;
}

StripsProblem KitchenStripsProblem(const Domain& domain, const KitchenState& state,
                                   const std::vector<std::string>& goal, const std::string& problem_name) {
  CheckKitchenNames(domain);
  const std::string kitchen = domain.name.empty() ? "the kitchen" : "kitchen " + domain.name;
  for (const auto& atom : goal) {
    try {
      ValidateAtom(domain, atom);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("goal atom " + atom + " cannot be expressed in " + kitchen + ": " + e.what());
    }
    if (ParseAtom(atom).name == kCookedPredicate && domain.FindRegionPredicate(kOnStovePredicate) == nullptr)
      throw std::invalid_argument("goal atom " + atom + " cannot be expressed in " + kitchen +
                                  ": it has no on_stove region predicate, so nothing can be cooked");
  }
  for (const auto& [object, region] : state.region_of_object) {
    if (domain.FindObject(object) == nullptr)
      throw std::invalid_argument("state: unknown object \"" + object + "\" (not in " + kitchen + ")");
    if (region != kOffRegions && domain.FindRegion(region) == nullptr)
      throw std::invalid_argument("state: " + object + " is placed in unknown region \"" + region + "\"");
  }
  for (const auto& atom : state.latched_atoms) {
    try {
      ValidateAtom(domain, atom);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("state: atom " + atom + ": " + e.what());
    }
    const std::string name = ParseAtom(atom).name;
    if (name != kInPredicate && name != kCookedPredicate)
      throw std::invalid_argument("state: atom " + atom +
                                  " is not in(X,C) or cooked(X); region atoms follow from the placements");
  }

  StripsProblem problem;
  problem.name = problem_name;
  problem.domain_name = domain.name.empty() ? "kitchen" : domain.name;
  bool off_regions = false;
  for (const auto& object : domain.objects) {
    const auto it = state.region_of_object.find(object.name);
    if (it == state.region_of_object.end()) throw std::invalid_argument("state: " + object.name + " is not placed");
    off_regions = off_regions || it->second == kOffRegions;
    problem.objects.push_back({object.name, kItemType});
  }
  for (const auto& region : domain.regions)
    problem.objects.push_back({region.name, SignatureType(Signature(domain, region.name))});
  if (off_regions) problem.objects.push_back({std::string(kOffRegions), kUnlabeledRegionType});

  for (const auto& object : domain.objects) {
    if (object.ingredient) problem.init.push_back({"ingredient", {object.name}});
    if (object.container) problem.init.push_back({"container", {object.name}});
  }
  for (const auto& object : domain.objects) {
    const std::string& region = state.region_of_object.at(object.name);
    problem.init.push_back({"at", {object.name, region}});
    if (region == kOffRegions) continue;
    for (const auto& predicate : Signature(domain, region)) problem.init.push_back({predicate, {object.name}});
  }
  for (const auto& atom : SortedUnique(state.latched_atoms)) problem.init.push_back(AtomToLiteral(atom));
  for (const auto& atom : SortedUnique(goal)) problem.goal.push_back(AtomToLiteral(atom));
  return problem;
}

}  // namespace motive
