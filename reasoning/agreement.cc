#include "reasoning/agreement.h"

namespace motive {

const std::vector<std::string>& AgreementJudgements() {
  static const std::vector<std::string> judgements = {"intended", "unintended", "unsure"};
  return judgements;
}

const std::vector<std::string>& AgreementDecisions() {
  static const std::vector<std::string> decisions = {"task", "motion", "none", "-"};
  return decisions;
}

std::optional<bool> LabelAgrees(const std::string& judgement, const std::string& decision) {
  if (judgement == "unsure" || decision == "-") return std::nullopt;
  if (judgement == "intended") return decision == "task";
  return decision == "motion" || decision == "none";
}

std::optional<bool> AgreementTally::Add(const std::string& judgement, const std::string& decision) {
  if (judgement == "-") return std::nullopt;
  ++labelled;
  confusion[judgement][decision] += 1;
  const auto agrees = LabelAgrees(judgement, decision);
  if (!agrees) return agrees;
  ++compared;
  if (*agrees) ++agreed;
  return agrees;
}

int AgreementTally::Count(const std::string& judgement, const std::string& decision) const {
  const auto row = confusion.find(judgement);
  if (row == confusion.end()) return 0;
  const auto cell = row->second.find(decision);
  return cell == row->second.end() ? 0 : cell->second;
}

std::optional<double> AgreementTally::Rate() const {
  if (compared == 0) return std::nullopt;
  return static_cast<double>(agreed) / compared;
}

}  // namespace motive
