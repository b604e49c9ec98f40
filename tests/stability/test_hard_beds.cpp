// Beds at the edge of the step and of cohesion (issue #16): a resting bed at 0.95 of the
// allowed Rayleigh step with the paper's near-zero damping for 10^5 steps (energy
// bounded, no creep), and a pour with ten times the paper's cohesion (grains clump and
// bridge). Small beds here; studies/stability.yaml runs bigger ones.
#include <catch2/catch.hpp>

#include "hard_cases.hpp"

TEST_CASE("a resting bed at 0.95 of the allowed step stays at rest for 1e5 steps", "[stability][bed]") {
  stability::RestingBed bed;  // 90 grains, settled, then 100,000 steps at rest
  const stability::Outcome o = stability::resting_bed(bed);
  INFO(stability::markdown_row(o));
  CHECK(o.passed());
  CHECK(o.steps > bed.steps);
}

TEST_CASE("ten times the paper's cohesion: grains clump, nothing blows up, the ledger closes", "[stability][bed]") {
  const stability::Outcome o = stability::cohesive_pour({});
  INFO(stability::markdown_row(o));
  CHECK(o.passed());
}
