// The recognized goal as PDDL for a robot in another kitchen (the paper's
// third-person imitation): a domain file with the kitchen's operators (move,
// pour, cook; reasoning/symbolic.h says how they are modelled) and a problem
// whose goal is the demo's recognized goal and whose initial state is the
// other kitchen's, from its domain.json and a state file
// (docs/formats-extra.md "motive.state/1").
#pragma once

#include "reasoning/symbolic.h"
#include "reasoning/types.h"

#include <filesystem>
#include <string>
#include <vector>

namespace motive {

/// Where unlisted objects are: the first region the kitchen's `in_workspace`
/// predicate lists, else its first region by name (throws
/// std::invalid_argument for a kitchen without regions).
std::string DefaultRegion(const Domain& kitchen);

/// Every object of the kitchen in DefaultRegion, nothing poured or cooked.
KitchenState DefaultKitchenState(const Domain& kitchen);

/// Parses a "motive.state/1" file for `kitchen`: per object a region name
/// (or "elsewhere") or table coordinates (x, y in metres, mapped to the
/// region whose polygon contains them), optional latched atoms. Objects it
/// leaves out are in its "default_region", else in DefaultRegion. Throws
/// std::invalid_argument naming `file`, the key and what is wrong.
KitchenState ParseStateJson(const std::string& text, const std::string& file, const Domain& kitchen);

/// What the export came from, for the comment headers.
struct PddlExportSource {
  std::string demo;           ///< demo id in the project file
  int64_t run_id = 0;
  std::string method;
  std::string project_file;
  std::string kitchen_file;   ///< the other kitchen's domain.json
  std::string state_file;     ///< empty: the default placement
};

struct PddlFiles {
  StripsDomain domain;
  StripsProblem problem;
  std::string domain_text;   ///< domain.pddl
  std::string problem_text;  ///< problem.pddl
};

/// The PDDL text of a domain or problem, with `header` as ';' comment lines
/// at the top; operator comments are written before each action.
std::string FormatPddlDomain(const StripsDomain& domain, const std::string& header);
std::string FormatPddlProblem(const StripsProblem& problem, const std::string& header);

/// The domain and problem for reaching `goal` (atoms of the source demo) in
/// `kitchen` from `state`. Throws std::invalid_argument naming the goal atom
/// the other kitchen cannot express.
PddlFiles MakePddlExport(const Domain& kitchen, const KitchenState& state, const std::vector<std::string>& goal,
                         const PddlExportSource& source);

/// Writes DIR/domain.pddl and DIR/problem.pddl (creating DIR); refuses to
/// overwrite either unless `force`, before writing anything.
void WritePddlFiles(const std::filesystem::path& dir, const PddlFiles& files, bool force);

}  // namespace motive
