// scene_camera.json for a demo of 1..64 frames (first byte): a camera or a
// BundleError, nothing else.
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto input = motive::fuzz::SplitInput(data, size);
  try {
    (void)motive::ParseSceneCamera(input.text, "demos/000001/scene_camera.json", input.num_frames);
  } catch (const motive::BundleError& error) {
    motive::fuzz::CheckMessage(error);
  }
  return 0;
}
