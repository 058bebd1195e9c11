// demo.json: parses into DemoInfo or is a BundleError, nothing else.
#include "exporters/bundle_reader.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)motive::ParseDemoJson(text, "demos/000001/demo.json", "000001");
  } catch (const motive::BundleError&) {
  }
  return 0;
}
