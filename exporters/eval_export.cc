#include "exporters/eval_export.h"

#include "exporters/decisions_export.h"
#include "exporters/output_files.h"
#include "exporters/png_io.h"
#include "reasoning/text_format.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace motive {
namespace {

using nlohmann::json;

std::string Fixed(double value, int digits = 2) { return FormatFixed(value, digits, {"nan", "inf", "-inf"}); }

std::string MeanStd(double mean, double std) { return Fixed(mean) + " ± " + Fixed(std); }

json ScoresJson(const GoalScores& s) {
  return {{"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1}, {"f1_blk", s.f1_blk}, {"success", s.success}};
}

const char* const kMetricHeaders[] = {"Prec.", "Recall", "F1", "F1_blk", "Succ."};

std::vector<std::string> MetricCells(const MethodEvaluation& m) {
  return {MeanStd(m.mean.precision, m.std.precision), MeanStd(m.mean.recall, m.std.recall),
          MeanStd(m.mean.f1, m.std.f1), MeanStd(m.mean.f1_blk, m.std.f1_blk),
          MeanStd(m.mean.success, m.std.success)};
}

size_t DisplayWidth(const std::string& text) {
  size_t width = 0;
  for (unsigned char c : text) width += (c & 0xC0) != 0x80 ? 1 : 0;
  return width;
}

std::string Aligned(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()), 0);
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], DisplayWidth(row[c]));
  }
  std::ostringstream out;
  for (size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    for (size_t c = 0; c < rows[r].size(); ++c) {
      line += rows[r][c];
      if (c + 1 < rows[r].size()) line.append(widths[c] - DisplayWidth(rows[r][c]) + 2, ' ');
    }
    out << line << "\n";
    if (r == 0) {
      std::string rule;
      for (size_t c = 0; c < widths.size(); ++c) rule += std::string(widths[c], '-') + (c + 1 < widths.size() ? "  " : "");
      out << rule << "\n";
    }
  }
  return out.str();
}

/// A prefix fraction as given: its shortest decimal form ("0.25", "1").
std::string FractionText(double fraction) {
  std::ostringstream out;
  out << std::setprecision(6) << fraction;
  return out.str();
}

const char* const kPrefixTitle =
    "with each segment seen only up to a fraction of its frames (--prefix; trained on full demos); mean ± std over "
    "splits";

std::string Summary(const EvaluationResult& r) {
  return std::to_string(r.splits) + " split" + (r.splits == 1 ? "" : "s") + " of the tasks (seed " +
         std::to_string(r.seed) + "): " + std::to_string(r.train_tasks) + " for training, " +
         std::to_string(r.test_tasks) + " for testing; " + std::to_string(r.demos) + " demos; mean ± std over splits";
}

}  // namespace

std::string MethodDisplayName(const std::string& method) {
  if (method == "final-state") return "Final State";
  if (method == "task-predicates") return "Task Pred.";
  if (method == "rnn") return "RNN";
  if (method == "dgm") return "DGM";
  if (method == "ours-no-motion") return "Ours w/o m";
  if (method == "ours") return "Ours";
  return method;
}

