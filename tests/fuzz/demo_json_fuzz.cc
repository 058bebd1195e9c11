// demo.json: parses into DemoInfo or is a BundleError of one line, nothing
// else; read alone and against the mini domain, as import reads it. Against
// the domain, what is accepted is ground truth of the domain: every goal atom
// in its vocabulary, the blocking object one of its objects.
#include "fuzz/fuzz_input.h"
#include "reasoning/atoms.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const motive::Domain* domain : {static_cast<const motive::Domain*>(nullptr), &motive::fuzz::FuzzDomain()}) {
    try {
      const motive::DemoInfo info = motive::ParseDemoJson(text, "demos/000001/demo.json", "000001", domain);
      if (!std::is_sorted(info.goal.begin(), info.goal.end()) ||
          std::adjacent_find(info.goal.begin(), info.goal.end()) != info.goal.end())
        std::abort();  // the goal is a set
      if (!domain) continue;
      for (const auto& atom : info.goal)
        if (!motive::IsValidAtom(*domain, atom)) std::abort();
      if (!info.blocking_object.empty() && !domain->FindObject(info.blocking_object)) std::abort();
    } catch (const motive::BundleError& error) {
      motive::fuzz::CheckMessage(error);
    }
  }
  return 0;
}
