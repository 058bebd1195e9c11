// The SQL schema of a motive project file, version by version. Documented
// in docs/store.md; keep the two in step.
#pragma once

#include <vector>

namespace motive::schema {

/// Creates every table and view of schema version 1, the first released
/// one. A new file is made by it followed by every migration step, so that
/// a new file and a migrated one are the same schema.
extern const char* const kCreateV1;

/// Upgrades version 1 to 2 (edit ids never reused: AUTOINCREMENT).
extern const char* const kMigrateV1ToV2;

/// Upgrades version 2 to 3: object symmetries, rejected poses, the demos'
/// track filter parameters, decisions' uncertainty, and the views over them.
extern const char* const kMigrateV2ToV3;

/// Upgrades version 3 to 4: `poses.corrected` (a pose corrected by hand)
/// and pose_view with it as its last column.
extern const char* const kMigrateV3ToV4;

/// The upgrade steps in order: element k takes version k + 1 to k + 2.
const std::vector<const char*>& Migrations();

}  // namespace motive::schema
