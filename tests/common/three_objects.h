// The mini bundle's three objects (common/mini_bundle.h) as a bare Domain:
// names and obj_ids only, no table, regions or models.
#pragma once

#include "reasoning/types.h"

#include <string>
#include <utility>
#include <vector>

namespace motive::testing {

inline Domain ThreeObjects() {
  Domain domain;
  for (const auto& [name, id] :
       std::vector<std::pair<std::string, int>>{{"cracker_box", 2}, {"tomato_soup_can", 4}, {"bowl", 13}}) {
    ObjectModel object;
    object.name = name;
    object.obj_id = id;
    domain.objects.push_back(object);
  }
  return domain;
}

}  // namespace motive::testing
