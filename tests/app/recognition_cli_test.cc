// Online intent recognition through the commands: `reason` stores a curve
// with every Eq. 2 decision; `explain` says when the decided hypothesis
// became and stayed the most probable (the frame and fraction its JSON
// carries), `explain --json` carries FORMATS.md's `recognition`, `find`
// selects by `recognized_fraction`, and `recognition_stride=0` computes none.
#include "kitchen_project.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>

namespace motive {
namespace {

using nlohmann::json;
using testing::CommandResult;

class RecognitionCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("recognition_cli");
    db_ = testing::KitchenProjectCopy(dir_);
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  /// (demo, index) → the segment object of `export decisions` for `run` (0: the default).
  std::map<std::pair<std::string, int>, json> Exported(int64_t run = 0) { return testing::ExportedSegments(db_, run); }
  /// The (demo, index) pairs `find TERM` lists.
  std::set<std::pair<std::string, int>> Found(const std::string& term) { return testing::FoundSegments(db_, {term}); }

  std::filesystem::path dir_;
  std::string db_;
};

TEST_F(RecognitionCliTest, EveryEquationTwoDecisionHasACurveThatEndsInTheDecision) {
  int curves = 0;
  for (const auto& [key, s] : Exported()) {
    const json& r = s["recognition"];
    const bool compared = s["decision"] != "none" && !s["unreliable"].get<bool>() && s["margin"].is_number() &&
                          std::isfinite(s["margin"].get<double>());
    if (!r.is_object()) {
      // Easy cases have an infinite (null) margin; an unreliable decision a null one.
      EXPECT_FALSE(compared && s["hypotheses"].size() >= 2) << s.dump(2);
      continue;
    }
    ++curves;
    const auto& frames = r["frames"];
    ASSERT_GE(frames.size(), 2u);
    EXPECT_EQ(frames.front(), s["start_frame"]);
    EXPECT_EQ(frames.back(), s["end_frame"]);
    ASSERT_EQ(r["posterior"]["task"].size(), frames.size());
    ASSERT_EQ(r["posterior"]["motion"].size(), frames.size());
    for (size_t k = 0; k < frames.size(); ++k)
      EXPECT_NEAR(r["posterior"]["task"][k].get<double>() + r["posterior"]["motion"][k].get<double>(), 1.0, 1e-9);
    // The last prefix is the whole segment: its log-odds are the decision's margin.
    const double task = r["posterior"]["task"].back(), motion = r["posterior"]["motion"].back();
    EXPECT_NEAR(std::abs(std::log(task / motion)), s["margin"].get<double>(), 1e-6) << key.first << " " << key.second;
    EXPECT_EQ(task >= motion ? "task" : "motion", s["decision"]);
    ASSERT_TRUE(r["recognized_frame"].is_number()) << r.dump();
    const int start = s["start_frame"], end = s["end_frame"], recognized = r["recognized_frame"];
    EXPECT_GE(recognized, start);
    EXPECT_LE(recognized, end);
    EXPECT_NEAR(r["recognized_fraction"].get<double>(), static_cast<double>(recognized - start) / (end - start), 1e-12);
    EXPECT_EQ(r["cost_source"], "exact planar optimum");
  }
  EXPECT_GT(curves, 0);  // the sample's second demo clears the cracker box out of the way
}

TEST_F(RecognitionCliTest, ExplainSaysWhenTheIntentBecameClearAsItsJsonDoes) {
  int said = 0;
  for (const auto& [key, s] : Exported()) {
    const CommandResult words = Run({"explain", key.first, std::to_string(key.second)});
    ASSERT_EQ(words.code, 0) << words.err;
    const CommandResult j = Run({"explain", key.first, std::to_string(key.second), "--json"});
    ASSERT_EQ(j.code, 0) << j.err;
    const json explained = json::parse(j.out);
    EXPECT_EQ(explained["recognition"], s["recognition"]);
    if (!s["recognition"].is_object()) {
      EXPECT_EQ(words.out.find("Recognition:"), std::string::npos) << words.out;
      continue;
    }
    ++said;
    const std::regex line("Recognition: the (task|motion) hypothesis( \\([a-z_]+\\([a-z_]+\\)\\))? became and stayed the "
                          "most probable at frame ([0-9]+), ([0-9]+) % into the segment; P\\((task|motion) \\| "
                          "ξ_\\{s→t\\}\\) = [0-9.]+ at 0 %, [0-9.]+ at 25 %, [0-9.]+ at 50 %, [0-9.]+ at 75 %, "
                          "([0-9.]+) at 100 % \\(Eq\\. 2 on ([0-9]+) prefixes; C\\*\\(ξ\\(t\\)→g\\) from the exact "
                          "planar optimum\\)\\.\n");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(words.out, m, line)) << words.out;
    const json& r = s["recognition"];
    EXPECT_EQ(m[1].str(), s["decision"].get<std::string>());
    EXPECT_EQ(std::stoi(m[3].str()), r["recognized_frame"].get<int>());
    EXPECT_EQ(std::stoi(m[4].str()), static_cast<int>(std::lround(100 * r["recognized_fraction"].get<double>())));
    const std::string kind = s["decision"];
    EXPECT_NEAR(std::stod(m[6].str()), r["posterior"][kind].back().get<double>(), 0.005);
    EXPECT_EQ(std::stoul(m[7].str()), r["frames"].size());
  }
  EXPECT_GT(said, 0);
}

