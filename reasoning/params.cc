#include "reasoning/params.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace motive {

namespace {

std::string KnownNames(const std::vector<ParamSpec>& specs) {
  std::string names;
  for (const auto& s : specs) {
    if (!names.empty()) names += ", ";
    names += s.name;
  }
  return names;
}

std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

void CheckValue(const ParamSpec& spec, double value) {
  if (!std::isfinite(value) || value < spec.min || value > spec.max) {
    throw std::invalid_argument("parameter " + spec.name + " = " + FormatNumber(value) +
                                " is outside its range [" + FormatNumber(spec.min) + ", " +
                                FormatNumber(spec.max) + "]");
  }
  if (spec.integer && std::floor(value) != value) {
    throw std::invalid_argument("parameter " + spec.name + " takes whole numbers, not " +
                                FormatNumber(value));
  }
}

}  // namespace

void ParamSet::Declare(std::string name, double value, double min, double max, std::string help,
                       bool integer) {
  if (name.empty()) throw std::invalid_argument("ParamSet::Declare: empty parameter name");
  if (Find(name)) throw std::invalid_argument("ParamSet::Declare: duplicate parameter " + name);
  if (!(min <= max)) throw std::invalid_argument("ParamSet::Declare: empty range for " + name);
  ParamSpec spec{std::move(name), value, min, max, integer, std::move(help)};
  CheckValue(spec, value);
  specs_.push_back(std::move(spec));
}

const ParamSpec* ParamSet::Find(std::string_view name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

ParamSpec* ParamSet::FindMutable(std::string_view name) {
  for (auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

bool ParamSet::Has(std::string_view name) const { return Find(name) != nullptr; }

const ParamSpec& ParamSet::Spec(std::string_view name) const {
  const ParamSpec* spec = Find(name);
  if (!spec) {
    throw std::out_of_range("unknown parameter " + std::string(name) +
                            " (known: " + KnownNames(specs_) + ")");
  }
  return *spec;
}

double ParamSet::Get(std::string_view name) const { return Spec(name).value; }

void ParamSet::Set(std::string_view name, double value) {
  ParamSpec* spec = FindMutable(name);
  if (!spec) {
    Spec(name);  // throws with the list of known names
    return;
  }
  CheckValue(*spec, value);
  spec->value = value;
}

void ParamSet::SetFromString(std::string_view name, std::string_view text) {
  const std::string copy(text);
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || errno == ERANGE) {
    throw std::invalid_argument("parameter " + std::string(name) + ": '" + copy +
                                "' is not a number");
  }
  Set(name, value);
}

void ParamSet::Merge(const ParamSet& other) {
  for (const auto& s : other.specs_) {
    if (Find(s.name)) throw std::invalid_argument("ParamSet::Merge: duplicate parameter " + s.name);
  }
  specs_.insert(specs_.end(), other.specs_.begin(), other.specs_.end());
}

}  // namespace motive
