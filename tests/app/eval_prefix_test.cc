// `motive eval --prefix`: every method scored with each segment seen only
// up to a fraction of its frames, on the small generated sample of
// eval_test.cc (24 tasks with one demo each).
#include "app/cli.h"
#include "common/mini_bundle.h"
#include "tests/app/kitchen_project.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::RunInProcess;

class EvalPrefixTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("eval_prefix");
    db_ = testing::TwentyFourTaskProject(dir_);
  }
  /// The eval tests' short planner budget, and a recognition every 10th frame (ours' prefix posterior; a
  /// third of the planning time of every frame's).
  std::vector<std::string> Args(std::vector<std::string> args, const std::string& jobs = "2") const {
    args.insert(args.end(), {"--db", db_, "--set", "planner_iterations=300", "--set", "recognition_stride=10",
                             "--jobs", jobs});
    return args;
  }
  fs::path dir_;
  std::string db_;
};

TEST_F(EvalPrefixTest, RefusesFractionsOutsideZeroToOneNamingThem) {
  for (const char* bad : {"0", "1.5", "-0.25", "abc", "0.5x", "nan", "inf"}) {
    const auto r = RunInProcess(Args({"eval", "--methods", "final-state", "--prefix", std::string("0.5,") + bad}));
    EXPECT_EQ(r.code, 2) << bad << ": a usage error";
    EXPECT_NE(r.err.find(std::string("--prefix \"") + bad + "\" is not a fraction in (0, 1]"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "");
  }
  const auto empty = RunInProcess(Args({"eval", "--methods", "final-state", "--prefix", "0.5,,1"}));
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("--prefix \"\" is not a fraction in (0, 1]"), std::string::npos) << empty.err;
}

TEST_F(EvalPrefixTest, JsonCarriesThePrefixScoresAndTheWholePrefixIsThePlainScore) {
  const std::vector<std::string> eval = {"eval", "--splits", "2", "--seed", "3", "--methods",
                                         "final-state,task-predicates,dgm,ours", "--format", "json",
                                         "--prefix", "1,0.25,0.5,0.50"};  // sorted, without repeats
  const auto r = RunInProcess(Args(eval));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // What eval prints without --prefix stays as it was (the baselines that need no planning: quick).
  const auto plain = RunInProcess(Args({"eval", "--splits", "2", "--seed", "3", "--methods",
                                        "final-state,task-predicates,dgm", "--format", "json"}));
  ASSERT_EQ(plain.code, 0) << plain.err;
  const auto pj = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(pj.contains("prefix"));
  for (const char* m : {"final-state", "task-predicates", "dgm"}) EXPECT_EQ(j["methods"][m], pj["methods"][m]) << m;
  ASSERT_TRUE(j.contains("prefix"));
  const auto& p = j["prefix"];
  EXPECT_EQ(p["fractions"], nlohmann::json({0.25, 0.5, 1.0}));
  for (const char* m : {"final-state", "task-predicates", "dgm", "ours"}) {
    const auto& per_fraction = p["methods"][m];
    ASSERT_EQ(per_fraction.size(), 3u) << m;
    EXPECT_EQ(per_fraction[2]["fraction"], 1.0);
    for (const char* metric : {"precision", "recall", "f1", "f1_blk", "success"})
      EXPECT_EQ(per_fraction[2][metric], j["methods"][m][metric]) << m << " " << metric << " at the whole prefix";
    EXPECT_EQ(per_fraction[2]["per_split"], j["methods"][m]["per_split"]) << m;
    EXPECT_EQ(per_fraction[2]["std"], j["methods"][m]["std"]) << m;
  }
  // A quarter of the way, the baselines have seen few objects arrive.
  EXPECT_LT(p["methods"]["task-predicates"][0]["recall"].get<double>(),
            j["methods"]["task-predicates"]["recall"].get<double>());
  ASSERT_TRUE(p["ours_median_recognized_fraction"].is_number()) << p.dump();
  EXPECT_GE(p["ours_median_recognized_fraction"].get<double>(), 0.0);
  EXPECT_LE(p["ours_median_recognized_fraction"].get<double>(), 1.0);
  EXPECT_GT(p["recognized_segments"].get<int>(), 0);
  EXPECT_NE(r.err.find("s cutting 48 prefix demos"), std::string::npos) << r.err;

  // The same seed on one thread: the same numbers.
  const auto again = RunInProcess(Args(eval, "1"));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["prefix"], p);
}

TEST_F(EvalPrefixTest, TableCsvAndChartShowThePrefixes) {
  const std::string chart = (dir_ / "chart.png").string();
  const auto r = RunInProcess(Args({"eval", "--splits", "1", "--methods", "task-predicates,ours", "--prefix", "0.5,1",
                                    "--chart", chart}));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("F1_blk and success with each segment seen only up to a fraction of its frames"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("0.5     Task Pred."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1       Ours"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Ours: median recognized_fraction "), std::string::npos) << r.out;
  const cv::Mat image = cv::imread(chart);
  ASSERT_FALSE(image.empty()) << chart;
  EXPECT_EQ(image.rows, 920) << "the chart gains the panel of success against prefix";

  const auto csv = RunInProcess(Args({"eval", "--splits", "1", "--methods", "task-predicates,ours", "--prefix", "0.5,1",
                                      "--format", "csv"}));
  ASSERT_EQ(csv.code, 0) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')),
            "method,precision,recall,f1,f1_blk,success,precision_std,recall_std,f1_std,f1_blk_std,success_std,prefix");
  EXPECT_NE(csv.out.find("\nours,"), std::string::npos);
  EXPECT_NE(csv.out.find(",0.5\n"), std::string::npos) << csv.out;
  EXPECT_NE(csv.err.find("Ours: median recognized_fraction "), std::string::npos) << csv.err;

  // Without --prefix, the chart keeps its size.
  const std::string plain_chart = (dir_ / "plain.png").string();
  const auto plain =
      RunInProcess(Args({"eval", "--splits", "1", "--methods", "task-predicates", "--chart", plain_chart}));
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.out.find("prefix"), std::string::npos) << plain.out;
  EXPECT_EQ(cv::imread(plain_chart).rows, 540);
}

}  // namespace
}  // namespace motive