json EvalJson(const EvaluationResult& r) {
  json methods = json::object();
  for (const MethodEvaluation& m : r.methods) {
    json entry = ScoresJson(m.mean);
    entry["std"] = ScoresJson(m.std);
    entry["per_split"] = json::array();
    for (const GoalScores& s : m.per_split) entry["per_split"].push_back(ScoresJson(s));
    entry["parameters_per_split"] = json::array();
    for (const std::string& p : m.parameters_per_split) {
      json parsed = json::parse(p, nullptr, false);
      // The RNN's weights would swamp the file; its hyperparameters stay.
      if (parsed.is_object()) parsed.erase("weights");
      entry["parameters_per_split"].push_back(parsed.is_discarded() ? json(p) : parsed);
    }
    entry["per_task"] = json::object();
    for (const auto& [task, s] : m.per_task) entry["per_task"][task] = ScoresJson(s);
    methods[m.method] = std::move(entry);
  }
  json splits = json::array();
  for (const TaskSplit& s : r.task_splits) splits.push_back({{"train", s.train_tasks}, {"test", s.test_tasks}});
  json j = {{"format", "motive.eval/1"}, {"splits", r.splits},         {"train_tasks", r.train_tasks},
            {"test_tasks", r.test_tasks}, {"seed", r.seed},            {"demos", r.demos},
            {"methods", methods},         {"task_splits", splits}};
  if (r.prefix_fractions.empty()) return j;
  json prefix = {{"fractions", r.prefix_fractions}, {"methods", json::object()}};
  for (const MethodEvaluation& m : r.methods) {
    json per_fraction = json::array();
    for (const PrefixScores& p : m.prefixes) {
      json entry = {{"fraction", p.fraction}};
      entry.update(ScoresJson(p.mean));
      entry["std"] = ScoresJson(p.std);
      entry["per_split"] = json::array();
      for (const GoalScores& s : p.per_split) entry["per_split"].push_back(ScoresJson(s));
      per_fraction.push_back(std::move(entry));
    }
    prefix["methods"][m.method] = std::move(per_fraction);
    if (m.decides_on_prefixes) {
      const std::optional<double> median = MedianOf(m.recognized_fractions);
      prefix[m.method + "_median_recognized_fraction"] = median ? json(*median) : json(nullptr);
      prefix["recognized_segments"] = m.recognized_fractions.size();
      prefix["unrecognized_segments"] = m.unrecognized_segments;
    }
  }
  j["prefix"] = std::move(prefix);
  return j;
}

std::string EvalTable(const EvaluationResult& r) {
  std::vector<std::vector<std::string>> rows = {{"method"}};
  for (const char* h : kMetricHeaders) rows[0].push_back(h);
  for (const MethodEvaluation& m : r.methods) {
    std::vector<std::string> row = {MethodDisplayName(m.method)};
    for (auto& cell : MetricCells(m)) row.push_back(cell);
    rows.push_back(std::move(row));
  }
  return Aligned(rows) + Summary(r) + "\n";
}

std::string EvalMarkdown(const EvaluationResult& r) {
  std::ostringstream out;
  out << "| method |";
  for (const char* h : kMetricHeaders) out << " " << h << " |";
  out << "\n| --- |";
  for (size_t i = 0; i < std::size(kMetricHeaders); ++i) out << " --- |";
  out << "\n";
  for (const MethodEvaluation& m : r.methods) {
    out << "| " << MethodDisplayName(m.method) << " |";
    for (const auto& cell : MetricCells(m)) out << " " << cell << " |";
    out << "\n";
  }
  out << "\n" << Summary(r) << ".\n";
  return out.str();
}

std::string EvalCsv(const EvaluationResult& r) {
  const bool prefixes = !r.prefix_fractions.empty();
  std::ostringstream out;
  out << "method,precision,recall,f1,f1_blk,success,precision_std,recall_std,f1_std,f1_blk_std,success_std"
      << (prefixes ? ",prefix" : "") << "\n";
  out << std::setprecision(6);
  const auto row = [&](const std::string& method, const GoalScores& mean, const GoalScores& std) {
    out << method << "," << mean.precision << "," << mean.recall << "," << mean.f1 << "," << mean.f1_blk << ","
        << mean.success << "," << std.precision << "," << std.recall << "," << std.f1 << "," << std.f1_blk << ","
        << std.success;
  };
  for (const MethodEvaluation& m : r.methods) {
    row(m.method, m.mean, m.std);
    out << (prefixes ? "," : "") << "\n";
  }
  for (size_t k = 0; k < r.prefix_fractions.size(); ++k) {
    for (const MethodEvaluation& m : r.methods) {
      if (k >= m.prefixes.size()) continue;
      row(m.method, m.prefixes[k].mean, m.prefixes[k].std);
      out << "," << FractionText(m.prefixes[k].fraction) << "\n";
    }
  }
  return out.str();
}

std::string EvalPerTaskTable(const EvaluationResult& r) {
  std::vector<std::vector<std::string>> rows = {{"task"}};
  for (const MethodEvaluation& m : r.methods) rows[0].push_back(MethodDisplayName(m.method));
  if (r.methods.empty()) return "";
  for (const auto& [task, unused] : r.methods.front().per_task) {
    (void)unused;
    std::vector<std::string> row = {task};
    for (const MethodEvaluation& m : r.methods) {
      const auto it = m.per_task.find(task);
      row.push_back(it == m.per_task.end() ? "-" : Fixed(it->second.success) + " / " + Fixed(it->second.f1_blk));
    }
    rows.push_back(std::move(row));
  }
  return "success / F1_blk per task (over the splits that tested it)\n" + Aligned(rows);
}

