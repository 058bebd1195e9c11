// The evaluation chart: no text sits on another (the legend used to cover
// the "1.00" written over the highest bars).
#include "exporters/eval_export.h"

#include "tests/exporters/chart_text_boxes.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace motive {
namespace {

EvaluationResult Result(double value, double spread) {
  EvaluationResult r;
  r.splits = 10;
  for (const char* name : {"final-state", "task-predicates", "rnn", "dgm", "ours-no-motion", "ours"}) {
    MethodEvaluation m;
    m.method = name;
    m.mean.f1_blk = m.mean.success = value;
    m.std.f1_blk = m.std.success = spread;
    r.methods.push_back(m);
  }
  return r;
}

void ExpectNoOverlap(const EvaluationResult& r, const std::string& what) {
  std::vector<cv::Rect> boxes;
  const cv::Mat image = DrawEvalChart(r, &boxes);
  ASSERT_FALSE(image.empty());
  // Title, 6 ticks, 12 values, 6 method names, "method", the y label, 2 swatches and 2 legend names.
  ASSERT_EQ(boxes.size(), 31u) << what;
  testing::ExpectTextBoxesInsideAndApart(image, boxes, what);
}

TEST(EvalChart, NoTextOverlapsAnotherWhenEveryMethodScoresOne) { ExpectNoOverlap(Result(1.0, 0.0), "all 1.00"); }

TEST(EvalChart, NoTextOverlapsAnotherWithWideWhiskersOrZeroScores) {
  ExpectNoOverlap(Result(0.9, 0.3), "0.90 ± 0.30");
  ExpectNoOverlap(Result(0.0, 0.0), "all 0.00");
}

}  // namespace
}  // namespace motive
