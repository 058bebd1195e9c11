// The S-expression layer of the PDDL parser (pddl_parser.h): reads a whole
// document into nested lists of tokens with their line numbers, skipping
// comments after ';', and reports errors as PddlError naming file and line.
#pragma once

#include "reasoning/strips.h"

#include <string>
#include <string_view>
#include <vector>

namespace motive::pddl {

/// A token or a parenthesised list of S-expressions.
struct SExpr {
  bool is_list = false;
  std::string token;  ///< for an atom
  std::vector<SExpr> items;
  int line = 1;

  bool IsToken(std::string_view keyword) const { return !is_list && Lower(token) == keyword; }
};

/// Reads one document, `(define ...)`, from `text`; `file` names it in errors.
class SExprReader {
 public:
  SExprReader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  /// The one top-level list of the text; throws PddlError for anything else.
  SExpr ReadDocument();

  /// Throws PddlError: "<file>: line <line>: <what>".
  [[noreturn]] void Fail(int line, const std::string& what) const;

 private:
  void SkipSpace();
  SExpr Read();

  const std::string& text_;
  const std::string& file_;
  size_t at_ = 0;
  int line_ = 1;
};

}  // namespace motive::pddl
