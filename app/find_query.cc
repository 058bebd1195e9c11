#include "app/find_query.h"

#include "app/cli.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace motive {
namespace {

bool IsNumericKey(const std::string& key) {
  return std::find(FindNumericKeys().begin(), FindNumericKeys().end(), key) != FindNumericKeys().end();
}

bool Compare(double value, const FindTerm& t) {
  if (std::isnan(value)) return t.op == FindOp::kNe;
  switch (t.op) {
    case FindOp::kEq: return value == t.number;
    case FindOp::kNe: return value != t.number;
    case FindOp::kLt: return value < t.number;
    case FindOp::kGt: return value > t.number;
    case FindOp::kLe: return value <= t.number;
    case FindOp::kGe: return value >= t.number;
    case FindOp::kContains: return false;
  }
  return false;
}

}  // namespace

const std::vector<std::string>& FindNumericKeys() {
  static const std::vector<std::string> keys = {"margin", "start", "end", "length", "stale", "uncertain", "unreliable",
                                                 "recognized_fraction"};
  return keys;
}

const std::vector<std::string>& FindTextKeys() {
  static const std::vector<std::string> keys = {"demo", "object", "decision", "label", "origin", "task"};
  return keys;
}

std::string FindKeyList() {
  std::string list;
  for (const auto* keys : {&FindTextKeys(), &FindNumericKeys()})
    for (const auto& k : *keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

FindTerm ParseFindTerm(const std::string& text) {
  const size_t at = text.find_first_of("=!<>~");
  if (at == std::string::npos || at == 0)
    throw UsageError("find: \"" + text + "\" is not KEY OP VALUE (OP: = != < > <= >= ~; keys: " + FindKeyList() +
                       ")");
  FindTerm term;
  term.key = text.substr(0, at);
  const std::string rest = text.substr(at);
  static const std::vector<std::pair<std::string, FindOp>> ops = {
      {"!=", FindOp::kNe}, {"<=", FindOp::kLe}, {">=", FindOp::kGe},      {"=", FindOp::kEq},
      {"<", FindOp::kLt},  {">", FindOp::kGt},  {"~", FindOp::kContains}};
  std::string op_text;
  for (const auto& [name, op] : ops)
    if (rest.rfind(name, 0) == 0) {
      term.op = op;
      op_text = name;
      break;
    }
  if (op_text.empty() ||
      (rest.size() > op_text.size() && std::string("=!<>~").find(rest[op_text.size()]) != std::string::npos))
    throw UsageError("find: unknown operator in \"" + text + "\" (use = != < > <= >= ~)");
  term.text = rest.substr(op_text.size());
  const bool known = IsNumericKey(term.key) ||
                     std::find(FindTextKeys().begin(), FindTextKeys().end(), term.key) != FindTextKeys().end();
  if (!known)
    throw UsageError("find: unknown key \"" + term.key + "\" in \"" + text + "\" (keys: " + FindKeyList() + ")");
  if (IsNumericKey(term.key)) {
    if (term.op == FindOp::kContains)
      throw UsageError("find: " + term.key + " is a number; compare it with = != < > <= >=, not ~");
    std::string value = term.text;
    const bool flag = term.key == "stale" || term.key == "uncertain" || term.key == "unreliable";
    if (flag && (value == "yes" || value == "true")) value = "1";
    if (flag && (value == "no" || value == "false")) value = "0";
    if (value == "inf" || value == "∞") {
      term.number = std::numeric_limits<double>::infinity();
    } else {
      size_t used = 0;
      try {
        term.number = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (value.empty() || used != value.size())
        throw UsageError("find: " + term.key + " is a number, not \"" + term.text + "\" (in \"" + text + "\")");
    }
  } else if (term.op != FindOp::kEq && term.op != FindOp::kNe && term.op != FindOp::kContains) {
    throw UsageError("find: " + term.key + " is text; compare it with =, != or ~ (substring), not " + op_text);
  }
  return term;
}

bool Matches(const SegmentRow& row, const FindTerm& t) {
  if (t.key == "margin") return Compare(row.margin, t);
  if (t.key == "start") return Compare(row.start, t);
  if (t.key == "end") return Compare(row.end, t);
  if (t.key == "length") return Compare(row.end - row.start + 1, t);
  if (t.key == "stale") return Compare(row.stale ? 1.0 : 0.0, t);
  if (t.key == "uncertain") return Compare(row.uncertain, t);
  if (t.key == "unreliable") return Compare(row.unreliable, t);
  if (t.key == "recognized_fraction") return Compare(row.recognized_fraction, t);
  // Absent decisions and labels read as "-" (find label=- lists unlabelled segments).
  const std::string wanted = t.text.empty() ? "-" : t.text;
  if (t.key == "task") {
    // task=ATOM: one of the segment's task predicates is ATOM; task=-: it has
    // none; task~TEXT: one contains TEXT; != is the opposite of =.
    bool any = false;
    if (t.op != FindOp::kContains && wanted == "-") {
      any = row.task_predicates.empty();
    } else {
      for (const auto& atom : row.task_predicates)
        any = any || (t.op == FindOp::kContains ? atom.find(t.text) != std::string::npos : atom == wanted);
    }
    return t.op == FindOp::kNe ? !any : any;
  }
  const std::string& value = t.key == "demo"       ? row.demo
                             : t.key == "object"   ? row.object
                             : t.key == "decision" ? row.decision
                             : t.key == "label"    ? row.label
                                                   : row.origin;
  switch (t.op) {
    case FindOp::kEq: return value == wanted;
    case FindOp::kNe: return value != wanted;
    case FindOp::kContains: return value.find(t.text) != std::string::npos;
    default: return false;
  }
}

bool MatchesAll(const SegmentRow& row, const std::vector<FindTerm>& terms) {
  for (const auto& t : terms)
    if (!Matches(row, t)) return false;
  return true;
}

}  // namespace motive
