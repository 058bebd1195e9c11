// scene_gt.json for a demo of 1..64 frames (first byte) of the mini domain,
// then on to world-frame tracks as the importer does: a BundleError at most.
// Where the strict reader (no JSON document) takes the file, the document
// reader must read the same poses, bit for bit.
#include "fuzz/fuzz_input.h"

#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto input = motive::fuzz::SplitInput(data, size);
  const motive::Domain& domain = motive::fuzz::FuzzDomain();
  const auto strict = motive::detail::ParseSceneGtStrict(input.text, input.num_frames, domain);
  motive::CameraFramePoses poses;
  try {
    poses = motive::ParseSceneGt(input.text, "demos/000001/scene_gt.json", input.num_frames, domain);
  } catch (const motive::BundleError& error) {
    if (strict) std::abort();  // the strict reader takes valid files only
    motive::fuzz::CheckMessage(error);
    return 0;
  }
  if (strict) {
    const auto document =
        motive::detail::ParseSceneGtDocument(input.text, "demos/000001/scene_gt.json", input.num_frames, domain);
    if (document.size() != strict->size()) std::abort();
    for (size_t frame = 0; frame < document.size(); ++frame) {
      if (document[frame].size() != (*strict)[frame].size()) std::abort();
      for (const auto& entry : document[frame]) {
        const auto found = (*strict)[frame].find(entry.first);
        if (found == (*strict)[frame].end() ||
            std::memcmp(entry.second.matrix().data(), found->second.matrix().data(), sizeof(double) * 16) != 0)
          std::abort();
      }
    }
  }
  try {
    motive::DemoCamera camera;
    camera.frames.push_back({Eigen::Matrix3d::Identity(), motive::testing::MiniX_CW()});
    (void)motive::ToWorldTracks(poses, nullptr, camera, domain, 30.0);
  } catch (const motive::BundleError& error) {
    motive::fuzz::CheckMessage(error);
  }
  return 0;
}
