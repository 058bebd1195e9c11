// demo.json's ground truth (FORMATS.md): goal atoms parse, and against the
// domain each is an atom of its vocabulary and blocking_object one of its
// objects; and the names domain.json gives objects and region predicates are
// names atoms can use.
#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace motive {
namespace {

const Domain& MiniDomain() {
  static const Domain domain = ParseDomainJson(testing::MiniDomainJson(), "domain.json");
  return domain;
}

std::string DemoJson(const std::string& goal, const std::string& blocking = "\"cracker_box\"") {
  return R"({"fps": 30, "num_frames": 4, "goal": )" + goal + R"(, "blocking_object": )" + blocking + "}";
}

/// The BundleError's message; empty when `read` accepts.
template <class Read>
std::string ErrorOf(const Read& read) {
  try {
    read();
  } catch (const BundleError& e) {
    return e.what();
  }
  return {};
}

std::string DemoError(const std::string& text, const Domain* domain) {
  return ErrorOf([&] { (void)ParseDemoJson(text, "demos/000007/demo.json", "000007", domain); });
}

TEST(DemoJson, GroundTruthIsCheckedAgainstTheDomain) {
  const std::string good =
      DemoJson(R"js(["in_workspace(bowl)", "in(tomato_soup_can,bowl)", "in_workspace(bowl)"])js");
  const DemoInfo info = ParseDemoJson(good, "demo.json", "000007", &MiniDomain());
  EXPECT_EQ(info.goal, (std::vector<std::string>{"in(tomato_soup_can,bowl)", "in_workspace(bowl)"}))
      << "sorted, and an atom listed twice counts once";
  EXPECT_EQ(info.blocking_object, "cracker_box");

  const std::string toaster =
      DemoJson(R"js(["in_workspace(bowl)", "cooked(tomato_soup_can)", "in_storage(toaster)"])js");
  EXPECT_EQ(DemoError(toaster, &MiniDomain()),
            "demos/000007/demo.json: goal[2] \"in_storage(toaster)\": toaster is not an object of domain.json");
  EXPECT_EQ(DemoError(DemoJson(R"js(["in(bowl,bowl)"])js"), &MiniDomain()),
            "demos/000007/demo.json: goal[0] \"in(bowl,bowl)\": bowl is not an ingredient in domain.json");
  EXPECT_EQ(DemoError(DemoJson(R"js(["in_workspace(bowl)"])js", "\"toaster\""), &MiniDomain()),
            "demos/000007/demo.json: blocking_object \"toaster\" is not an object of domain.json");
  // Without a domain (the fuzz target's call), names are not checked, syntax is.
  EXPECT_EQ(DemoError(toaster, nullptr), "");
  EXPECT_EQ(DemoError(DemoJson(R"js(["in_storage(toaster)"])js", "\"toaster\""), nullptr), "");
}

TEST(DemoJson, MalformedGoalsAndEmptyBlockingObjectsAreRefusedWithOrWithoutADomain) {
  for (const Domain* domain : {static_cast<const Domain*>(nullptr), &MiniDomain()}) {
    EXPECT_EQ(DemoError(DemoJson(R"js(["in_workspace(bowl)", "in_storage(cracker_box"])js"), domain),
              "demos/000007/demo.json: goal[1] \"in_storage(cracker_box\": malformed atom: expected name(arg) or "
              "name(a,b)");
    EXPECT_EQ(DemoError(DemoJson(R"js(["in_storage( bowl)"])js"), domain),
              "demos/000007/demo.json: goal[0] \"in_storage( bowl)\": malformed atom: unexpected character ' ' "
              "(atoms are written name(arg) or name(a,b), no spaces)");
    EXPECT_EQ(DemoError(DemoJson(R"js(["in_workspace(bowl)", 7])js"), domain),
              "demos/000007/demo.json: goal[1] must be a string, found number");
    EXPECT_EQ(DemoError(DemoJson(R"js(["in_workspace(bowl)"])js", "\"\""), domain),
              "demos/000007/demo.json: blocking_object is empty (name an object of domain.json, or leave the key "
              "out)");
    // Whatever the atom holds, the message stays one line of bounded length.
    const std::string long_atom = "in_storage(" + std::string(5000, 'x') + "\\n)";
    const std::string message = DemoError(DemoJson("[\"" + long_atom + "\"]"), domain);
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_LT(message.size(), 300u) << message;
    EXPECT_NE(message.find("goal[0] \"in_storage(xxx"), std::string::npos) << message;
  }
  const DemoInfo none = ParseDemoJson(R"({"fps": 30, "num_frames": 4})", "demo.json", "000007", &MiniDomain());
  EXPECT_FALSE(none.has_goal);
  EXPECT_EQ(none.blocking_object, "");
  EXPECT_TRUE(ParseDemoJson(DemoJson("[]"), "demo.json", "000007", &MiniDomain()).has_goal);
}

std::string DomainError(const std::string& from, const std::string& to) {
  std::string text = testing::MiniDomainJson();
  text.replace(text.find(from), from.size(), to);
  return ErrorOf([&] { (void)ParseDomainJson(text, "domain.json"); });
}

TEST(DomainJson, ObjectAndPredicateNamesAreNamesAtomsCanUse) {
  EXPECT_EQ(DomainError("\"bowl\":", "\"bowl#2\":"),
            "domain.json: objects: \"bowl#2\" is not an object name: letters, digits, '_', '-' and '.' only (atoms "
            "name objects, as in in_storage(cracker_box))");
  EXPECT_EQ(DomainError("\"cracker_box\":", "\"\":"),
            "domain.json: objects: \"\" is not an object name: letters, digits, '_', '-' and '.' only (atoms name "
            "objects, as in in_storage(cracker_box))");
  EXPECT_EQ(DomainError("\"in_storage\":", "\"in storage\":"),
            "domain.json: region_predicates: \"in storage\" is not a predicate name: letters, digits, '_', '-' and "
            "'.' only (atoms name predicates, as in in_storage(cracker_box))");
  EXPECT_EQ(DomainError("\"in_storage\":", "\"cooked\":"),
            "domain.json: region_predicates.cooked: \"cooked\" is the built-in predicate cooked(X) (FORMATS.md, "
            "Atoms); choose another name");
  EXPECT_EQ(DomainError("\"bowl\":", "\"bowl-2.v1\":"), "") << "YCB-like names stay valid";
}

}  // namespace
}  // namespace motive
