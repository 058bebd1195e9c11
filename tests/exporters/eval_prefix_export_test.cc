// The prefix evaluation's forms (docs/formats-extra.md): the JSON "prefix"
// object, the CSV's prefix column, the table, and the chart's panel of
// success against the prefix, whose texts overlap none another.
#include "exporters/eval_export.h"

#include "tests/exporters/chart_text_boxes.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

const std::vector<std::string> kMethods = {"final-state", "task-predicates", "rnn", "dgm", "ours-no-motion", "ours"};

GoalScores Scores(double value) {
  GoalScores s;
  s.precision = s.recall = s.f1 = s.f1_blk = s.success = value;
  return s;
}

EvaluationResult PrefixResult(bool prefixes, double value = 0.5) {
  EvaluationResult r;
  r.splits = 2;
  for (const std::string& name : kMethods) {
    MethodEvaluation m;
    m.method = name;
    m.mean = Scores(value);
    m.std = Scores(0.1);
    m.per_split = {Scores(value), Scores(value)};
    if (prefixes) {
      for (double f : {0.25, 0.5, 1.0}) {
        PrefixScores p;
        p.fraction = f;
        p.mean = Scores(f == 1.0 ? value : f);
        p.std = Scores(0.05);
        p.per_split = {p.mean, p.mean};
        m.prefixes.push_back(p);
      }
      m.decides_on_prefixes = name == "ours";
      if (name == "ours") m.recognized_fractions = {0.1, 0.3, 0.4, 0.8};
    }
    r.methods.push_back(m);
  }
  if (prefixes) r.prefix_fractions = {0.25, 0.5, 1.0};
  return r;
}

TEST(EvalPrefixExport, JsonHasThePrefixObjectOnlyWithPrefixes) {
  EXPECT_FALSE(EvalJson(PrefixResult(false)).contains("prefix"));
  const nlohmann::json j = EvalJson(PrefixResult(true));
  ASSERT_TRUE(j.contains("prefix"));
  const auto& p = j["prefix"];
  EXPECT_EQ(p["fractions"], nlohmann::json({0.25, 0.5, 1.0}));
  ASSERT_EQ(p["methods"].size(), kMethods.size());
  const auto& ours = p["methods"]["ours"];
  ASSERT_EQ(ours.size(), 3u);
  EXPECT_EQ(ours[0]["fraction"], 0.25);
  EXPECT_DOUBLE_EQ(ours[0]["success"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(ours[2]["f1_blk"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(ours[2]["std"]["success"].get<double>(), 0.05);
  EXPECT_EQ(ours[2]["per_split"].size(), 2u);
  EXPECT_DOUBLE_EQ(p["ours_median_recognized_fraction"].get<double>(), 0.35);
  EXPECT_EQ(p["recognized_segments"], 4);
  EXPECT_EQ(p["unrecognized_segments"], 0);
  // What FORMATS.md lists is unchanged.
  EXPECT_EQ(j["methods"], EvalJson(PrefixResult(false))["methods"]);
}

TEST(EvalPrefixExport, CsvGainsAPrefixColumnOnlyWithPrefixes) {
  const std::string plain = EvalCsv(PrefixResult(false));
  EXPECT_EQ(plain.substr(0, plain.find('\n')),
            "method,precision,recall,f1,f1_blk,success,precision_std,recall_std,f1_std,f1_blk_std,success_std");
  std::istringstream in(EvalCsv(PrefixResult(true)));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1 + kMethods.size() * 4);
  EXPECT_EQ(lines[0], "method,precision,recall,f1,f1_blk,success,precision_std,recall_std,f1_std,f1_blk_std,"
                      "success_std,prefix");
  EXPECT_EQ(lines[1], "final-state,0.5,0.5,0.5,0.5,0.5,0.1,0.1,0.1,0.1,0.1,");
  EXPECT_EQ(lines[7], "final-state,0.25,0.25,0.25,0.25,0.25,0.05,0.05,0.05,0.05,0.05,0.25");
  EXPECT_EQ(lines.back(), "ours,0.5,0.5,0.5,0.5,0.5,0.05,0.05,0.05,0.05,0.05,1");
}

TEST(EvalPrefixExport, TableHasARowPerPrefixAndMethodAndOursMedian) {
  EXPECT_EQ(EvalPrefixTable(PrefixResult(false)), "");
  const std::string table = EvalPrefixTable(PrefixResult(true));
  EXPECT_NE(table.find("prefix  method"), std::string::npos) << table;
  EXPECT_NE(table.find("0.25    Final State  0.25 ± 0.05  0.25 ± 0.05"), std::string::npos) << table;
  EXPECT_NE(table.find("1       Ours         0.50 ± 0.05  0.50 ± 0.05"), std::string::npos) << table;
  EXPECT_NE(table.find("Ours: median recognized_fraction 0.35 over 4 test decisions with a recognition"),
            std::string::npos)
      << table;
  const std::string markdown = EvalPrefixMarkdown(PrefixResult(true));
  EXPECT_NE(markdown.find("| 0.5 | DGM | 0.50 ± 0.05 | 0.50 ± 0.05 |"), std::string::npos) << markdown;
  // No recognition at all says why, and that ours then decides as on the full demo.
  EvaluationResult none = PrefixResult(true);
  none.methods.back().recognized_fractions.clear();
  EXPECT_NE(EvalPrefixNote(none).find("no test decision has a recognition"), std::string::npos);
}

void ExpectNoPrefixOverlap(const EvaluationResult& r, size_t texts, int rows, const std::string& what) {
  std::vector<cv::Rect> boxes;
  const cv::Mat image = DrawEvalChart(r, &boxes);
  ASSERT_EQ(image.rows, rows) << what;
  ASSERT_EQ(image.cols, 900) << what;
  ASSERT_EQ(boxes.size(), texts) << what;
  testing::ExpectTextBoxesInsideAndApart(image, boxes, what);
}

TEST(EvalPrefixExport, ChartGainsAPanelOfSuccessAgainstPrefixWithoutOverlaps) {
  ExpectNoPrefixOverlap(PrefixResult(false), 31, 540, "without prefixes");
  // The bars' 31, the panel's title, 6 swatches and 6 names, 6 y ticks, 5 x ticks, the x and y labels.
  for (double value : {0.0, 0.5, 1.0})
    ExpectNoPrefixOverlap(PrefixResult(true, value), 31 + 1 + 12 + 6 + 5 + 2, 920, "with prefixes");
  // Each method's line is drawn in its colour, at its success at the whole prefix (x = 1: the plot's right end).
  const cv::Mat image = DrawEvalChart(PrefixResult(true, 1.0));
  const cv::Scalar ours = MethodColour("ours");
  bool found = false;
  for (int y = 540; y < image.rows && !found; ++y) {
    const cv::Vec3b pixel = image.at<cv::Vec3b>(y, 900 - 30);
    found = pixel == cv::Vec3b(static_cast<uchar>(ours[0]), static_cast<uchar>(ours[1]), static_cast<uchar>(ours[2]));
  }
  EXPECT_TRUE(found) << "no pixel of ours' colour at the panel's right edge";
  EXPECT_NE(MethodColour("ours"), MethodColour("dgm"));
}

}  // namespace
}  // namespace motive