std::string EvalPrefixNote(const EvaluationResult& r) {
  std::ostringstream out;
  for (const MethodEvaluation& m : r.methods) {
    if (!m.decides_on_prefixes) continue;
    const std::optional<double> median = MedianOf(m.recognized_fractions);
    const size_t n = m.recognized_fractions.size();
    if (median) {
      out << MethodDisplayName(m.method) << ": median recognized_fraction " << Fixed(*median) << " over " << n
          << " test decision" << (n == 1 ? "" : "s")
          << " with a recognition (every split's test demos, each with its split's parameters)";
      if (m.unrecognized_segments > 0)
        out << "; " << m.unrecognized_segments << " more never recognized";
      out << "\n";
    } else if (m.unrecognized_segments > 0) {
      out << MethodDisplayName(m.method) << ": none of the " << m.unrecognized_segments
          << " test decisions with a recognition is ever recognized\n";
    } else {
      out << MethodDisplayName(m.method)
          << ": no test decision has a recognition (recognition_stride = 0, or only easy cases), so it decides at "
             "every prefix as on the full demo\n";
    }
  }
  return out.str();
}

std::string EvalPrefixTable(const EvaluationResult& r) {
  if (r.prefix_fractions.empty()) return "";
  std::vector<std::vector<std::string>> rows = {{"prefix", "method", "F1_blk", "Succ."}};
  for (size_t k = 0; k < r.prefix_fractions.size(); ++k)
    for (const MethodEvaluation& m : r.methods)
      if (k < m.prefixes.size())
        rows.push_back({FractionText(m.prefixes[k].fraction), MethodDisplayName(m.method),
                        MeanStd(m.prefixes[k].mean.f1_blk, m.prefixes[k].std.f1_blk),
                        MeanStd(m.prefixes[k].mean.success, m.prefixes[k].std.success)});
  return std::string("F1_blk and success ") + kPrefixTitle + "\n" + Aligned(rows) + EvalPrefixNote(r);
}

std::string EvalPrefixMarkdown(const EvaluationResult& r) {
  if (r.prefix_fractions.empty()) return "";
  std::ostringstream out;
  out << "| prefix | method | F1_blk | Succ. |\n| --- | --- | --- | --- |\n";
  for (size_t k = 0; k < r.prefix_fractions.size(); ++k)
    for (const MethodEvaluation& m : r.methods)
      if (k < m.prefixes.size())
        out << "| " << FractionText(m.prefixes[k].fraction) << " | " << MethodDisplayName(m.method) << " | "
            << MeanStd(m.prefixes[k].mean.f1_blk, m.prefixes[k].std.f1_blk) << " | "
            << MeanStd(m.prefixes[k].mean.success, m.prefixes[k].std.success) << " |\n";
  out << "\nF1_blk and success " << kPrefixTitle << ".\n";
  const std::string note = EvalPrefixNote(r);
  if (!note.empty()) out << "\n" << note;
  return out.str();
}

cv::Scalar MethodColour(const std::string& method) {
  // BGR, apart from the bars' blue and orange.
  if (method == "final-state") return cv::Scalar(127, 127, 127);     // grey
  if (method == "task-predicates") return cv::Scalar(44, 160, 44);   // green
  if (method == "rnn") return cv::Scalar(189, 103, 148);             // purple
  if (method == "dgm") return cv::Scalar(75, 86, 140);               // brown
  if (method == "ours-no-motion") return cv::Scalar(194, 119, 227);  // pink
  if (method == "ours") return cv::Scalar(40, 39, 214);              // red
  return cv::Scalar(0, 0, 0);
}

