#include "exporters/pddl.h"

#include "exporters/decisions_export.h"
#include "exporters/output_files.h"
#include "reasoning/atoms.h"
#include "reasoning/predicates.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

namespace motive {
namespace {

using nlohmann::json;

[[noreturn]] void PddlFail(const std::string& file, const std::string& what) {
  throw std::invalid_argument(file + ": " + what);
}

std::string CommentLines(const std::string& text, const std::string& indent = "") {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out += indent + (line.empty() ? ";\n" : "; " + line + "\n");
  return out;
}

std::string TypedList(const std::vector<TypedName>& names) {
  // Consecutive names of one type share it: "a b - item c - region".
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    out += (i ? " " : "") + names[i].name;
    if (i + 1 == names.size() || names[i + 1].type != names[i].type) out += " - " + names[i].type;
  }
  return out;
}

/// A problem name from a demo id: PDDL names start with a letter.
std::string ProblemName(const std::string& demo) {
  std::string name = "demo_";
  for (char c : demo) name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return name;
}

std::string RegionOfPoint(const Domain& kitchen, const Eigen::Vector2d& xy, const std::string& file,
                          const std::string& context) {
  std::vector<std::string> containing;
  for (const auto& region : kitchen.regions)
    if (PointInPolygon(region.polygon, xy)) containing.push_back(region.name);
  if (containing.size() > 1)
    PddlFail(file, context + ": (" + std::to_string(xy.x()) + ", " + std::to_string(xy.y()) + ") lies in regions " +
                   containing[0] + " and " + containing[1] + "; name the region instead (\"region\": ...)");
  if (containing.size() == 1) return containing[0];
  const bool on_table = (xy.array() >= kitchen.table_min.array()).all() && (xy.array() <= kitchen.table_max.array()).all();
  if (!on_table)
    PddlFail(file, context + ": (" + std::to_string(xy.x()) + ", " + std::to_string(xy.y()) + ") is off the table");
  return std::string(kOffRegions);
}

}  // namespace

std::string DefaultRegion(const Domain& kitchen) {
  const RegionPredicate* workspace = kitchen.FindRegionPredicate("in_workspace");
  if (workspace != nullptr && !workspace->regions.empty()) return workspace->regions.front();
  if (kitchen.regions.empty()) throw std::invalid_argument("the kitchen has no regions to place objects in");
  std::vector<std::string> names;
  for (const auto& region : kitchen.regions) names.push_back(region.name);
  return *std::min_element(names.begin(), names.end());
}

KitchenState DefaultKitchenState(const Domain& kitchen) {
  KitchenState state;
  const std::string region = DefaultRegion(kitchen);
  for (const auto& object : kitchen.objects) state.region_of_object[object.name] = region;
  return state;
}

