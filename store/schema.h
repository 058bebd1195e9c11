// The SQL schema of a motive project file, version by version. Documented
// in docs/store.md; keep the two in step.
#pragma once

namespace motive::schema {

/// Creates every table and view of the current schema version.
extern const char* const kCreateV1;

}  // namespace motive::schema
