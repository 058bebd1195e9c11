// Named numeric parameters with ranges, declared once per parameter struct,
// so that the shell's `set beta 8` and `show params` need no hand-written
// switch (after OMPL's declareParam).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace motive {

/// One named parameter: its current value, the closed range it may take and
/// a one-line help text.
struct ParamSpec {
  std::string name;
  double value = 0.0;
  double min = 0.0;
  double max = 0.0;
  bool integer = false;  ///< only whole numbers are accepted
  std::string help;
};

/// An ordered list of named parameters. Names are unique.
class ParamSet {
 public:
  /// Adds a parameter. Throws std::invalid_argument on a duplicate name, an
  /// empty range or a default outside its range.
  void Declare(std::string name, double value, double min, double max, std::string help,
               bool integer = false);

  bool Has(std::string_view name) const;
  /// The value of `name`; throws std::out_of_range naming the known parameters.
  double Get(std::string_view name) const;
  /// Sets `name`; throws std::out_of_range for an unknown name and
  /// std::invalid_argument for a value outside the range (or not whole).
  void Set(std::string_view name, double value);
  /// Sets `name` from text such as "8" or "0.25", with the same checks.
  void SetFromString(std::string_view name, std::string_view text);

  const ParamSpec& Spec(std::string_view name) const;
  const std::vector<ParamSpec>& List() const { return specs_; }
  /// Appends the parameters of `other`; throws on a name both hold.
  void Merge(const ParamSet& other);

 private:
  ParamSpec* FindMutable(std::string_view name);
  const ParamSpec* Find(std::string_view name) const;
  std::vector<ParamSpec> specs_;
};

}  // namespace motive
