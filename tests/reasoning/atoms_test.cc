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
  EXPECT_NE(message("in_storage(spoon)").find("unknown object 'spoon'"), std::string::npos);
  EXPECT_NE(message("cooked(bowl)").find("not an ingredient"), std::string::npos);
  EXPECT_NE(message("in(bowl,tomato_soup_can)").find("not an ingredient"), std::string::npos);
  EXPECT_NE(message("on_table(bowl)").find("unknown predicate"), std::string::npos);
  EXPECT_NE(message("in_storage(bowl,bowl)").find("one object"), std::string::npos);
  EXPECT_TRUE(IsRegionAtom(domain, "on_stove(bowl)"));
  EXPECT_FALSE(IsRegionAtom(domain, "cooked(tomato_soup_can)"));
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
