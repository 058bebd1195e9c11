// The `find` filter language (app/find_query.h): each line of the input is
// one term; a term parses (ParseFindTerm) or is a CommandError, nothing else;
// the parsed terms match three fixed segments (MatchesAll) without throwing,
// and a term KEY!=VALUE matches exactly where KEY=VALUE does not.
#include "app/cli.h"
#include "app/find_query.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// A decided, labelled segment; one without a decision, label or task
/// predicates; one with a margin of infinity and two task predicates.
const std::vector<motive::SegmentRow>& Rows() {
  static const std::vector<motive::SegmentRow> rows = [] {
    motive::SegmentRow decided;
    decided.demo = "000001";
    decided.index = 2;
    decided.segment_id = 17;
    decided.object = "cracker_box";
    decided.start = 31;
    decided.end = 88;
    decided.origin = "automatic";
    decided.decision = "task";
    decided.margin = 0.26;
    decided.uncertain = 0.0;
    decided.task_predicates = {"in_storage(cracker_box)"};
    decided.label = "intended";
    decided.note = "moved away, then back";
    motive::SegmentRow undecided;
    undecided.demo = "000002";
    undecided.object = "bowl";
    undecided.start = 5;
    undecided.end = 5;
    undecided.origin = "edited";
    undecided.stale = true;
    motive::SegmentRow sure = decided;
    sure.decision = "motion";
    sure.margin = std::numeric_limits<double>::infinity();
    sure.uncertain = 1.0;
    sure.task_predicates = {"in(tomato_soup_can,bowl)", "on_stove(bowl)"};
    sure.label = "-";
    return std::vector<motive::SegmentRow>{decided, undecided, sure};
  }();
  return rows;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<motive::FindTerm> terms;
  std::string text;
  while (std::getline(in, text)) {
    try {
      terms.push_back(motive::ParseFindTerm(text));
    } catch (const motive::CommandError&) {
    }
  }
  for (const motive::SegmentRow& row : Rows()) {
    (void)motive::MatchesAll(row, terms);
    for (const motive::FindTerm& term : terms) {
      if (term.op != motive::FindOp::kEq && term.op != motive::FindOp::kNe) continue;
      motive::FindTerm opposite = term;
      opposite.op = term.op == motive::FindOp::kEq ? motive::FindOp::kNe : motive::FindOp::kEq;
      if (motive::Matches(row, term) == motive::Matches(row, opposite)) std::abort();
    }
  }
  return 0;
}
