#include "reasoning/kitchen_model.h"

#include "reasoning/atoms.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

namespace motive {

Literal AtomToLiteral(std::string_view text) {
  const Atom atom = ParseAtom(text);
  return {atom.name, atom.args, false};
}

std::string LiteralToAtom(const Literal& literal) {
  return FormatAtom(Atom{literal.predicate, literal.terms});
}

namespace {

using pddl::IsPddlName;
using pddl::Join;
using pddl::Lower;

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
