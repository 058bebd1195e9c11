// Labels on a picture: none overlaps another or a reserved area, each as
// near its place as the others allow.
#include "render/label_placer.h"

#include <gtest/gtest.h>

#include <random>

namespace motive {
namespace {

bool Disjoint(const cv::Rect& a, const cv::Rect& b) { return (a & b).area() == 0; }

TEST(LabelPlacer, AFreePlaceIsKept) {
  LabelPlacer placer(cv::Size(320, 240));
  const auto box = placer.Place(cv::Size(40, 12), cv::Point(100, 50));
  ASSERT_TRUE(box);
  EXPECT_EQ(*box, cv::Rect(100, 50, 40, 12));
}

TEST(LabelPlacer, ABoxIsKeptInsideThePicture) {
  LabelPlacer placer(cv::Size(320, 240));
  const auto box = placer.Place(cv::Size(60, 12), cv::Point(300, -5));
  ASSERT_TRUE(box);
  EXPECT_EQ(*box, cv::Rect(260, 0, 60, 12));
}

// "storage" over a can's name: the second label moves off the first, nearby.
TEST(LabelPlacer, ASecondLabelOnTheSamePlaceMovesNextToIt) {
  LabelPlacer placer(cv::Size(320, 240));
  const auto first = placer.Place(cv::Size(50, 12), cv::Point(100, 100));
  const auto second = placer.Place(cv::Size(90, 12), cv::Point(90, 102));
  ASSERT_TRUE(first && second);
  EXPECT_TRUE(Disjoint(*first, *second)) << *first << " " << *second;
  EXPECT_LE(std::abs(second->y - 102), 30) << *second;
}

TEST(LabelPlacer, NoLabelGoesOverAReservedArea) {
  LabelPlacer placer(cv::Size(320, 240));
  const cv::Rect timeline(0, 210, 320, 30);
  placer.Reserve(timeline);
  const auto box = placer.Place(cv::Size(80, 12), cv::Point(10, 215));
  ASSERT_TRUE(box);
  EXPECT_TRUE(Disjoint(*box, timeline)) << *box;
  EXPECT_LE(box->y + box->height, 210);
}

// Many labels crowding one spot: all placed, pairwise disjoint, none over the reserved areas.
TEST(LabelPlacer, CrowdedLabelsStayDisjoint) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> x(100, 140), y(90, 120), w(20, 90);
  LabelPlacer placer(cv::Size(320, 240));
  placer.Reserve(cv::Rect(0, 0, 200, 16));
  placer.Reserve(cv::Rect(0, 210, 320, 30));
  for (int i = 0; i < 40; ++i) placer.Place(cv::Size(w(random), 12), cv::Point(x(random), y(random)));
  const auto& placed = placer.placed();
  EXPECT_EQ(placed.size(), 40u);
  for (size_t i = 0; i < placed.size(); ++i) {
    for (const cv::Rect& r : placer.reserved()) EXPECT_TRUE(Disjoint(placed[i], r)) << placed[i];
    for (size_t j = i + 1; j < placed.size(); ++j) EXPECT_TRUE(Disjoint(placed[i], placed[j])) << i << " " << j;
  }
}

// A full picture leaves a label out rather than draw it over another.
TEST(LabelPlacer, NoRoomMeansNoLabel) {
  LabelPlacer placer(cv::Size(100, 40));
  placer.Reserve(cv::Rect(0, 0, 100, 40));
  EXPECT_FALSE(placer.Place(cv::Size(20, 10), cv::Point(10, 10)));
  EXPECT_FALSE(LabelPlacer(cv::Size(100, 40)).Place(cv::Size(120, 10), cv::Point(0, 0)));
}

}  // namespace
}  // namespace motive
