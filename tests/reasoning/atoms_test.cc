#include "reasoning/atoms.h"

#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

TEST(AtomsTest, ParsesAndFormatsOneAndTwoArguments) {
  const Atom one = ParseAtom("in_storage(cracker_box)");
  EXPECT_EQ(one.name, "in_storage");
  EXPECT_EQ(one.args, std::vector<std::string>{"cracker_box"});
  const Atom two = ParseAtom("in(tomato_soup_can,bowl)");
  EXPECT_EQ(two.args, (std::vector<std::string>{"tomato_soup_can", "bowl"}));
  EXPECT_EQ(FormatAtom(two), "in(tomato_soup_can,bowl)");
  EXPECT_EQ(MakeAtom("cooked", "tomato_soup_can"), "cooked(tomato_soup_can)");
  EXPECT_EQ(ParseAtom(MakeAtom("in", "a", "b")), (Atom{"in", {"a", "b"}}));
}

TEST(AtomsTest, RejectsMalformedAtoms) {
  for (const char* bad : {"", "in_storage", "in_storage(", "in_storage()", "(box)", "in(a, b)",
                          "in(a,,b)", "in(a,b,c)", "in storage(box)", "in(a,b))x"}) {
    EXPECT_THROW(ParseAtom(bad), std::invalid_argument) << bad;
  }
}

TEST(AtomsTest, VocabularyOfTheKitchenDomain) {
  const Domain domain = test::KitchenDomain();
  const std::vector<std::string> vocabulary = AtomVocabulary(domain);
  // 3 region predicates × 4 objects + cooked and in(·,bowl) for the one ingredient.
  EXPECT_EQ(vocabulary.size(), 3u * 4u + 2u);
  EXPECT_TRUE(std::is_sorted(vocabulary.begin(), vocabulary.end()));
  EXPECT_TRUE(SetContains(vocabulary, "in(tomato_soup_can,bowl)"));
  EXPECT_TRUE(SetContains(vocabulary, "on_stove(bowl)"));
  EXPECT_TRUE(SetContains(vocabulary, "cooked(tomato_soup_can)"));
  EXPECT_FALSE(SetContains(vocabulary, "cooked(bowl)"));
  for (const auto& atom : vocabulary) EXPECT_TRUE(IsValidAtom(domain, atom)) << atom;
}

