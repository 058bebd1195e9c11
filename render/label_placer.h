// Where the overlay's text goes: every label of a picture (object names,
// region names, s and q, the reasons of rejected observations) is placed so
// that it overlaps no other label and no reserved area (the header, the
// timeline strip and the atoms written above it), as near as can be to where
// it belongs.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace motive {

class LabelPlacer {
 public:
  /// Labels are kept inside a picture of `picture` size.
  explicit LabelPlacer(cv::Size picture) : picture_(picture) {}

  /// Marks `area` as taken: no label will be placed over it.
  void Reserve(const cv::Rect& area);

  /// Places a box of `size` whose preferred top-left corner is `preferred`
  /// (clamped into the picture), and marks it taken. Candidates are tried
  /// nearest first: the preferred place, then places stepped up and down by
  /// the box's height and sideways by half its width, then (a crowded
  /// picture) every free place on a grid over the whole picture, nearest the
  /// preferred one. Returns the box, or nothing when no free place exists
  /// (the label is better left out than drawn over another) or the box does
  /// not fit the picture.
  std::optional<cv::Rect> Place(cv::Size size, cv::Point preferred);

  /// Whether `box` overlaps anything taken (a gap of `kGap` pixels around
  /// every taken box counts as taken, so that labels do not touch).
  bool IsFree(const cv::Rect& box) const;

  /// Everything taken: the reserved areas and the labels placed, in order.
  const std::vector<cv::Rect>& taken() const { return taken_; }
  /// The labels placed, in order.
  const std::vector<cv::Rect>& placed() const { return placed_; }
  /// The reserved areas.
  const std::vector<cv::Rect>& reserved() const { return reserved_; }

  static constexpr int kGap = 1;

 private:
  cv::Rect Clamped(cv::Rect box) const;
  bool Inside(const cv::Rect& box) const;

  cv::Size picture_;
  std::vector<cv::Rect> taken_, placed_, reserved_;
};

}  // namespace motive
