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

/// A parameter struct of each kind, with a nested member.
struct Knobs {
  double gain = 0.5;
  int steps = 10;
  bool enabled = true;
  struct {
    double range = 2.0;
  } inner;
};

const ParamTable<Knobs>& KnobTable() {
  static const ParamTable<Knobs> table = [] {
    ParamTable<Knobs> t;
    t.Add("gain", &Knobs::gain, 0.0, 1.0, "a gain");
    t.Add("steps", &Knobs::steps, 1, 100, "whole steps");
    t.Add("enabled", &Knobs::enabled, 0, 1, "1: on");
    t.Add("range", [](Knobs& k) -> double& { return k.inner.range; }, 0.0, 10.0, "nested");
    return t;
  }();
  return table;
}

TEST(ParamTableTest, OneDeclarationGivesTheSetTheStructAndSetByName) {
  Knobs knobs;
  knobs.steps = 20;
  knobs.enabled = false;
  const ParamSet set = KnobTable().ToParamSet(knobs);
  ASSERT_EQ(set.List().size(), 4u);
  EXPECT_EQ(set.List()[0].name, "gain");
  EXPECT_FALSE(set.Spec("gain").integer);
  EXPECT_TRUE(set.Spec("steps").integer);
  EXPECT_TRUE(set.Spec("enabled").integer);
  EXPECT_DOUBLE_EQ(set.Get("steps"), 20);
  EXPECT_DOUBLE_EQ(set.Get("enabled"), 0);
  EXPECT_DOUBLE_EQ(set.Get("range"), 2.0);
  EXPECT_EQ(set.Spec("range").help, "nested");

  ParamSet changed = set;
  changed.Set("range", 7.5);
  changed.Set("enabled", 1);
  const Knobs back = KnobTable().FromParamSet(changed);
  EXPECT_DOUBLE_EQ(back.inner.range, 7.5);
  EXPECT_TRUE(back.enabled);
  EXPECT_EQ(back.steps, 20);

  KnobTable().Set(knobs, "gain", 0.25);
  EXPECT_DOUBLE_EQ(knobs.gain, 0.25);
  EXPECT_THROW(KnobTable().Set(knobs, "steps", 2.5), std::invalid_argument);
  EXPECT_THROW(KnobTable().Set(knobs, "gain", 3.0), std::invalid_argument);
  EXPECT_THROW(KnobTable().Set(knobs, "gains", 0.1), std::out_of_range);
  EXPECT_EQ(knobs.steps, 20);  // failed sets change nothing
  EXPECT_DOUBLE_EQ(knobs.gain, 0.25);
}

TEST(ParamTableTest, MissingNamesKeepTheBase) {
  ParamSet partial;
  partial.Declare("steps", 42, 1, 100, "whole steps", true);
  Knobs base;
  base.gain = 0.9;
  const Knobs read = KnobTable().FromParamSet(partial, base);
  EXPECT_EQ(read.steps, 42);
  EXPECT_DOUBLE_EQ(read.gain, 0.9);
  EXPECT_DOUBLE_EQ(read.inner.range, 2.0);
}

TEST(ParamTableTest, TheMethodsParametersRoundTrip) {
  ReasoningParams reasoning;
  reasoning.planner.iterations = 321;
  reasoning.planner.simplify = !reasoning.planner.simplify;
  reasoning.exact_costs = true;
  const ReasoningParams back = ReasoningParams::FromParamSet(reasoning.ToParamSet());
  EXPECT_EQ(back.planner.iterations, 321);
  EXPECT_EQ(back.planner.simplify, reasoning.planner.simplify);
  EXPECT_TRUE(back.exact_costs);
  EXPECT_EQ(back.ToParamSet().List().size(), reasoning.ToParamSet().List().size());
}

}  // namespace
}  // namespace motive
