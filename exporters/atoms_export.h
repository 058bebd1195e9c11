// The atoms of demos, frame by frame, as CSV (`motive export atoms`): one
// row per change of an atom's truth (reasoning/atom_changes.h), the same
// changes `motive atoms DEMO --json` lists.
#pragma once

#include "reasoning/atom_changes.h"

#include <string>
#include <vector>

namespace motive {

/// The CSV's header line, "demo,frame,atom,value" and a newline.
std::string AtomChangesCsvHeader();

/// The rows of demo `demo_id`'s changes, in their order: demo,frame,atom,value
/// with value 1 (became true) or 0 (became false). A field with a comma or a
/// quote (an atom in(X,C)) is quoted, its quotes doubled (RFC 4180).
std::string AtomChangesCsvRows(const std::string& demo_id, const std::vector<AtomChange>& changes);

}  // namespace motive
