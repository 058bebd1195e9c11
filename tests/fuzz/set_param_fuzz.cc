// `--set NAME=VALUE` (reason, segment, eval, and the shell's `set`): each line
// of the input is one assignment, applied in order by MethodConfig::Apply,
// the one function that parses them. It either sets the parameter or is a
// CommandError, nothing else; and what it accepts is a value the parameter
// tables take back (in range, whole where it must be, finite).
#include "app/cli.h"
#include "app/pipeline.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> assignments;
  for (std::string line; std::getline(in, line);) assignments.push_back(line);
  motive::MethodConfig config = motive::MethodConfig::Defaults("ours");
  try {
    config.Apply(assignments);
  } catch (const motive::CommandError&) {
  }
  // Whatever was applied before a refused assignment stays valid.
  for (const motive::ParamSpec& spec : config.params.List()) {
    if (!std::isfinite(spec.value) || spec.value < spec.min || spec.value > spec.max) std::abort();
    if (spec.integer && std::floor(spec.value) != spec.value) std::abort();
  }
  // The parameter structs take the set back and give the same values.
  motive::MethodConfig back = motive::MethodConfig::Defaults("ours");
  const motive::ParamSet reasoning = motive::ReasoningParams::FromParamSet(config.params).ToParamSet();
  const motive::ParamSet segmentation = motive::SegmentationParams::FromParamSet(config.params).ToParamSet();
  for (const motive::ParamSet* set : {&reasoning, &segmentation})
    for (const motive::ParamSpec& spec : set->List()) back.params.Set(spec.name, spec.value);
  for (const motive::ParamSpec& spec : config.params.List())
    if (back.params.Get(spec.name) != spec.value) std::abort();
  return 0;
}
