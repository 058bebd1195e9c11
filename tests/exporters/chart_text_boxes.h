// The check every chart test makes of DrawEvalChart's text boxes: each
// inside the picture, no two overlapping.
#pragma once

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace motive::testing {

inline void ExpectTextBoxesInsideAndApart(const cv::Mat& image, const std::vector<cv::Rect>& boxes,
                                          const std::string& what) {
  const cv::Rect picture(0, 0, image.cols, image.rows);
  for (size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_EQ(boxes[i] & picture, boxes[i]) << what << ": text " << i << " leaves the picture";
    for (size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_EQ((boxes[i] & boxes[j]).area(), 0)
          << what << ": texts " << i << " (" << boxes[i] << ") and " << j << " (" << boxes[j] << ") overlap";
  }
}

}  // namespace motive::testing