KitchenState ParseStateJson(const std::string& text, const std::string& file, const Domain& kitchen) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    PddlFail(file, std::string("JSON does not parse: ") + e.what());
  }
  if (!root.is_object()) PddlFail(file, "expected a JSON object at the top level");
  for (const auto& [key, value] : root.items())
    if (key != "format" && key != "objects" && key != "atoms" && key != "default_region")
      PddlFail(file, "unknown key \"" + key + "\" (expected format, objects, atoms, default_region)");
  if (!root.contains("format") || root["format"] != "motive.state/1")
    PddlFail(file, "\"format\" must be \"motive.state/1\"");

  std::string default_region;
  if (root.contains("default_region")) {
    if (!root["default_region"].is_string()) PddlFail(file, "default_region must be a region name");
    default_region = root["default_region"].get<std::string>();
    if (default_region != kOffRegions && kitchen.FindRegion(default_region) == nullptr)
      PddlFail(file, "default_region: unknown region \"" + default_region + "\"");
  } else {
    default_region = DefaultRegion(kitchen);
  }
  KitchenState state;
  for (const auto& object : kitchen.objects) state.region_of_object[object.name] = default_region;

  if (root.contains("objects")) {
    const json& objects = root["objects"];
    if (!objects.is_object()) PddlFail(file, "objects must be an object of name → placement");
    for (const auto& [name, placement] : objects.items()) {
      const std::string context = "objects." + name;
      if (kitchen.FindObject(name) == nullptr)
        PddlFail(file, context + ": unknown object (not in the kitchen's domain.json)");
      if (!placement.is_object() || placement.size() != 1 || !(placement.contains("region") || placement.contains("xy")))
        PddlFail(file, context + ": expected {\"region\": NAME} or {\"xy\": [x, y]}");
      if (placement.contains("region")) {
        if (!placement["region"].is_string()) PddlFail(file, context + ".region must be a region name");
        const std::string region = placement["region"].get<std::string>();
        if (region != kOffRegions && kitchen.FindRegion(region) == nullptr)
          PddlFail(file, context + ".region: unknown region \"" + region + "\"");
        state.region_of_object[name] = region;
      } else {
        const json& xy = placement["xy"];
        if (!xy.is_array() || xy.size() != 2 || !xy[0].is_number() || !xy[1].is_number())
          PddlFail(file, context + ".xy must be [x, y] in metres (table frame)");
        const Eigen::Vector2d point(xy[0].get<double>(), xy[1].get<double>());
        if (!point.allFinite()) PddlFail(file, context + ".xy is not finite");
        state.region_of_object[name] = RegionOfPoint(kitchen, point, file, context + ".xy");
      }
    }
  }
  if (root.contains("atoms")) {
    const json& atoms = root["atoms"];
    if (!atoms.is_array()) PddlFail(file, "atoms must be an array of atoms such as \"in(tomato_soup_can,bowl)\"");
    for (size_t i = 0; i < atoms.size(); ++i) {
      const std::string context = "atoms[" + std::to_string(i) + "]";
      if (!atoms[i].is_string()) PddlFail(file, context + " must be a string");
      const std::string atom = atoms[i].get<std::string>();
      try {
        ValidateAtom(kitchen, atom);
      } catch (const std::invalid_argument& e) {
        PddlFail(file, context + ": " + e.what());
      }
      const std::string predicate = ParseAtom(atom).name;
      if (predicate != kInPredicate && predicate != kCookedPredicate)
        PddlFail(file, context + ": " + atom + " is not in(X,C) or cooked(X); region atoms follow from the placements");
      state.latched_atoms.push_back(atom);
    }
    state.latched_atoms = SortedUnique(std::move(state.latched_atoms));
  }
  return state;
}

std::string FormatPddlDomain(const StripsDomain& domain, const std::string& header) {
  std::ostringstream out;
  out << CommentLines(header);
  out << "(define (domain " << domain.name << ")\n";
  out << "  (:requirements";
  for (const auto& r : domain.requirements) out << " " << r;
  out << ")\n";
  if (!domain.types.empty()) {
    // Grouped by parent, in the order parents first appear.
    std::vector<std::string> parents;
    for (const auto& t : domain.types)
      if (std::find(parents.begin(), parents.end(), t.type) == parents.end()) parents.push_back(t.type);
    out << "  (:types";
    for (const auto& parent : parents) {
      out << "\n   ";
      for (const auto& t : domain.types)
        if (t.type == parent) out << " " << t.name;
      out << " - " << parent;
    }
    out << ")\n";
  }
  out << "  (:predicates";
  for (const auto& p : domain.predicates) {
    out << "\n    (" << p.name;
    if (!p.parameters.empty()) out << " " << TypedList(p.parameters);
    out << ")";
  }
  out << ")\n";
  for (const auto& action : domain.actions) {
    out << "\n";
    if (!action.comment.empty()) out << CommentLines(action.comment, "  ");
    out << "  (:action " << action.name << "\n";
    out << "    :parameters (" << TypedList(action.parameters) << ")\n";
    out << "    :precondition (and";
    for (const auto& l : action.preconditions) out << " " << FormatLiteral(l);
    out << ")\n";
    out << "    :effect (and";
    for (const auto& l : action.add_effects) out << " " << FormatLiteral(l);
    for (Literal l : action.delete_effects) {
      l.negated = true;
      out << " " << FormatLiteral(l);
    }
    out << "))\n";
  }
  out << ")\n";
  return out.str();
}

