// Shared helpers of the fuzz targets: split the fuzzer's bytes into a few
// small integer parameters and the text under test, a fixed domain, and the
// check of a bundle reader's refusal.
#pragma once

#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace motive::fuzz {

/// The first byte picks a frame count in 1..64 (so that frame keys and
/// im_ids both in and out of range are reachable); the rest is the text.
struct FramedText {
  int num_frames = 1;
  std::string text;
};

inline FramedText SplitInput(const uint8_t* data, size_t size) {
  FramedText input;
  if (size == 0) return input;
  input.num_frames = 1 + data[0] % 64;
  input.text.assign(reinterpret_cast<const char*>(data + 1), size - 1);
  return input;
}

/// The mini bundle's domain (three objects, four regions), parsed once.
inline const Domain& FuzzDomain() {
  static const Domain domain = ParseDomainJson(testing::MiniDomainJson(), "domain.json");
  return domain;
}

/// A refusal is one line of bounded length whatever the input holds
/// (bundle_reader.h): a newline or a message past 1 KiB aborts, as a crash.
inline void CheckMessage(const BundleError& error) {
  const std::string_view what = error.what();
  if (what.find_first_of("\n\r") != std::string_view::npos || what.size() > 1024) std::abort();
}

}  // namespace motive::fuzz
