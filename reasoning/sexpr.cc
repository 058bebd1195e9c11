#include "reasoning/sexpr.h"

#include <cctype>

namespace motive::pddl {

SExpr SExprReader::ReadDocument() {
  SkipSpace();
  if (at_ >= text_.size()) Fail(line_, "empty file: expected (define ...)");
  SExpr root = Read();
  SkipSpace();
  if (at_ < text_.size()) Fail(line_, "unexpected text after the closing parenthesis of (define ...)");
  return root;
}

void SExprReader::Fail(int line, const std::string& what) const {
  throw PddlError(file_ + ": line " + std::to_string(line) + ": " + what);
}

void SExprReader::SkipSpace() {
  while (at_ < text_.size()) {
    const char c = text_[at_];
    if (c == '\n') {
      ++line_;
      ++at_;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++at_;
    } else if (c == ';') {
      while (at_ < text_.size() && text_[at_] != '\n') ++at_;
    } else {
      return;
    }
  }
}

SExpr SExprReader::Read() {
  SkipSpace();
  SExpr expr;
  expr.line = line_;
  if (at_ >= text_.size()) Fail(line_, "unexpected end of file (a parenthesis is not closed)");
  const char c = text_[at_];
  if (c == ')') Fail(line_, "unexpected ')'");
  if (c == '(') {
    ++at_;
    expr.is_list = true;
    for (;;) {
      SkipSpace();
      if (at_ >= text_.size())
        Fail(expr.line, "the parenthesis opened here is never closed");
      if (text_[at_] == ')') {
        ++at_;
        return expr;
      }
      expr.items.push_back(Read());
    }
  }
  while (at_ < text_.size()) {
    const char d = text_[at_];
    if (d == '(' || d == ')' || d == ';' || std::isspace(static_cast<unsigned char>(d))) break;
    expr.token.push_back(d);
    ++at_;
  }
  return expr;
}

}  // namespace motive::pddl
