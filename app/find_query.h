// The `find` query language: terms KEY OP VALUE (decision=motion,
// margin<0.1, task~in_storage) over the segments of a project, parsed and
// matched against what `find` and `agreement` know about each segment. Pure
// parsing and matching: it reads no project file and prints nothing.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace motive {

/// One segment with what `find` and `agreement` ask about it.
struct SegmentRow {
  std::string demo;
  int index = 0;
  int64_t segment_id = 0;
  std::string object;
  int start = 0, end = 0;
  std::string origin;
  int64_t run = 0;             ///< the run its decision is read from (0: no run covers its demo)
  std::string decision = "-";  ///< "-" when the run has no decision for it
  double margin = std::numeric_limits<double>::quiet_NaN();
  bool stale = false;  ///< marked stale, for an older revision, or missing
  /// 1 when the demo's measured tracking noise could flip the decision, 0
  /// when not (and for decisions made before motive measured it); NaN
  /// without a decision.
  double uncertain = std::numeric_limits<double>::quiet_NaN();
  /// 1 when the decision rests on a planner query that failed, 0 when not
  /// (and for decisions made before motive recorded it); NaN without a
  /// decision.
  double unreliable = std::numeric_limits<double>::quiet_NaN();
  /// How far into the segment its decision became and stayed the most
  /// probable (Recognition::recognized_fraction, 0 to 1); NaN without a
  /// recognition (an easy case, an unreliable decision, none computed).
  double recognized_fraction = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> task_predicates;
  std::string label = "-";
  std::string note;
};

/// The comparison of a term.
enum class FindOp { kEq, kNe, kLt, kGt, kLe, kGe, kContains };

/// One term KEY OP VALUE; `number` is the value of a numeric key.
struct FindTerm {
  std::string key;
  FindOp op = FindOp::kEq;
  std::string text;
  double number = 0.0;
};

/// The keys whose values are text (compared with =, != and ~).
const std::vector<std::string>& FindTextKeys();

/// The keys whose values are numbers (compared with = != < > <= >=).
const std::vector<std::string>& FindNumericKeys();

/// Every key, comma separated, as help texts and messages list them.
std::string FindKeyList();

/// Parses one term; throws CommandError ("find: ...") on an unknown key or
/// operator, or a value that does not fit the key.
FindTerm ParseFindTerm(const std::string& text);

/// Whether `row` satisfies `term`. Absent decisions and labels read as "-"
/// (label=- matches unlabelled segments); a missing number matches only !=.
bool Matches(const SegmentRow& row, const FindTerm& term);

/// Whether `row` satisfies every term.
bool MatchesAll(const SegmentRow& row, const std::vector<FindTerm>& terms);

}  // namespace motive
