#include "reasoning/strips.h"

#include <algorithm>
#include <cctype>
#include <tuple>

namespace motive {
namespace {

/// The item of `items` named `name`, or null.
template <typename T>
const T* FindNamed(const std::vector<T>& items, std::string_view name) {
  for (const auto& item : items)
    if (item.name == name) return &item;
  return nullptr;
}

}  // namespace

bool Literal::operator<(const Literal& other) const {
  return std::tie(predicate, terms, negated) < std::tie(other.predicate, other.terms, other.negated);
}

const ActionSchema* StripsDomain::FindAction(std::string_view action_name) const {
  return FindNamed(actions, action_name);
}

const PredicateSchema* StripsDomain::FindPredicate(std::string_view predicate_name) const {
  return FindNamed(predicates, predicate_name);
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
  return FindNamed(objects, object_name);
}

std::string FormatLiteral(const Literal& literal) {
  std::string out = "(" + literal.predicate;
  for (const auto& term : literal.terms) out += " " + term;
  out += ")";
  return literal.negated ? "(not " + out + ")" : out;
}

namespace pddl {

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool IsPddlName(std::string_view name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

}  // namespace pddl
}  // namespace motive
