// scene_gt.json for a demo of 1..64 frames (first byte) of the mini domain,
// then on to world-frame tracks as the importer does: a BundleError at most.
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto input = motive::fuzz::SplitInput(data, size);
  const motive::Domain& domain = motive::fuzz::FuzzDomain();
  try {
    const auto poses = motive::ParseSceneGt(input.text, "demos/000001/scene_gt.json", input.num_frames, domain);
    motive::DemoCamera camera;
    camera.frames.push_back({Eigen::Matrix3d::Identity(), motive::testing::MiniX_CW()});
    (void)motive::ToWorldTracks(poses, nullptr, camera, domain, 30.0);
  } catch (const motive::BundleError& error) {
    motive::fuzz::CheckMessage(error);
  }
  return 0;
}
