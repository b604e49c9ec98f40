// Restitution dashpots too stiff for the step (issue #16, found by the energy ledger): a
// bar pinching grains at 0.2 and 0.1 of the Rayleigh step makes the explicit tangential
// dashpots unstable, and without the dashpot guard they put energy in. With it the run
// at 0.1 stops while the bar pinches the grains, naming the particle, the step and the
// rate, before any dashpot has; at 0.05 the same case runs through with every dashpot
// dissipating.
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>

#include "hard_cases.hpp"

namespace {

double figure(const stability::Outcome& o, const std::string& key) {
  for (const auto& [k, v] : o.figures)
    if (k == key) return v;
  FAIL("no figure " << key);
  return 0.0;
}

}  // namespace

TEST_CASE("without the dashpot guard, restitution dashpots at 0.2 of the Rayleigh step put energy in",
          "[stability][dashpots]") {
  stability::PushedBar push;  // dt 2e-5 s
  push.max_dashpot_rate = std::numeric_limits<double>::infinity();
  const stability::Outcome o = stability::pushed_bar(push);
  INFO(stability::markdown_row(o));
  CHECK(o.ran);
  CHECK(figure(o, "damping_tangential_J") < 0.0);
  CHECK_FALSE(o.passed());
  CHECK(figure(o, "worst_dashpot_rate") > 2.0);
}

TEST_CASE("at 0.1 of the Rayleigh step the dashpot guard stops the pinch before any dashpot puts energy in",
          "[stability][dashpots]") {
  stability::PushedBar push;
  push.dt = 1e-5;
  push.max_dashpot_rate = std::numeric_limits<double>::infinity();
  const stability::Outcome unguarded = stability::pushed_bar(push);
  INFO(stability::markdown_row(unguarded));
  CHECK(figure(unguarded, "damping_tangential_J") < 0.0);

  push.max_dashpot_rate = dem::Numerics{}.max_dashpot_rate;
  const stability::Outcome o = stability::pushed_bar(push);
  INFO(stability::markdown_row(o));
  CHECK(o.steps > static_cast<std::int64_t>(0.3 / push.dt));  // past the settling, while the bar pushes
  CHECK(o.stopped_by == dem::Check::kDashpotOvershoot);
  CHECK(o.refused());
  CHECK(o.passed());  // the dashpots' work and the ledger held up to the stop
  CHECK(figure(o, "damping_tangential_J") >= 0.0);
  CHECK(figure(o, "damping_normal_J") >= 0.0);
  CHECK_THAT(o.failure, Catch::Contains("at step") && Catch::Contains("particle") &&
                            Catch::Contains("Numerics::max_dashpot_rate") && Catch::Contains("below a time step of"));
}

TEST_CASE("at a quarter of that step the pinched grains' dashpots stay below the bound and dissipate",
          "[stability][dashpots]") {
  stability::PushedBar push;
  push.dt = 5e-6;
  const stability::Outcome o = stability::pushed_bar(push);
  INFO(stability::markdown_row(o));
  CHECK(o.ran);
  CHECK(o.passed());
  CHECK(figure(o, "worst_dashpot_rate") < 2.0);
  CHECK(figure(o, "damping_tangential_J") > 0.0);
}
