#include "reasoning/atoms.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace motive {

namespace {

bool IsNameCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

void CheckName(std::string_view part, std::string_view whole) {
  if (part.empty()) {
    throw std::invalid_argument("malformed atom '" + std::string(whole) + "': empty name or argument");
  }
  for (char c : part) {
    if (!IsNameCharacter(c)) {
      throw std::invalid_argument("malformed atom '" + std::string(whole) +
                                  "': unexpected character '" + std::string(1, c) +
                                  "' (atoms are written name(arg) or name(a,b), no spaces)");
    }
  }
}

}  // namespace

Atom ParseAtom(std::string_view text) {
  const size_t open = text.find('(');
  if (open == std::string_view::npos || text.empty() || text.back() != ')') {
    throw std::invalid_argument("malformed atom '" + std::string(text) +
                                "': expected name(arg) or name(a,b)");
  }
  Atom atom;
  const std::string_view name = text.substr(0, open);
  CheckName(name, text);
  atom.name = std::string(name);
  std::string_view inner = text.substr(open + 1, text.size() - open - 2);
  while (true) {
    const size_t comma = inner.find(',');
    const std::string_view arg = inner.substr(0, comma);
    CheckName(arg, text);
    atom.args.emplace_back(arg);
    if (comma == std::string_view::npos) break;
    inner.remove_prefix(comma + 1);
  }
  if (atom.args.size() > 2) {
    throw std::invalid_argument("malformed atom '" + std::string(text) +
                                "': at most two arguments");
  }
  return atom;
}

std::string FormatAtom(const Atom& atom) {
  std::string text = atom.name + "(";
  for (size_t i = 0; i < atom.args.size(); ++i) {
    if (i) text += ",";
    text += atom.args[i];
  }
  return text + ")";
}

std::string MakeAtom(std::string_view name, std::string_view arg) {
  return std::string(name) + "(" + std::string(arg) + ")";
}

std::string MakeAtom(std::string_view name, std::string_view arg1, std::string_view arg2) {
  return std::string(name) + "(" + std::string(arg1) + "," + std::string(arg2) + ")";
}

bool AtomInvolves(std::string_view atom, std::string_view object_name) {
  const Atom parsed = ParseAtom(atom);
  return std::find(parsed.args.begin(), parsed.args.end(), object_name) != parsed.args.end();
}

std::vector<std::string> AtomVocabulary(const Domain& domain) {
  std::vector<std::string> atoms;
  for (const auto& predicate : domain.region_predicates)
    for (const auto& object : domain.objects) atoms.push_back(MakeAtom(predicate.name, object.name));
  for (const auto& ingredient : domain.objects) {
    if (!ingredient.ingredient) continue;
    atoms.push_back(MakeAtom(kCookedPredicate, ingredient.name));
    for (const auto& container : domain.objects)
      if (container.container && container.name != ingredient.name)
        atoms.push_back(MakeAtom(kInPredicate, ingredient.name, container.name));
  }
  return SortedUnique(std::move(atoms));
}

void ValidateAtom(const Domain& domain, std::string_view text) {
  const Atom atom = ParseAtom(text);
  const auto object = [&](const std::string& name) {
    const ObjectModel* model = domain.FindObject(name);
    if (!model) {
      throw std::invalid_argument("atom '" + std::string(text) + "': unknown object '" + name +
                                  "' in domain " + domain.name);
    }
    return model;
  };
  if (domain.FindRegionPredicate(atom.name)) {
    if (atom.args.size() != 1)
      throw std::invalid_argument("atom '" + std::string(text) + "': " + atom.name +
                                  " takes one object");
    object(atom.args[0]);
    return;
  }
  if (atom.name == kCookedPredicate) {
    if (atom.args.size() != 1)
      throw std::invalid_argument("atom '" + std::string(text) + "': cooked takes one object");
    if (!object(atom.args[0])->ingredient)
      throw std::invalid_argument("atom '" + std::string(text) + "': " + atom.args[0] +
                                  " is not an ingredient");
    return;
  }
  if (atom.name == kInPredicate) {
    if (atom.args.size() != 2)
      throw std::invalid_argument("atom '" + std::string(text) +
                                  "': in takes an ingredient and a container");
    if (!object(atom.args[0])->ingredient)
      throw std::invalid_argument("atom '" + std::string(text) + "': " + atom.args[0] +
                                  " is not an ingredient");
    if (!object(atom.args[1])->container || atom.args[0] == atom.args[1])
      throw std::invalid_argument("atom '" + std::string(text) + "': " + atom.args[1] +
                                  " is not a container");
    return;
  }
  throw std::invalid_argument("atom '" + std::string(text) + "': unknown predicate '" + atom.name +
                              "' in domain " + domain.name);
}

bool IsValidAtom(const Domain& domain, std::string_view atom) {
  try {
    ValidateAtom(domain, atom);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

bool IsRegionAtom(const Domain& domain, std::string_view text) {
  const Atom atom = ParseAtom(text);
  return atom.args.size() == 1 && domain.FindRegionPredicate(atom.name) != nullptr;
}

namespace {

/// `operation` (std::set_union and kin) of two sorted lists, as a new list.
template <class Operation>
std::vector<std::string> SetOperation(const std::vector<std::string>& a, const std::vector<std::string>& b,
                                      const Operation& operation) {
  std::vector<std::string> out;
  operation(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace

std::vector<std::string> SortedUnique(std::vector<std::string> atoms) {
  std::sort(atoms.begin(), atoms.end());
  atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
  return atoms;
}

std::vector<std::string> SetUnion(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return SetOperation(a, b, [](auto... range) { return std::set_union(range...); });
}

std::vector<std::string> SetDifference(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return SetOperation(a, b, [](auto... range) { return std::set_difference(range...); });
}

std::vector<std::string> SetIntersection(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return SetOperation(a, b, [](auto... range) { return std::set_intersection(range...); });
}

bool SetContains(const std::vector<std::string>& sorted_atoms, std::string_view atom) {
  return std::binary_search(sorted_atoms.begin(), sorted_atoms.end(), atom,
                            [](const auto& x, const auto& y) {
                              return std::string_view(x) < std::string_view(y);
                            });
}

}  // namespace motive
