// poses.csv (BOP19 results) for scene 1, a demo of 1..64 frames (first
// byte) of the mini domain, then on to world-frame tracks with scores.
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto input = motive::fuzz::SplitInput(data, size);
  const motive::Domain& domain = motive::fuzz::FuzzDomain();
  try {
    motive::FrameScores scores;
    const auto poses =
        motive::ParsePosesCsv(input.text, "demos/000001/poses.csv", input.num_frames, domain, 1, &scores);
    motive::DemoCamera camera;
    camera.frames.push_back({Eigen::Matrix3d::Identity(), motive::testing::MiniX_CW()});
    (void)motive::ToWorldTracks(poses, &scores, camera, domain, 30.0);
  } catch (const motive::BundleError& error) {
    motive::fuzz::CheckMessage(error);
  }
  return 0;
}
