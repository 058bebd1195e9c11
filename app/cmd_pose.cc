// `motive pose set|reject|interpolate`: correcting an object's poses by hand
// where the tracker got them wrong, recorded in the edit history (history,
// undo, redo) like segment edits (app/editing.h). The demo is a positional
// the shell fills in from its context.
#include "app/cli.h"
#include "app/editing.h"
#include "store/database.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

constexpr char kPoseFooter[] =
    "Poses are the object's in the world (table) frame: --xyz in metres; --rpy roll, pitch, yaw in degrees, "
    "extrinsic X-Y-Z (about the fixed axes x, then y, then z: R = Rz(yaw)·Ry(pitch)·Rx(roll)). Frames count from 0; "
    "--frames A-B is inclusive (or one frame A). Each correction is an edit: `motive history` lists it, `motive "
    "undo` and `motive redo` take it back and again. The decisions that read the changed frames and the demo's "
    "goals are marked stale (`motive reason` recomputes them); segments keep their frames.";

/// Three numbers separated by commas ("0.5,0.2,0.03"); a UsageError naming the option otherwise.
Eigen::Vector3d ParseTriple(const std::string& text, const std::string& option, const std::string& what,
                            const std::string& command) {
  Eigen::Vector3d v;
  std::stringstream in(text);
  std::string part;
  int k = 0;
  bool ok = !text.empty();
  while (ok && std::getline(in, part, ',')) {
    size_t used = 0;
    double value = NAN;
    try {
      value = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    ok = k < 3 && !part.empty() && used == part.size() && std::isfinite(value);
    if (ok) v[k++] = value;
  }
  if (!ok || k != 3 || text.back() == ',')
    throw UsageError(command + ": " + option + " takes " + what + " (three numbers separated by commas), not \"" +
                     text + "\"");
  return v;
}

int ParseFrameNumber(const std::string& text, size_t& used) {
  used = 0;
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return -1;
  try {
    return std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
    return -1;
  }
}

/// "A-B" (inclusive) or "A": whole numbers ≥ 0, A ≤ B; a UsageError naming --frames otherwise.
std::pair<int, int> ParseFrameRange(const std::string& text, const std::string& command) {
  const auto bad = [&] {
    return UsageError(command + ": --frames takes A-B (the first and last frame, inclusive) or one frame A, not \"" +
                      text + "\"");
  };
  const size_t dash = text.find('-');
  size_t used = 0;
  const int first = ParseFrameNumber(text.substr(0, dash), used);
  if (used == 0 || used != text.substr(0, dash).size()) throw bad();
  int last = first;
  if (dash != std::string::npos) {
    const std::string rest = text.substr(dash + 1);
    last = ParseFrameNumber(rest, used);
    if (used == 0 || used != rest.size()) throw bad();
  }
  if (first > last)
    throw UsageError(command + ": --frames " + text + " runs backwards (" + std::to_string(first) + " is after " +
                     std::to_string(last) + ")");
  return {first, last};
}

/// Prints what a pose edit did: its warnings on the error stream, its line and what it made stale.
int ReportPoseEdit(const EditOutcome& outcome, Database& db, CommandEnv& env, bool json_output) {
  const auto demo = db.ReadDemo(outcome.demo);
  const std::vector<Segment> segments = demo ? db.ReadSegments(demo->id) : std::vector<Segment>{};
  std::vector<int> stale;
  for (int64_t id : outcome.stale_segments)
    for (size_t i = 0; i < segments.size(); ++i)
      if (segments[i].id == id) stale.push_back(static_cast<int>(i));
  std::sort(stale.begin(), stale.end());
  // The shell's current segment follows to the corrected object's segment over the frames, if there is one.
  int focus = -1;
  for (size_t i = 0; i < segments.size(); ++i)
    if (outcome.focus_segment_id != 0 && segments[i].id == outcome.focus_segment_id) focus = static_cast<int>(i);
  if (focus >= 0) env.edit_focus = std::make_pair(outcome.demo, focus);
  for (const auto& w : outcome.warnings) *env.err << "warning: " << w << "\n";
  if (json_output) {
    PrintJson(env, {{"edit", outcome.edit_id},
                    {"kind", outcome.kind},
                    {"demo", outcome.demo},
                    {"summary", outcome.summary},
                    {"warnings", outcome.warnings},
                    {"stale_segments", stale},
                    {"segment", focus < 0 ? json(nullptr) : json(focus)}});
    return 0;
  }
  *env.out << "edit " << outcome.edit_id << ": " << outcome.summary << "\n";
  *env.out << "stale: ";
  if (!stale.empty()) {
    *env.out << "segment" << (stale.size() == 1 ? " " : "s ");
    for (size_t i = 0; i < stale.size(); ++i) *env.out << (i ? ", " : "") << stale[i];
    *env.out << " and ";
  }
  *env.out << "the goal of demo " << outcome.demo << " (`reason` recomputes only these)\n";
  return 0;
}

struct PoseArgs {
  std::string db;
  std::vector<std::string> targets;  ///< DEMO OBJECT
  int frame = 0;
  std::string xyz, rpy, frames;
  CLI::Option* rpy_option = nullptr;
  bool json_output = false;
};

std::pair<std::string, std::string> DemoAndObject(const PoseArgs& a, const std::string& command) {
  if (a.targets.size() != 2)
    throw UsageError(command + ": " + std::string(a.targets.size() < 2 ? "too few" : "too many") + " arguments (" +
                     command + " DEMO OBJECT)");
  return {a.targets[0], a.targets[1]};
}

}  // namespace

