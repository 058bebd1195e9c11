// Plain-text tables with aligned columns for terminal output.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace motive {

/// "1 task", "24 tasks": a count with its noun in the number the count needs
/// (`plural` defaults to the singular plus "s").
std::string Counted(long long count, const std::string& singular, const std::string& plural = "");

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void AddRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void Print(std::ostream& out) const;
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace motive
