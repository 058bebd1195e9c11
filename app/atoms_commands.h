// The atoms commands (app/cmd_atoms.cc): `atoms DEMO [--frame N] [--json]`
// and `export atoms DEMO|--all [-o FILE.csv]`, both on the timeline the
// decisions read (reasoning/atom_changes.h).
#pragma once

#include "app/cli.h"

#include <functional>
#include <vector>

namespace motive {

/// The `atoms` subcommand of `export`: `sub` is the subcommand, `run` runs it
/// once parsed (export's runner calls it when export_cmd.got_subcommand(sub)).
struct AtomsExportHook {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};
AtomsExportHook AddAtomsExport(CLI::App& export_cmd, CommandEnv& env);

/// The positional arguments of `export atoms` (its DEMO, for completion; in
/// the shell a DEMO left out without --all is the current demo).
std::vector<ArgSpec> AtomsExportArgs();

}  // namespace motive
