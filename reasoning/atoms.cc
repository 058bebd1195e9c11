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

/// A character of a message: 'c' when printable ASCII, else its byte value
/// (a newline or half of a UTF-8 sequence must not reach a one-line message).
std::string CharacterName(char c) {
  if (c >= 0x20 && c < 0x7f) return "'" + std::string(1, c) + "'";
  static const char* const kHex = "0123456789ABCDEF";
  const auto byte = static_cast<unsigned char>(c);
  return std::string("byte 0x") + kHex[byte >> 4] + kHex[byte & 0xF];
}

/// Why `part` is not a name of an atom; empty when it is.
std::string NameProblem(std::string_view part) {
  if (part.empty()) return "empty name or argument";
  for (char c : part)
    if (!IsNameCharacter(c))
      return "unexpected character " + CharacterName(c) + " (atoms are written name(arg) or name(a,b), no spaces)";
  return {};
}

/// Parses `text` into `atom`; returns why it does not parse (empty when it does).
std::string ParseInto(std::string_view text, Atom& atom) {
  const size_t open = text.find('(');
  if (open == std::string_view::npos || text.empty() || text.back() != ')')
    return "expected name(arg) or name(a,b)";
  const std::string_view name = text.substr(0, open);
  if (std::string problem = NameProblem(name); !problem.empty()) return problem;
  atom.name = std::string(name);
  atom.args.clear();
  std::string_view inner = text.substr(open + 1, text.size() - open - 2);
  while (true) {
    const size_t comma = inner.find(',');
    const std::string_view arg = inner.substr(0, comma);
    if (std::string problem = NameProblem(arg); !problem.empty()) return problem;
    atom.args.emplace_back(arg);
    if (comma == std::string_view::npos) break;
    inner.remove_prefix(comma + 1);
  }
  if (atom.args.size() > 2) return "at most two arguments";
  return {};
}

/// Why the parsed `atom` is not in the domain's vocabulary; empty when it is.
std::string VocabularyProblem(const Domain& domain, const Atom& atom, std::string_view domain_label) {
  const std::string of = std::string(domain_label);
  const auto arity = [&](const std::string& takes) {
    return atom.name + " takes " + takes + ", not " + std::to_string(atom.args.size()) +
           (atom.args.size() == 1 ? " argument" : " arguments");
  };
  // The first argument that names no object of the domain.
  for (const std::string& arg : atom.args)
    if (!domain.FindObject(arg)) return arg + " is not an object of " + of;
  if (domain.FindRegionPredicate(atom.name)) return atom.args.size() == 1 ? std::string() : arity("one object");
  if (atom.name == kCookedPredicate) {
    if (atom.args.size() != 1) return arity("one ingredient");
    if (!domain.FindObject(atom.args[0])->ingredient) return atom.args[0] + " is not an ingredient in " + of;
    return {};
  }
  if (atom.name == kInPredicate) {
    if (atom.args.size() != 2) return arity("an ingredient and a container");
    if (!domain.FindObject(atom.args[0])->ingredient) return atom.args[0] + " is not an ingredient in " + of;
    if (!domain.FindObject(atom.args[1])->container) return atom.args[1] + " is not a container in " + of;
    if (atom.args[0] == atom.args[1]) return atom.args[0] + " cannot be poured into itself";
    return {};
  }
  std::string predicates;
  for (const auto& predicate : domain.region_predicates) predicates += predicate.name + ", ";
  return atom.name + " is not a predicate of " + of + " (its predicates: " + predicates +
         std::string(kInPredicate) + ", " + std::string(kCookedPredicate) + ")";
}

std::string LabelOf(const Domain& domain) { return domain.name.empty() ? "the domain" : "domain " + domain.name; }

/// `text` for a one-line message: cut after 80 bytes, control characters as \xNN.
std::string Printable(std::string_view text) {
  constexpr size_t kMax = 80;
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (char c : text.substr(0, kMax)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) out += std::string("\\x") + kHex[byte >> 4] + kHex[byte & 0xF];
    else out += c;
  }
  return text.size() > kMax ? out + "..." : out;
}

}  // namespace

Atom ParseAtom(std::string_view text) {
  Atom atom;
  const std::string problem = ParseInto(text, atom);
  if (!problem.empty()) throw std::invalid_argument("malformed atom '" + std::string(text) + "': " + problem);
  return atom;
}

std::string AtomSyntaxProblem(std::string_view text) {
  Atom atom;
  return ParseInto(text, atom);
}

bool IsAtomName(std::string_view name) { return NameProblem(name).empty(); }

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
  const std::string problem = VocabularyProblem(domain, atom, LabelOf(domain));
  if (!problem.empty()) throw std::invalid_argument("atom '" + std::string(text) + "': " + problem);
}

std::string AtomProblem(const Domain& domain, std::string_view text, std::string_view domain_label) {
  Atom atom;
  if (std::string problem = ParseInto(text, atom); !problem.empty()) return "malformed atom: " + problem;
  return VocabularyProblem(domain, atom, domain_label);
}

bool IsValidAtom(const Domain& domain, std::string_view atom) { return AtomProblem(domain, atom, {}).empty(); }

std::string GroundTruthProblem(const Domain& domain, const DemoInfo& info) {
  const std::string label = LabelOf(domain);
  for (const std::string& atom : info.goal)
    if (std::string problem = AtomProblem(domain, atom, label); !problem.empty())
      return "goal atom '" + Printable(atom) + "': " + problem;
  if (!info.blocking_object.empty() && !domain.FindObject(info.blocking_object))
    return "blocking object '" + Printable(info.blocking_object) + "' is not an object of " + label;
  return {};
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
