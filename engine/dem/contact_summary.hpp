#pragma once
// What one force evaluation saw (forces.hpp); the guards read the worst overlap.
#include <vector>

namespace dem {

struct ContactSummary {
  int contacts = 0;                 // touching pairs (spheres, members, walls)
  std::vector<int> body_contacts;   // member-sphere contacts per body
  double worst_overlap_ratio = 0.0; // overlap / smaller radius
  int worst_i = -1, worst_j = -1;   // j = -1 - wall for a wall contact
};

}  // namespace dem
