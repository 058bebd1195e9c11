// Which layers an overlay shows (render/layer_selection.h).
#include "render/layer_selection.h"

#include <sstream>
#include <stdexcept>

namespace motive {

const std::vector<std::string>& OverlayLayers::Names() {
  static const std::vector<std::string> names = {"regions", "trajectories", "hulls",  "paths",
                                                 "poses",   "rejected",     "labels", "timeline", "recognition"};
  return names;
}

namespace {

bool* LayerFlag(OverlayLayers& layers, const std::string& name) {
  if (name == "regions") return &layers.regions;
  if (name == "trajectories") return &layers.trajectories;
  if (name == "hulls") return &layers.hulls;
  if (name == "paths") return &layers.paths;
  if (name == "poses") return &layers.poses;
  if (name == "rejected") return &layers.rejected;
  if (name == "labels") return &layers.labels;
  if (name == "timeline") return &layers.timeline;
  if (name == "recognition") return &layers.recognition;
  return nullptr;
}

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

}  // namespace

OverlayLayers OverlayLayers::None() {
  OverlayLayers layers;
  for (const auto& name : Names()) *LayerFlag(layers, name) = false;
  return layers;
}

OverlayLayers OverlayLayers::Parse(const std::string& comma_separated) {
  const std::string whole = Trim(comma_separated);
  if (whole == "all") return OverlayLayers{};
  OverlayLayers layers = None();
  if (whole == "none") return layers;
  std::stringstream stream(comma_separated);
  std::string item;
  bool any = false;
  while (std::getline(stream, item, ',')) {
    item = Trim(item);
    if (item.empty()) continue;
    bool* flag = LayerFlag(layers, item);
    if (flag == nullptr) {
      std::string known;
      for (const auto& name : Names()) known += (known.empty() ? "" : ", ") + name;
      throw std::invalid_argument("unknown overlay layer \"" + item + "\" (known: " + known + ", all, none)");
    }
    *flag = true;
    any = true;
  }
  if (!any) throw std::invalid_argument("no overlay layer named (use \"none\" for none)");
  return layers;
}

std::string OverlayLayers::ToString() const {
  std::string out;
  OverlayLayers copy = *this;
  for (const auto& name : Names())
    if (*LayerFlag(copy, name)) out += (out.empty() ? "" : ",") + name;
  return out.empty() ? "none" : out;
}

}  // namespace motive
