// atoms: the atoms of a demo frame by frame, as the decisions read them;
// export atoms: the same changes of one demo or of all as CSV.
#include "app/atoms_commands.h"
#include "app/cli.h"
#include "app/pipeline.h"
#include "app/table.h"
#include "exporters/atoms_export.h"
#include "exporters/output_files.h"
#include "reasoning/atom_changes.h"
#include "reasoning/text_format.h"
#include "store/demo_snapshot.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace motive {
namespace {

/// A demo's atoms as the decisions read them.
struct DemoAtoms {
  DemoRecord demo;
  PredicateTimeline timeline;
  bool has_segments = false;
};

/// Computes the atoms of the demos read (pure; no lock held).
DemoAtoms ComputeDemoAtoms(const Domain& domain, const DemoSnapshot& snapshot) {
  DemoAtoms atoms;
  atoms.demo = snapshot.demo;
  atoms.has_segments = !snapshot.segments.empty();
  atoms.timeline = DemoAtomTimeline(domain, *snapshot.tracks, snapshot.segments);
  return atoms;
}

/// Without segments every object rests throughout: say so, since the atoms
/// then read each object's one pose over the whole demo.
void WarnIfUnsegmented(const DemoAtoms& atoms, const CommandEnv& env) {
  if (atoms.has_segments) return;
  const std::string& id = atoms.demo.info.id;
  *env.err << "warning: demo " << id << " has no segments (run `motive segment --demo " << id
           << "`): every object is read as resting throughout\n";
}

std::string FrameRange(const DemoRecord& demo) {
  return demo.info.num_frames > 0 ? "frames 0–" + std::to_string(demo.info.num_frames - 1) : "no frames";
}

// -------------------------------------------------------------------- atoms

struct AtomsOptions {
  std::string db, demo;
  int frame = -1;  ///< -1: every change
  bool json_output = false;
};

int RunAtoms(const AtomsOptions& o, CommandEnv& env) {
  if (o.demo.empty()) throw CommandError("atoms: name a demo (atoms DEMO [--frame N])");
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  DemoSnapshotOptions options;
  options.domain = true;
  options.tracks = true;
  const std::optional<DemoSnapshot> snapshot = DemoSnapshot::Read(*db, o.demo, options);
  if (!snapshot) throw CommandError("atoms: no demo \"" + o.demo + "\" in " + o.db);
  const DemoRecord& demo = snapshot->demo;
  if (o.frame >= demo.info.num_frames)
    throw CommandError("atoms: frame " + std::to_string(o.frame) + " is outside demo " + demo.info.id + " (" +
                       FrameRange(demo) + ")");
  const DemoAtoms atoms = ComputeDemoAtoms(*snapshot->domain, *snapshot);
  WarnIfUnsegmented(atoms, env);
  std::ostream& out = *env.out;

  if (o.frame >= 0) {
    const std::vector<std::string>& at = atoms.timeline.At(o.frame);
    if (o.json_output) {
      nlohmann::ordered_json j = {{"demo", demo.info.id}, {"frame", o.frame}, {"atoms", at}};
      out << j.dump(2) << "\n";
      return 0;
    }
    out << "demo " << demo.info.id << ", frame " << o.frame;
    if (demo.info.fps > 0) out << " (" << FormatFixed(o.frame / demo.info.fps, 2) << " s)";
    out << ": " << at.size() << (at.size() == 1 ? " atom" : " atoms") << " true\n";
    for (const std::string& atom : at) out << "  " << atom << "\n";
    return 0;
  }

  const std::vector<AtomChange> changes = AtomChanges(atoms.timeline);
  if (o.json_output) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const AtomChange& c : changes) list.push_back({{"frame", c.frame}, {"atom", c.atom}, {"value", c.value}});
    nlohmann::ordered_json j = {{"demo", demo.info.id}, {"changes", std::move(list)}};
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "demo " << demo.info.id << " (" << FrameRange(demo) << "): " << changes.size()
      << (changes.size() == 1 ? " change" : " changes") << " of an atom's truth\n";
  if (changes.empty()) return 0;
  Table table({"frame", "atom", "became"});
  for (size_t i = 0; i < changes.size(); ++i) {
    const AtomChange& c = changes[i];
    const bool first_of_frame = i == 0 || changes[i - 1].frame != c.frame;
    table.AddRow({first_of_frame ? std::to_string(c.frame) : "", c.atom, c.value ? "true" : "false"});
  }
  table.Print(out);
  return 0;
}

