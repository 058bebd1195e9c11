// models/models_info.json (diameters, BOP symmetries): any text either parses
// or is a BundleError; nothing else may escape (a crash, another exception
// type, a sanitizer report).
#include "fuzz/fuzz_input.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto models = motive::ParseModelsInfo(text, "models/models_info.json", motive::fuzz::FuzzDomain());
    for (const auto& [obj_id, model] : models)
      for (const auto& symmetry : model.symmetries.continuous) (void)symmetry.axis.norm();
  } catch (const motive::BundleError& error) {
    motive::fuzz::CheckMessage(error);
  }
  return 0;
}
