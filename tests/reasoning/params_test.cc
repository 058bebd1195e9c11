#include "reasoning/params.h"

#include "reasoning/inverse_planning.h"
#include "reasoning/segmentation.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

TEST(ParamSetTest, GetSetAndRangeChecks) {
  ParamSet params;
  params.Declare("beta", 10, 0, 100, "rationality");
  params.Declare("iterations", 1500, 1, 1e6, "RRT* iterations", true);
  EXPECT_DOUBLE_EQ(params.Get("beta"), 10);
  params.Set("beta", 8);
  EXPECT_DOUBLE_EQ(params.Get("beta"), 8);
  params.SetFromString("beta", "0.25");
  EXPECT_DOUBLE_EQ(params.Get("beta"), 0.25);
  EXPECT_THROW(params.Set("beta", -1), std::invalid_argument);
  EXPECT_THROW(params.Set("iterations", 2.5), std::invalid_argument);
  EXPECT_THROW(params.SetFromString("beta", "8x"), std::invalid_argument);
  EXPECT_THROW(params.SetFromString("beta", ""), std::invalid_argument);
  EXPECT_DOUBLE_EQ(params.Get("beta"), 0.25);  // failed sets change nothing
  EXPECT_THROW(params.Declare("beta", 1, 0, 2, "again"), std::invalid_argument);
  EXPECT_THROW(params.Declare("gamma", 5, 0, 2, "default out of range"), std::invalid_argument);
  try {
    params.Get("betta");
    FAIL() << "unknown name accepted";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("beta, iterations"), std::string::npos) << e.what();
  }
  ASSERT_EQ(params.List().size(), 2u);
  EXPECT_EQ(params.List()[1].name, "iterations");
}

TEST(ParamSetTest, ReasoningParamsBySetName) {
  ReasoningParams params;
  params.Set("beta", 8);
  params.Set("planner_iterations", 300);
  params.Set("planar", 0);
  EXPECT_DOUBLE_EQ(params.beta, 8);
  EXPECT_EQ(params.planner.iterations, 300);
  EXPECT_FALSE(params.planar);
  EXPECT_THROW(params.Set("beta", -3), std::invalid_argument);
  EXPECT_DOUBLE_EQ(params.beta, 8);
  const ReasoningParams copy = ReasoningParams::FromParamSet(params.ToParamSet());
  EXPECT_DOUBLE_EQ(copy.beta, 8);
  EXPECT_EQ(copy.planner.iterations, 300);
  // Priors: log-odds 0 means even priors; they always sum to one.
  EXPECT_NEAR(params.LogPriorTask(), std::log(0.5), 1e-12);
  params.Set("task_log_odds", 2.0);
  EXPECT_NEAR(std::exp(params.LogPriorTask()) + std::exp(params.LogPriorMotion()), 1.0, 1e-12);
  EXPECT_NEAR(params.LogPriorTask() - params.LogPriorMotion(), 2.0, 1e-12);
}

TEST(ParamSetTest, SegmentationAndReasoningNamesDoNotCollide) {
  ParamSet all = SegmentationParams().ToParamSet();
  EXPECT_NO_THROW(all.Merge(ReasoningParams().ToParamSet()));
  EXPECT_TRUE(all.Has("seg_speed_enter"));
  EXPECT_TRUE(all.Has("beta"));
  SegmentationParams seg;
  seg.Set("seg_rest_frames", 12);
  EXPECT_EQ(seg.rest_frames, 12);
  EXPECT_THROW(seg.Set("seg_rest_frames", 0), std::invalid_argument);
}

}  // namespace
}  // namespace motive