TEST_F(RecognitionCliTest, FindSelectsByRecognizedFraction) {
  const auto segments = Exported();
  for (const std::string term : {"recognized_fraction>0.8", "recognized_fraction<0.2", "recognized_fraction>=0"}) {
    const std::regex parts("recognized_fraction(>=|<|>)([0-9.]+)");
    std::smatch m;
    ASSERT_TRUE(std::regex_match(term, m, parts));
    const double bound = std::stod(m[2].str());
    std::set<std::pair<std::string, int>> expected;
    for (const auto& [key, s] : segments) {
      const json& r = s["recognition"];
      if (!r.is_object() || !r["recognized_fraction"].is_number()) continue;  // no number matches only !=
      const double f = r["recognized_fraction"];
      if (m[1] == ">=" ? f >= bound : m[1] == "<" ? f < bound : f > bound) expected.insert(key);
    }
    EXPECT_EQ(Found(term), expected) << term;
  }
  // Every segment with a curve, and none without.
  std::set<std::pair<std::string, int>> with_curve;
  for (const auto& [key, s] : segments)
    if (s["recognition"].is_object()) with_curve.insert(key);
  EXPECT_FALSE(with_curve.empty());
  EXPECT_EQ(Found("recognized_fraction>=0"), with_curve);
  // A malformed value is a usage error naming the key.
  const CommandResult bad = Run({"find", "recognized_fraction>late"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("recognized_fraction is a number, not \"late\""), std::string::npos) << bad.err;
}

TEST_F(RecognitionCliTest, StrideZeroComputesNoneAndAStrideKeepsTheEnds) {
  const CommandResult none = Run({"reason", "--all", "--set", "planner_iterations=300", "--set",
                                  "recognition_stride=0", "--jobs", "2"});
  ASSERT_EQ(none.code, 0) << none.err;
  const auto without = Exported();  // the newest run: recognition_stride=0
  const auto with = Exported(1);
  ASSERT_EQ(without.size(), with.size());
  for (const auto& [key, s] : without) {
    EXPECT_TRUE(s["recognition"].is_null()) << key.first << " " << key.second;
    // Recognition changes no decision.
    EXPECT_EQ(s["decision"], with.at(key)["decision"]);
    EXPECT_EQ(s["intended"], with.at(key)["intended"]);
  }
  EXPECT_TRUE(Found("recognized_fraction>=0").empty());

  const CommandResult strided = Run({"reason", "--all", "--set", "planner_iterations=300", "--set",
                                     "recognition_stride=10", "--jobs", "2"});
  ASSERT_EQ(strided.code, 0) << strided.err;
  for (const auto& [key, s] : Exported()) {
    const json& r = s["recognition"];
    if (!r.is_object()) continue;
    const int start = s["start_frame"], end = s["end_frame"];
    std::vector<int> expected;
    for (int f = start; f < end; f += 10) expected.push_back(f);
    expected.push_back(end);
    EXPECT_EQ(r["frames"].get<std::vector<int>>(), expected);
    // The same costs at the frames both evaluated.
    const json& every = with.at(key)["recognition"];
    ASSERT_TRUE(every.is_object());
    for (size_t k = 0; k < expected.size(); ++k) {
      const size_t at = static_cast<size_t>(expected[k] - start);
      EXPECT_NEAR(r["posterior"]["task"][k].get<double>(), every["posterior"]["task"][at].get<double>(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace motive
