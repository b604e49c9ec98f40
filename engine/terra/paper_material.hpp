#pragma once
// The paper's soil and wheel materials (PAPER.md Tables 1-2).
#include "dem/material.hpp"

namespace terra {

inline dem::Material paper_soil() { return {"soil", 2300.0, 0.024e9, 0.3}; }

// Table 2, soil-soil row: kn, kt from G and nu; cn = ct = 0.3; mu_c 0.75; mu_r 0.9; kc 5 kPa.
inline dem::ContactLaw paper_soil_soil_law() {
  dem::ContactLaw law;
  law.kn = 45.71e6;
  law.kt = 56.47e6;
  law.cn = law.ct = 0.3;
  law.mu_c = 0.75;
  law.mu_r = 0.9;
  law.kc = 5000.0;
  return law;
}

// Table 2, wheel-soil row: as soil-soil but mu_c 0.1 and no cohesion.
inline dem::ContactLaw paper_wheel_soil_law() {
  dem::ContactLaw law = paper_soil_soil_law();
  law.mu_c = 0.1;
  law.kc = 0.0;
  return law;
}

}  // namespace terra