std::string FormatPddlProblem(const StripsProblem& problem, const std::string& header) {
  std::ostringstream out;
  out << CommentLines(header);
  out << "(define (problem " << problem.name << ")\n";
  out << "  (:domain " << problem.domain_name << ")\n";
  out << "  (:objects";
  for (size_t i = 0; i < problem.objects.size();) {
    size_t j = i;
    out << "\n   ";
    while (j < problem.objects.size() && problem.objects[j].type == problem.objects[i].type)
      out << " " << problem.objects[j++].name;
    out << " - " << problem.objects[i].type;
    i = j;
  }
  out << ")\n";
  out << "  (:init";
  for (const auto& l : problem.init) out << "\n    " << FormatLiteral(l);
  out << ")\n";
  out << "  (:goal (and";
  for (const auto& l : problem.goal) out << "\n    " << FormatLiteral(l);
  out << ")))\n";
  return out.str();
}

PddlFiles MakePddlExport(const Domain& kitchen, const KitchenState& state, const std::vector<std::string>& goal,
                         const PddlExportSource& source) {
  PddlFiles files;
  files.domain = KitchenStripsDomain(kitchen);
  files.problem = KitchenStripsProblem(kitchen, state, goal, ProblemName(source.demo));

  std::ostringstream common;
  common << "Written by motive (export pddl) from demo " << source.demo << ", run " << source.run_id << " ("
         << source.method << ") of " << source.project_file << ",\n"
         << "for the kitchen " << (kitchen.name.empty() ? std::string("(unnamed)") : kitchen.name) << " of " << source.kitchen_file << ".\n"
         << "Solve with: motive plan DIR (or any STRIPS planner with typing).\n";
  std::ostringstream domain_header;
  domain_header << "PDDL domain: the kitchen operators move, pour, cook (motive FORMATS.md \"Operators\").\n"
                << common.str() << "\n"
                << "Items and regions are objects. Each region's type names the region predicates\n"
                << "that list it; each region predicate R is a fluent (R ?x) that holds exactly when\n"
                << "?x rests in a region R lists, kept true by one move operator per region type\n"
                << "(STRIPS has no conditional effects). Cooking for cook_seconds is one cook step;\n"
                << "the geometry (paths, blocking objects) is not part of the symbolic model.";
  std::ostringstream problem_header;
  problem_header << "PDDL problem: the recognized goal of demo " << source.demo << " in another kitchen.\n"
                 << common.str() << "\n"
                 << "Goal (recognized): " << (goal.empty() ? "none" : "") ;
  for (size_t i = 0; i < goal.size(); ++i) problem_header << (i ? " " : "") << goal[i];
  problem_header << "\nInitial state: "
                 << (source.state_file.empty()
                         ? "every object in " + DefaultRegion(kitchen) + " (the default placement), nothing poured"
                         : "from " + source.state_file)
                 << "\n";
  for (const auto& object : kitchen.objects)
    problem_header << "  " << object.name << " in " << state.region_of_object.at(object.name) << "\n";
  files.domain_text = FormatPddlDomain(files.domain, domain_header.str());
  files.problem_text = FormatPddlProblem(files.problem, problem_header.str());
  return files;
}

void WritePddlFiles(const std::filesystem::path& dir, const PddlFiles& files, bool force) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw std::runtime_error("no output folder given (-o DIR)");
  if (fs::exists(dir) && !fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": exists and is not a folder");
  const fs::path domain_path = dir / "domain.pddl";
  const fs::path problem_path = dir / "problem.pddl";
  // Both or neither, in a folder made only if they are written.
  OutputFiles(force, /*create_folders=*/true)
      .Add(domain_path.string(), files.domain_text)
      .Add(problem_path.string(), files.problem_text)
      .Write();
}

}  // namespace motive
