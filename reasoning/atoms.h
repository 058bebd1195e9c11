// Atoms of the predicate vocabulary (FORMATS.md "Atoms"): `name(arg)` or
// `name(arg1,arg2)`, no spaces, object names from the domain. Goals and task
// predicates are sorted, duplicate-free vectors of atom strings.
#pragma once

#include "reasoning/types.h"

#include <string>
#include <string_view>
#include <vector>

namespace motive {

/// A parsed atom: predicate name and arguments.
struct Atom {
  std::string name;
  std::vector<std::string> args;

  bool operator==(const Atom& other) const { return name == other.name && args == other.args; }
};

/// Parses "name(arg)" or "name(a,b)"; throws std::invalid_argument with the
/// offending text on anything else (spaces, empty parts, missing parenthesis).
Atom ParseAtom(std::string_view text);
/// Why `text` does not parse as an atom, without repeating it (e.g. "expected
/// name(arg) or name(a,b)"); empty when it parses.
std::string AtomSyntaxProblem(std::string_view text);
/// Whether `name` may be a predicate name or an argument of an atom: not
/// empty, only letters, digits, '_', '-' and '.'.
bool IsAtomName(std::string_view name);
/// The text form of `atom`, e.g. "in(tomato_soup_can,bowl)".
std::string FormatAtom(const Atom& atom);
std::string MakeAtom(std::string_view name, std::string_view arg);
std::string MakeAtom(std::string_view name, std::string_view arg1, std::string_view arg2);

/// Whether `object_name` is one of the atom's arguments.
bool AtomInvolves(std::string_view atom, std::string_view object_name);

inline constexpr std::string_view kInPredicate = "in";
inline constexpr std::string_view kCookedPredicate = "cooked";
inline constexpr std::string_view kOnStovePredicate = "on_stove";

/// Every atom the domain can form, sorted: R(X) for each region predicate
/// and object, in(X,C) for ingredient X and container C, cooked(X) for each
/// ingredient X.
std::vector<std::string> AtomVocabulary(const Domain& domain);
/// Whether `atom` parses and belongs to the domain's vocabulary.
bool IsValidAtom(const Domain& domain, std::string_view atom);
/// Throws std::invalid_argument saying why `atom` is not in the vocabulary,
/// e.g. "atom 'in_storage(spoon)': spoon is not an object of domain kitchen".
void ValidateAtom(const Domain& domain, std::string_view atom);
/// Why `atom` is not in the domain's vocabulary, without repeating the atom,
/// with `domain_label` naming the domain (e.g. "domain.json"): "malformed
/// atom: expected name(arg) or name(a,b)", "toaster is not an object of
/// domain.json", "bowl is not an ingredient in domain.json", ...; empty when
/// it is in the vocabulary.
std::string AtomProblem(const Domain& domain, std::string_view atom, std::string_view domain_label);
/// Why a demo's ground truth does not belong to the domain: the first goal
/// atom outside its vocabulary or a blocking object it does not have, e.g.
/// "goal atom 'in_storage(toaster)': toaster is not an object of domain
/// kitchen"; empty when it belongs (an empty blocking object is none).
std::string GroundTruthProblem(const Domain& domain, const DemoInfo& info);
/// Whether `atom` is a region predicate R(X) of the domain (a spatial goal).
bool IsRegionAtom(const Domain& domain, std::string_view atom);

/// Sorts and removes duplicates.
std::vector<std::string> SortedUnique(std::vector<std::string> atoms);
/// Set operations on sorted, duplicate-free vectors; results are sorted.
std::vector<std::string> SetUnion(const std::vector<std::string>& a,
                                  const std::vector<std::string>& b);
std::vector<std::string> SetDifference(const std::vector<std::string>& a,
                                       const std::vector<std::string>& b);
std::vector<std::string> SetIntersection(const std::vector<std::string>& a,
                                         const std::vector<std::string>& b);
bool SetContains(const std::vector<std::string>& sorted_atoms, std::string_view atom);

}  // namespace motive
