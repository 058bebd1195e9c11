// domain.json: any text either parses into a domain or is a BundleError of
// one line; nothing else may escape (a crash, another exception type, a
// sanitizer report).
#include "fuzz/fuzz_input.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const motive::Domain domain = motive::ParseDomainJson(text, "domain.json");
    for (const auto& object : domain.objects) (void)domain.FindObjectById(object.obj_id);
  } catch (const motive::BundleError& error) {
    motive::fuzz::CheckMessage(error);
  }
  return 0;
}