// ------------------------------------------------------------- export atoms

struct ExportAtomsOptions {
  std::string db, demo, output;
  bool all = false, force = false;
};

int RunExportAtoms(ExportAtomsOptions o, CommandEnv& env) {
  if (o.demo.empty() && !o.all) o.demo = env.current_demo;
  if (o.demo.empty() && !o.all)
    throw CommandError("export atoms: name a demo or --all (export atoms DEMO|--all -o FILE.csv)");
  RefuseProjectFileAsOutput(o.output, o.db, "export atoms");
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  // Read in one snapshot, so that every demo's segments and poses agree; computed after it.
  std::optional<Domain> domain;
  std::vector<DemoSnapshot> snapshots;
  {
    ReadSnapshot read(*db);
    const std::vector<DemoRecord> demos = SelectDemos(*db, o.demo, o.all, "export atoms");
    domain = db->ReadDomain();
    DemoSnapshotOptions options;
    options.tracks = true;
    for (const DemoRecord& demo : demos) {
      std::optional<DemoSnapshot> snapshot = DemoSnapshot::ReadById(*db, demo.id, options);
      if (snapshot) snapshots.push_back(std::move(*snapshot));
    }
    read.End();
  }
  std::string csv = AtomChangesCsvHeader();
  size_t rows = 0;
  for (DemoSnapshot& snapshot : snapshots) {
    const DemoAtoms atoms = ComputeDemoAtoms(*domain, snapshot);
    snapshot.tracks.reset();  // done with the poses
    WarnIfUnsegmented(atoms, env);
    const std::vector<AtomChange> changes = AtomChanges(atoms.timeline);
    csv += AtomChangesCsvRows(atoms.demo.info.id, changes);
    rows += changes.size();
  }
  if (o.output.empty() || o.output == "-") {
    *env.out << csv;
    return 0;
  }
  try {
    WriteOutputFile(o.output, csv, o.force);
  } catch (const std::runtime_error& e) {
    throw CommandError(std::string("export atoms: ") + e.what());
  }
  *env.err << "wrote " << o.output << " (" << snapshots.size() << (snapshots.size() == 1 ? " demo, " : " demos, ")
           << rows << (rows == 1 ? " change" : " changes") << ")\n";
  return 0;
}

}  // namespace

std::vector<ArgSpec> AtomsExportArgs() { return {{"DEMO", ArgKind::kDemo}}; }

AtomsExportHook AddAtomsExport(CLI::App& export_cmd, CommandEnv& env) {
  auto o = std::make_shared<ExportAtomsOptions>();
  CLI::App* sub = export_cmd.add_subcommand(
      "atoms", "every change of an atom's truth, frame by frame, as CSV (demo,frame,atom,value)");
  AddDbOption(*sub, o->db, env);
  auto* demo = sub->add_option("DEMO", o->demo, "one demo (default: the shell's current one)");
  sub->add_flag("--all", o->all, "every demo")->excludes(demo);
  sub->add_option("-o,--output", o->output, "the output file (.csv; default: standard output)");
  sub->add_flag("--force", o->force, "overwrite an existing output file");
  return {sub, [o, &env] { return RunExportAtoms(*o, env); }};
}

void AddAtomsCommands(std::vector<CommandSpec>& table) {
  table.push_back(DbCommand<AtomsOptions>(
      "atoms", "the atoms of a demo frame by frame: every change of an atom's truth, or those true at one frame",
      {{"DEMO", ArgKind::kDemo, /*from_context=*/true}},
      [](CLI::App& sub, AtomsOptions& o) {
        sub.add_option("DEMO", o.demo, "the demo (default: the shell's current one)");
        sub.add_option("--frame", o.frame, "list the atoms true at this frame instead of the changes")
            ->check(NonNegativeInteger());
        sub.add_flag("--json", o.json_output, "print as JSON (FORMATS.md; README for --frame)");
      },
      RunAtoms));
}

}  // namespace motive
