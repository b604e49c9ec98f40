#pragma once
// The contact law (PAPER.md §1 eqs. 1-6 and §1b), as the scalar reference: the one
// evaluator of contact_law-inl.hpp with one contact per call (lane = double). The
// vectorised evaluator (contact_batch.cpp) is the same source with several contacts per
// instruction; forces.cpp runs either (Numerics::contact_kernel) and walls always here.
#include <algorithm>
#include <cmath>

#include "dem/types.hpp"

// The kernels run millions of times a step; they must inline into the contact loop.
#define DEM_KERNEL [[gnu::always_inline]] inline

namespace dem::law {

// One contact per lane.
struct ScalarLanes {
  using V = double;
  using M = bool;
  DEM_KERNEL static V splat(double a) { return a; }
  DEM_KERNEL static V sqrt(V a) { return std::sqrt(a); }
  DEM_KERNEL static V abs(V a) { return std::abs(a); }
  DEM_KERNEL static V min(V a, V b) { return std::min(a, b); }
  DEM_KERNEL static V neg(V a) { return -a; }
  DEM_KERNEL static V select(M m, V a, V b) { return m ? a : b; }
  DEM_KERNEL static M not_(M m) { return !m; }
  DEM_KERNEL static M or_(M a, M b) { return a | b; }  // both evaluated: no branch
  DEM_KERNEL static bool any(M m) { return m; }
};

#include "dem/contact_law-inl.hpp"

}  // namespace dem::law
