// Agreement of a person's labels with a method's decisions: the rule that
// pairs a judgement (intended, unintended, unsure) with a decision (task,
// motion, none) and the confusion counts over labelled segments. Pure
// counting: no I/O.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// The judgements a person gives, in the order tables list them.
const std::vector<std::string>& AgreementJudgements();

/// The decisions a label is counted against, in table order; "-" stands for
/// a segment the run has no decision for.
const std::vector<std::string>& AgreementDecisions();

/// Whether the person and the method agree: "intended" with a task decision,
/// "unintended" with motion (moved out of the way) or none (nothing the goal
/// could contain). Unsure labels and undecided segments ("-") are not
/// compared (nullopt).
std::optional<bool> LabelAgrees(const std::string& judgement, const std::string& decision);

/// Labels against decisions, counted segment by segment.
struct AgreementTally {
  /// judgement → decision → segments.
  std::map<std::string, std::map<std::string, int>> confusion;
  int labelled = 0;  ///< segments with a label
  int compared = 0;  ///< of those, the ones LabelAgrees compares
  int agreed = 0;    ///< of those, the ones that agree

  /// Counts one segment ("-": not labelled, not counted). Returns
  /// LabelAgrees for it (nullopt when not compared).
  std::optional<bool> Add(const std::string& judgement, const std::string& decision);
  /// The segments labelled `judgement` with `decision`.
  int Count(const std::string& judgement, const std::string& decision) const;
  /// agreed / compared; nullopt when nothing was compared.
  std::optional<double> Rate() const;
};

}  // namespace motive
