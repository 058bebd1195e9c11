#include "store/demo_snapshot.h"

#include <nlohmann/json.hpp>
#include <sqlite3.h>

namespace motive {
namespace {

void ReadRest(Database& db, DemoSnapshot& s, const DemoSnapshotOptions& options) {
  const int64_t id = s.demo.id;
  s.segments = db.ReadSegments(id);
  if (options.domain) s.domain = db.ReadDomain();
  if (options.tracks) s.tracks = db.ReadTracks(id);
  if (options.camera) s.camera = db.ReadCamera(id);
  if (options.labels)
    for (auto& label : db.ReadLabels(id)) s.labels[label.segment_id] = label;
  if (options.every_run)
    for (auto& run : db.ReadRuns()) {
      auto decisions = db.ReadDecisions(run.id, id);
      if (!decisions.empty()) s.runs.push_back({std::move(run), std::move(decisions)});
    }
  if (options.run_id > 0) {
    s.decisions = db.ReadDecisions(options.run_id, id);
    s.goal = db.ReadGoal(options.run_id, id);
  }
  if (options.fingerprint) s.fingerprint = db.ReadDemoFingerprint(id, options.run_id);
}

template <class ReadRecord>
std::optional<DemoSnapshot> ReadWith(Database& db, const DemoSnapshotOptions& options, const ReadRecord& read_record) {
  // Outside a transaction, one read snapshot of our own.
  std::optional<ReadSnapshot> own;
  if (sqlite3_get_autocommit(db.handle())) own.emplace(db);
  std::optional<DemoRecord> record = read_record();
  if (!record) return std::nullopt;
  DemoSnapshot snapshot;
  snapshot.demo = std::move(*record);
  ReadRest(db, snapshot, options);
  if (own) own->End();
  return snapshot;
}

}  // namespace

ReasoningParams RunReasoningParams(const RunRecord& run) {
  ParamSet params = ReasoningParams().ToParamSet();
  try {
    const nlohmann::json stored = nlohmann::json::parse(run.params_json);
    for (auto it = stored.begin(); it != stored.end(); ++it)
      if (it.value().is_number() && params.Has(it.key())) params.Set(it.key(), it.value().get<double>());
  } catch (const std::exception&) {
    // Unreadable or out of range: what was read before stands, the defaults for the rest.
  }
  return ReasoningParams::FromParamSet(params);
}

std::optional<DemoSnapshot> DemoSnapshot::Read(Database& db, const std::string& name,
                                               const DemoSnapshotOptions& options) {
  return ReadWith(db, options, [&] { return db.ReadDemo(name); });
}

std::optional<DemoSnapshot> DemoSnapshot::ReadById(Database& db, int64_t demo_id,
                                                   const DemoSnapshotOptions& options) {
  return ReadWith(db, options, [&] { return db.ReadDemoById(demo_id); });
}

}  // namespace motive
