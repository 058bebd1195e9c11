// Named numeric parameters with ranges, declared once per parameter struct,
// so that the shell's `set beta 8` and `show params` need no hand-written
// switch (after OMPL's declareParam).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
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

/// The parameters of a struct `P`, each declared once — its name, where it
/// lives in P, its range and its help — from which the struct's ParamSet,
/// the struct from a ParamSet, and setting one by name all follow (after
/// OMPL's declareParam(name, setter, getter)). A double member takes any
/// value in range, an int member whole numbers, a bool member 0 or 1.
template <class P>
class ParamTable {
 public:
  /// A member of P: `field` is a pointer to it (&P::beta), or a function
  /// giving a reference to it in a P (for nested members).
  template <class Field>
  ParamTable& Add(std::string name, Field field, double min, double max, std::string help) {
    using Ref = decltype(Access(field, std::declval<P&>()));
    using T = std::remove_reference_t<Ref>;
    static_assert(std::is_same_v<T, double> || std::is_same_v<T, int> || std::is_same_v<T, bool>,
                  "a parameter is a double, an int or a bool");
    Entry e;
    e.name = std::move(name);
    e.min = min;
    e.max = max;
    e.help = std::move(help);
    e.integer = !std::is_same_v<T, double>;
    e.get = [field](const P& p) {
      const T& v = Access(field, const_cast<P&>(p));
      if constexpr (std::is_same_v<T, bool>) return v ? 1.0 : 0.0;
      else return static_cast<double>(v);
    };
    e.set = [field](P& p, double value) {
      T& v = Access(field, p);
      if constexpr (std::is_same_v<T, bool>) v = value != 0.0;
      else if constexpr (std::is_same_v<T, int>) v = static_cast<int>(value);
      else v = value;
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// Every parameter with its value in `params`, in the order of declaration.
  ParamSet ToParamSet(const P& params) const {
    ParamSet set;
    for (const Entry& e : entries_) set.Declare(e.name, e.get(params), e.min, e.max, e.help, e.integer);
    return set;
  }
  /// `base` with the values of `set` for the parameters it holds.
  P FromParamSet(const ParamSet& set, P base = P()) const {
    for (const Entry& e : entries_)
      if (set.Has(e.name)) e.set(base, set.Get(e.name));
    return base;
  }
  /// Sets one parameter of `params`, with ParamSet::Set's checks.
  void Set(P& params, std::string_view name, double value) const {
    ParamSet set = ToParamSet(params);
    set.Set(name, value);
    params = FromParamSet(set, params);
  }

 private:
  template <class T>
  static T& Access(T P::*member, P& p) {
    return p.*member;
  }
  template <class F, class = std::enable_if_t<!std::is_member_object_pointer_v<F>>>
  static auto& Access(const F& f, P& p) {
    return f(p);
  }
  struct Entry {
    std::string name;
    double min = 0.0;
    double max = 0.0;
    std::string help;
    bool integer = false;
    std::function<double(const P&)> get;
    std::function<void(P&, double)> set;
  };
  std::vector<Entry> entries_;
};

}  // namespace motive
