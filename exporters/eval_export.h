// The evaluation export of FORMATS.md ("motive.eval/1") and its other forms:
// an aligned text table, a Markdown table, CSV, and a bar chart (PNG) of
// F1_blk and success per method.
#pragma once

#include "reasoning/evaluation.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace motive {

/// The names the tables use for the methods (the paper's).
std::string MethodDisplayName(const std::string& method);

/// "motive.eval/1": splits, train/test task counts, seed, and per method the
/// mean of each metric, its standard deviation and the per-split scores, plus
/// the chosen parameters per split and the per-task means (additions), and
/// with prefixes a "prefix" object (docs/formats-extra.md).
nlohmann::json EvalJson(const EvaluationResult& result);

/// One row per method: mean ± standard deviation of each metric.
std::string EvalTable(const EvaluationResult& result);
std::string EvalMarkdown(const EvaluationResult& result);
/// method, metric means and standard deviations, one row per method. With
/// prefixes (docs/formats-extra.md) a last column `prefix`, empty on those
/// rows, and one more row per prefix and method with its fraction there.
std::string EvalCsv(const EvaluationResult& result);
/// Success (and F1_blk) per task and method, averaged over the splits that tested the task.
std::string EvalPerTaskTable(const EvaluationResult& result);

/// With prefixes: one row per prefix and method (success and F1_blk, mean ±
/// std over the splits), then per method that decides on prefixes the
/// median recognized_fraction and how many decisions it is over (EvalPrefixNote).
/// Empty without prefixes.
std::string EvalPrefixTable(const EvaluationResult& result);
std::string EvalPrefixMarkdown(const EvaluationResult& result);
/// The lines on the median recognized_fraction of EvalPrefixTable.
std::string EvalPrefixNote(const EvaluationResult& result);

/// The colour (BGR) a method has in the chart's prefix panel.
cv::Scalar MethodColour(const std::string& method);

/// The chart WriteEvalChart writes (900×540, BGR; 900×920 with prefixes);
/// with `text_boxes`, the box of every text and legend swatch drawn is
/// appended there (none overlaps another: tests/exporters/eval_chart_test.cc).
cv::Mat DrawEvalChart(const EvaluationResult& result, std::vector<cv::Rect>* text_boxes = nullptr);

/// Draws grouped bars of F1_blk and success (mean, with ±1 std whiskers) per
/// method, labelled axes and a legend, with prefixes a panel below of success
/// against the prefix fraction (one line per method), and writes a PNG (an
/// existing file only with `force`); throws std::runtime_error naming the file.
void WriteEvalChart(const EvaluationResult& result, const std::string& png_path, bool force);

}  // namespace motive
