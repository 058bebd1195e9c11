#include "store/decision_json.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace motive {

using nlohmann::json;

json JsonNumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json HypothesisJson(const Hypothesis& h) {
  return {{"kind", h.kind == HypothesisKind::kTask ? "task" : "motion"},
          {"atom", h.atom.empty() ? json(nullptr) : json(h.atom)},
          {"cost_from_start", JsonNumberOrNull(h.cost_from_start)},
          {"exact_cost_from_start", JsonNumberOrNull(h.exact_cost_from_start)},
          {"cost_from_end", JsonNumberOrNull(h.cost_from_end)},
          {"log_likelihood", JsonNumberOrNull(h.log_likelihood)},
          {"log_prior", JsonNumberOrNull(h.log_prior)},
          {"planner_status", h.planner_status},
          {"planner_failed_queries", h.failed_queries}};
}

namespace {

json Series(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(JsonNumberOrNull(v));
  return out;
}

std::vector<double> SeriesOf(const json& values, size_t n, const char* name) {
  std::vector<double> out;
  for (const json& v : values) out.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::infinity());
  if (out.size() != n)
    throw std::invalid_argument(std::string("recognition: ") + name + " has " + std::to_string(out.size()) +
                                " values for " + std::to_string(n) + " frames");
  return out;
}

}  // namespace

json RecognitionJson(const Recognition& r) {
  json hypotheses = json::array();
  for (const RecognitionCurve& c : r.curves)
    hypotheses.push_back({{"hypothesis", c.hypothesis},
                          {"kind", c.kind == HypothesisKind::kTask ? "task" : "motion"},
                          {"atom", c.atom.empty() ? json(nullptr) : json(c.atom)},
                          {"cost_from_start", JsonNumberOrNull(c.cost_from_start)},
                          {"cost_to_go", Series(c.cost_to_go)},
                          {"log_likelihood", Series(c.log_likelihood)},
                          {"posterior", Series(c.posterior)}});
  return {{"frames", r.frames},
          {"posterior",
           {{"task", Series(r.KindPosterior(HypothesisKind::kTask))},
            {"motion", Series(r.KindPosterior(HypothesisKind::kMotion))}}},
          {"recognized_frame", r.recognized_frame ? json(*r.recognized_frame) : json(nullptr)},
          {"recognized_fraction", r.recognized_fraction ? json(*r.recognized_fraction) : json(nullptr)},
          {"cost_source", r.cost_source},
          {"observed_cost", Series(r.observed_cost)},
          {"hypotheses", hypotheses},
          {"queries",
           {{"answered", r.planner_queries},
            {"in_goal", r.satisfied_queries},
            {"failed", r.failed_queries},
            {"exact_searches", r.exact_searches}}}};
}

Recognition RecognitionFromJson(const json& j, int start_frame, int end_frame) {
  Recognition r;
  r.start_frame = start_frame;
  r.end_frame = end_frame;
  r.frames = j.at("frames").get<std::vector<int>>();
  const size_t n = r.frames.size();
  r.observed_cost = SeriesOf(j.at("observed_cost"), n, "observed_cost");
  r.cost_source = j.value("cost_source", "");
  for (const json& h : j.at("hypotheses")) {
    RecognitionCurve c;
    c.hypothesis = h.at("hypothesis").get<int>();
    c.kind = h.at("kind") == "motion" ? HypothesisKind::kMotion : HypothesisKind::kTask;
    c.atom = h.at("atom").is_string() ? h.at("atom").get<std::string>() : std::string();
    c.cost_from_start = h.at("cost_from_start").is_number() ? h.at("cost_from_start").get<double>()
                                                             : std::numeric_limits<double>::quiet_NaN();
    c.cost_to_go = SeriesOf(h.at("cost_to_go"), n, "cost_to_go");
    c.log_likelihood = SeriesOf(h.at("log_likelihood"), n, "log_likelihood");
    for (double& v : c.log_likelihood)
      if (std::isinf(v)) v = -std::numeric_limits<double>::infinity();  // null: log P = −∞
    c.posterior = SeriesOf(h.at("posterior"), n, "posterior");
    r.curves.push_back(std::move(c));
  }
  if (j.at("recognized_frame").is_number()) r.recognized_frame = j.at("recognized_frame").get<int>();
  if (j.at("recognized_fraction").is_number()) r.recognized_fraction = j.at("recognized_fraction").get<double>();
  if (const auto q = j.find("queries"); q != j.end()) {
    r.planner_queries = q->value("answered", 0);
    r.satisfied_queries = q->value("in_goal", 0);
    r.failed_queries = q->value("failed", 0);
    r.exact_searches = q->value("exact_searches", 0);
  }
  return r;
}

}  // namespace motive