void AddPoseCommands(std::vector<CommandSpec>& table) {
  table.push_back(
      {"pose", "correct an object's poses by hand: set one frame's, reject or interpolate a range (undoable)",
       [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
         sub.require_subcommand(1);
         sub.footer(kPoseFooter);
         auto set = std::make_shared<PoseArgs>();
         auto reject = std::make_shared<PoseArgs>();
         auto interpolate = std::make_shared<PoseArgs>();
         const auto common = [&env](CLI::App& verb, PoseArgs& a) {
           AddDbOption(verb, a.db, env);
           verb.add_option("TARGET", a.targets, "DEMO OBJECT: the demo (in the shell: the current one) and the object")
               ->expected(0, 2);
           verb.add_flag("--json", a.json_output, "print what was done as JSON");
           verb.footer(kPoseFooter);
         };
         CLI::App* s = sub.add_subcommand(
             "set", "set the object's pose at one frame (world frame; orientation kept without --rpy)");
         common(*s, *set);
         s->add_option("--frame", set->frame, "the frame")->required()->check(NonNegativeInteger());
         s->add_option("--xyz", set->xyz, "X,Y,Z: the position, metres, world (table) frame")->required();
         set->rpy_option = s->add_option(
             "--rpy", set->rpy,
             "R,P,Y: roll, pitch, yaw in degrees, extrinsic X-Y-Z (R = Rz·Ry·Rx); default: the orientation of the "
             "frame's pose, or of the nearest known one");
         CLI::App* r = sub.add_subcommand(
             "reject",
             "reject the object's poses over frames A-B (the tracker's kept as rejected, \"rejected by hand\")");
         common(*r, *reject);
         r->add_option("--frames", reject->frames, "A-B: the first and last frame (inclusive), or one frame")
             ->required();
         CLI::App* i = sub.add_subcommand(
             "interpolate",
             "replace the object's poses over frames A-B by interpolation between the nearest observed poses outside "
             "them");
         common(*i, *interpolate);
         i->add_option("--frames", interpolate->frames, "A-B: the first and last frame (inclusive), or one frame")
             ->required();
         return [&sub, s, r, i, set, reject, interpolate, &env]() -> int {
           if (sub.got_subcommand(s)) {
             const std::string command = "pose set";
             const auto [demo, object] = DemoAndObject(*set, command);
             const Eigen::Vector3d xyz = ParseTriple(set->xyz, "--xyz", "X,Y,Z in metres", command);
             std::optional<Eigen::Vector3d> rpy;
             if (set->rpy_option->count()) rpy = ParseTriple(set->rpy, "--rpy", "R,P,Y in degrees", command);
             auto db = Database::Open(set->db, Database::Mode::kReadWrite);
             return ReportPoseEdit(SetPose(*db, demo, object, set->frame, xyz, rpy), *db, env, set->json_output);
           }
           const bool rejects = sub.got_subcommand(r);
           const PoseArgs& a = rejects ? *reject : *interpolate;
           const std::string command = rejects ? "pose reject" : "pose interpolate";
           const auto [demo, object] = DemoAndObject(a, command);
           const auto [first, last] = ParseFrameRange(a.frames, command);
           auto db = Database::Open(a.db, Database::Mode::kReadWrite);
           const EditOutcome outcome = rejects ? RejectPoses(*db, demo, object, first, last)
                                               : InterpolatePoses(*db, demo, object, first, last);
           return ReportPoseEdit(outcome, *db, env, a.json_output);
         };
       }});
  const std::vector<ArgSpec> args = {{"DEMO", ArgKind::kDemo, true}, {"OBJECT", ArgKind::kText}};
  table.back().verb_args = {{"set", args}, {"reject", args}, {"interpolate", args}};
}

}  // namespace motive