TEST(AtomsTest, ValidationExplainsWhatIsWrong) {
  const Domain domain = test::KitchenDomain();
  const auto message = [&](const char* atom) {
    try {
      ValidateAtom(domain, atom);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("in_storage(spoon)").find("spoon is not an object of domain"), std::string::npos);
  EXPECT_NE(message("cooked(bowl)").find("not an ingredient"), std::string::npos);
  EXPECT_NE(message("in(bowl,tomato_soup_can)").find("not an ingredient"), std::string::npos);
  EXPECT_NE(message("on_table(bowl)").find("on_table is not a predicate of domain"), std::string::npos);
  EXPECT_NE(message("in_storage(bowl,bowl)").find("one object"), std::string::npos);
  EXPECT_TRUE(IsRegionAtom(domain, "on_stove(bowl)"));
  EXPECT_FALSE(IsRegionAtom(domain, "cooked(tomato_soup_can)"));
}

// The reasons without the atom, for messages that quote it themselves (the
// bundle reader: goal[2] "in_storage(toaster)": toaster is not an object of domain.json).
TEST(AtomsTest, ProblemsSayWhyWithoutRepeatingTheAtom) {
  const Domain domain = test::KitchenDomain();
  const auto problem = [&](const char* atom) { return AtomProblem(domain, atom, "domain.json"); };
  for (const auto& atom : AtomVocabulary(domain)) EXPECT_EQ(AtomProblem(domain, atom, "domain.json"), "") << atom;
  EXPECT_EQ(problem("in_storage(cracker_box"), "malformed atom: expected name(arg) or name(a,b)");
  EXPECT_EQ(problem("in_storage(toaster)"), "toaster is not an object of domain.json");
  EXPECT_EQ(problem("in(toaster,bowl)"), "toaster is not an object of domain.json");
  EXPECT_EQ(problem("cooked(bowl)"), "bowl is not an ingredient in domain.json");
  EXPECT_EQ(problem("in(tomato_soup_can,cracker_box)"), "cracker_box is not a container in domain.json");
  EXPECT_EQ(problem("cooked(tomato_soup_can,bowl)"), "cooked takes one ingredient, not 2 arguments");
  EXPECT_EQ(problem("in(tomato_soup_can)"), "in takes an ingredient and a container, not 1 argument");
  EXPECT_EQ(problem("in_storage(bowl,bowl)"), "in_storage takes one object, not 2 arguments");
  const std::string unknown = problem("on_table(bowl)");
  EXPECT_EQ(unknown.rfind("on_table is not a predicate of domain.json (its predicates: in_workspace, ", 0), 0u)
      << unknown;
  EXPECT_NE(unknown.find("in, cooked)"), std::string::npos) << unknown;
  // A newline or a byte of UTF-8 is named, not copied into a one-line message.
  EXPECT_EQ(AtomSyntaxProblem("in_storage(box\n)"),
            "unexpected character byte 0x0A (atoms are written name(arg) or name(a,b), no spaces)");
  EXPECT_EQ(AtomSyntaxProblem("in_storage(box\n)").find('\n'), std::string::npos);
  EXPECT_NE(AtomSyntaxProblem("in_storage(bo\xc3\xa9te)").find("byte 0xC3"), std::string::npos);
  EXPECT_EQ(AtomSyntaxProblem("in(a,b)"), "");
  EXPECT_TRUE(IsAtomName("cracker_box"));
  EXPECT_TRUE(IsAtomName("obj-2.v1"));
  EXPECT_FALSE(IsAtomName(""));
  EXPECT_FALSE(IsAtomName("box#1"));
  EXPECT_FALSE(IsAtomName("cracker box"));
}

TEST(AtomsTest, GroundTruthOutsideTheDomainIsNamed) {
  const Domain domain = test::KitchenDomain();
  DemoInfo info;
  info.goal = {"in(tomato_soup_can,bowl)", "in_storage(cracker_box)"};
  info.blocking_object = "cracker_box";
  EXPECT_EQ(GroundTruthProblem(domain, info), "");
  info.blocking_object.clear();
  EXPECT_EQ(GroundTruthProblem(domain, info), "") << "no blocking object";
  info.blocking_object = "toaster";
  EXPECT_EQ(GroundTruthProblem(domain, info), "blocking object 'toaster' is not an object of domain test_kitchen");
  info.goal.push_back("in_storage(toaster)");
  EXPECT_EQ(GroundTruthProblem(domain, info),
            "goal atom 'in_storage(toaster)': toaster is not an object of domain test_kitchen");
  info.goal = {"in_storage(\ncracker_box"};
  EXPECT_EQ(GroundTruthProblem(domain, info),
            "goal atom 'in_storage(\\x0Acracker_box': malformed atom: expected name(arg) or name(a,b)");
}

TEST(AtomsTest, SortedSetHelpers) {
  const auto a = SortedUnique({"c(x)", "a(x)", "c(x)"});
  EXPECT_EQ(a, (std::vector<std::string>{"a(x)", "c(x)"}));
  const std::vector<std::string> b = {"b(x)", "c(x)"};
  EXPECT_EQ(SetUnion(a, b), (std::vector<std::string>{"a(x)", "b(x)", "c(x)"}));
  EXPECT_EQ(SetDifference(a, b), (std::vector<std::string>{"a(x)"}));
  EXPECT_EQ(SetIntersection(a, b), (std::vector<std::string>{"c(x)"}));
  EXPECT_TRUE(AtomInvolves("in(tomato_soup_can,bowl)", "bowl"));
  EXPECT_FALSE(AtomInvolves("in(tomato_soup_can,bowl)", "bow"));
}

}  // namespace
}  // namespace motive
