// The atoms of demos as CSV (exporters/atoms_export.h).
#include "exporters/atoms_export.h"

namespace motive {
namespace {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

std::string AtomChangesCsvHeader() { return "demo,frame,atom,value\n"; }

std::string AtomChangesCsvRows(const std::string& demo_id, const std::vector<AtomChange>& changes) {
  const std::string demo = CsvField(demo_id);
  std::string rows;
  for (const AtomChange& change : changes)
    rows += demo + "," + std::to_string(change.frame) + "," + CsvField(change.atom) + "," +
            (change.value ? "1" : "0") + "\n";
  return rows;
}

}  // namespace motive