cv::Mat DrawEvalChart(const EvaluationResult& r, std::vector<cv::Rect>* text_boxes) {
  // The title and the legend have bands of their own above the plot, so that
  // the values written over the highest bars (1.00) stay clear of the legend.
  const int width = 900, height = 540;
  const int left = 80, right = 30, top = 84, bottom = 90;
  const bool prefix_panel = !r.prefix_fractions.empty();
  const int panel_height = 380;  // below the bars, with prefixes
  cv::Mat image(height + (prefix_panel ? panel_height : 0), width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  const cv::Scalar colours[2] = {cv::Scalar(180, 119, 31), cv::Scalar(14, 127, 255)};  // BGR: blue, orange
  const int plot_w = width - left - right, plot_h = height - top - bottom;
  const auto y_of = [&](double v) { return top + static_cast<int>(std::lround((1.0 - std::clamp(v, 0.0, 1.0)) * plot_h)); };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // Every text goes through here, so that a test can check that none overlaps another.
  const auto put = [&](const std::string& text, cv::Point origin, double scale) {
    cv::putText(image, text, origin, font, scale, black, 1, cv::LINE_AA);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, font, scale, 1, &baseline);
    if (text_boxes != nullptr) text_boxes->emplace_back(origin.x, origin.y - size.height, size.width, size.height + baseline);
  };
  for (int k = 0; k <= 5; ++k) {
    const double v = k / 5.0;
    cv::line(image, {left, y_of(v)}, {left + plot_w, y_of(v)}, grey, 1);
    put(Fixed(v, 1), {left - 40, y_of(v) + 5}, 0.45);
  }
  cv::line(image, {left, top}, {left, top + plot_h}, black, 1);
  cv::line(image, {left, top + plot_h}, {left + plot_w, top + plot_h}, black, 1);
  const size_t n = std::max<size_t>(1, r.methods.size());
  const double group = static_cast<double>(plot_w) / static_cast<double>(n);
  const int bar = static_cast<int>(group * 0.3);
  for (size_t i = 0; i < r.methods.size(); ++i) {
    const MethodEvaluation& m = r.methods[i];
    const double values[2] = {m.mean.f1_blk, m.mean.success};
    const double stds[2] = {m.std.f1_blk, m.std.success};
    const int centre = left + static_cast<int>(group * (static_cast<double>(i) + 0.5));
    for (int k = 0; k < 2; ++k) {
      const int x0 = centre - bar + k * bar;
      cv::rectangle(image, cv::Point(x0 + 2, y_of(values[k])), cv::Point(x0 + bar - 2, y_of(0.0)), colours[k], cv::FILLED);
      const int xm = x0 + bar / 2;
      cv::line(image, {xm, y_of(values[k] - stds[k])}, {xm, y_of(values[k] + stds[k])}, black, 1, cv::LINE_AA);
      put(Fixed(values[k]), {x0 + 2, y_of(values[k] + stds[k]) - 6}, 0.38);
    }
    const std::string label = MethodDisplayName(m.method);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, font, 0.5, 1, &baseline);
    put(label, {centre - size.width / 2, top + plot_h + 22}, 0.5);
  }
  put("method", {left + plot_w / 2 - 30, height - 40}, 0.55);
  // The y label, drawn horizontally and rotated into place.
  cv::Mat label(24, 160, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, "score (0-1)", {10, 17}, font, 0.55, black, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect y_label(12, top + plot_h / 2 - 80, rotated.cols, rotated.rows);
  rotated.copyTo(image(y_label));
  if (text_boxes != nullptr) text_boxes->push_back(y_label);
  put("Goal recognition: F1_blk and success (mean +/- std over splits)", {left, 30}, 0.6);
  const char* names[2] = {"F1_blk", "success"};
  for (int k = 0; k < 2; ++k) {
    const int x = width - right - 220 + k * 110;
    cv::rectangle(image, cv::Point(x, 44), cv::Point(x + 16, 56), colours[k], cv::FILLED);
    if (text_boxes != nullptr) text_boxes->emplace_back(x, 44, 17, 13);
    put(names[k], {x + 22, 56}, 0.45);
  }
  if (!prefix_panel) return image;

  // Success against the prefix fraction: the fraction on x (0 to 1), one
  // line per method through its prefixes, in the method's colour; the legend
  // is laid out left to right in a band of its own, wrapping when full.
  const int panel_top = height;
  put("Success with each segment seen up to a fraction of its frames (mean over splits)", {left, panel_top + 30}, 0.6);
  int legend_x = left, legend_y = panel_top + 44;
  for (const MethodEvaluation& m : r.methods) {
    const std::string name = MethodDisplayName(m.method);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(name, font, 0.45, 1, &baseline);
    if (legend_x + 22 + size.width > width - right) {
      legend_x = left;
      legend_y += 20;
    }
    cv::rectangle(image, cv::Point(legend_x, legend_y), cv::Point(legend_x + 16, legend_y + 12), MethodColour(m.method),
                  cv::FILLED);
    if (text_boxes != nullptr) text_boxes->emplace_back(legend_x, legend_y, 17, 13);
    put(name, {legend_x + 22, legend_y + 12}, 0.45);
    legend_x += 22 + size.width + 24;
  }
  const int p_top = legend_y + 36, p_bottom = panel_top + panel_height - 60;
  const int p_h = p_bottom - p_top;
  const auto py_of = [&](double v) {
    return p_top + static_cast<int>(std::lround((1.0 - std::clamp(v, 0.0, 1.0)) * p_h));
  };
  const auto px_of = [&](double f) { return left + static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * plot_w)); };
  for (int k = 0; k <= 5; ++k) {
    const double v = k / 5.0;
    cv::line(image, {left, py_of(v)}, {left + plot_w, py_of(v)}, grey, 1);
    put(Fixed(v, 1), {left - 40, py_of(v) + 5}, 0.45);
  }
  for (int k = 0; k <= 4; ++k) {
    const double f = k / 4.0;
    cv::line(image, {px_of(f), p_bottom}, {px_of(f), p_bottom + 4}, black, 1);
    const std::string tick = Fixed(f);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(tick, font, 0.45, 1, &baseline);
    put(tick, {px_of(f) - size.width / 2, p_bottom + 22}, 0.45);
  }
  cv::line(image, {left, p_top}, {left, p_bottom}, black, 1);
  cv::line(image, {left, p_bottom}, {left + plot_w, p_bottom}, black, 1);
  const std::string x_label = "prefix (fraction of each segment's frames seen)";
  int x_label_baseline = 0;
  const cv::Size x_label_size = cv::getTextSize(x_label, font, 0.55, 1, &x_label_baseline);
  put(x_label, {left + (plot_w - x_label_size.width) / 2, p_bottom + 48}, 0.55);
  // The legend takes at most four rows, so that the y label (160 high) fits beside the plot.
  cv::Mat p_label(24, 160, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(p_label, "success (0-1)", {10, 17}, font, 0.55, black, 1, cv::LINE_AA);
  cv::Mat p_rotated;
  cv::rotate(p_label, p_rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect p_y_label(12, (p_top + p_bottom) / 2 - 80, p_rotated.cols, p_rotated.rows);
  p_rotated.copyTo(image(p_y_label));
  if (text_boxes != nullptr) text_boxes->push_back(p_y_label);
  // The first methods widest, so that a line another one covers still shows at its edges.
  const int n_methods = static_cast<int>(r.methods.size());
  for (int i = 0; i < n_methods; ++i) {
    const MethodEvaluation& m = r.methods[static_cast<size_t>(i)];
    const int thickness = 2 + (n_methods - 1 - i);
    const cv::Scalar colour = MethodColour(m.method);
    for (size_t k = 0; k < m.prefixes.size(); ++k) {
      const cv::Point point(px_of(m.prefixes[k].fraction), py_of(m.prefixes[k].mean.success));
      if (k > 0)
        cv::line(image, {px_of(m.prefixes[k - 1].fraction), py_of(m.prefixes[k - 1].mean.success)}, point, colour,
                 thickness, cv::LINE_AA);
      cv::circle(image, point, thickness + 2, colour, cv::FILLED, cv::LINE_AA);
    }
  }
  return image;
}

void WriteEvalChart(const EvaluationResult& r, const std::string& png_path, bool force) {
  const cv::Mat image = DrawEvalChart(r, nullptr);

  std::string png;
  try {
    png = EncodePng(image);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(png_path + ": " + e.what());
  }
  WriteOutputFile(png_path, png, force);
}

}  // namespace motive
