// A one-object domain for store-level tests that need a domain to write but
// none of the mini bundle's files.
#pragma once

#include "common/mini_bundle.h"  // BoxMesh
#include "reasoning/types.h"
#include "store/database.h"  // DemoRecord

#include <string>

namespace motive::testing {

/// A one-object domain for store-level tests: "unit", a 1.2 × 0.8 m table
/// and the cracker box of MiniObjects (obj_id 2).
inline Domain OneBoxDomain() {
  Domain domain;
  domain.name = "unit";
  domain.table_max = Eigen::Vector2d(1.2, 0.8);
  ObjectModel box;
  box.name = "cracker_box";
  box.obj_id = 2;
  box.mesh = BoxMesh(0.06, 0.158, 0.21);
  box.size = box.mesh.Bounds().sizes();
  domain.objects.push_back(box);
  return domain;
}

/// A demo record to write with Database::WriteDemo: id, 30 fps, `num_frames`,
/// poses from ground truth, a stand-in source hash.
inline DemoRecord StoredDemoRecord(const std::string& id, int num_frames) {
  DemoRecord demo;
  demo.info.id = id;
  demo.info.fps = 30;
  demo.info.num_frames = num_frames;
  demo.source_sha256 = "abc";
  demo.pose_source = "gt";
  return demo;
}

}  // namespace motive::testing
