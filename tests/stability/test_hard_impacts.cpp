// Grazing impacts (issue #16; LAMMPS #5007: a wall with tangential history gained up to
// 34 % kinetic energy at grazing incidence): a grain at 60-88 degrees on a plane wall, a
// frozen grain and a clump member, mu 0.1-0.75, with and without cohesion, at the
// paper's step and at a quarter of it. No NaN, overlap below the guard, the ledger closes
// to Verlet's bound, and no energy is gained (hard_cases.hpp).
#include <catch2/catch.hpp>

#include <algorithm>

#include "hard_cases.hpp"

TEST_CASE("grazing impacts on a plane, a frozen grain and a clump member gain no energy", "[stability][impact]") {
  for (const stability::Target target :
       {stability::Target::kPlane, stability::Target::kFrozenSphere, stability::Target::kClumpMember}) {
    for (const double angle : {60.0, 75.0, 88.0}) {
      for (const double mu : {0.1, 0.75}) {
        for (const bool cohesion : {false, true}) {
          for (const double dt : {3e-5, 0.75e-5}) {
            const stability::Outcome o = stability::grazing_impact(
                {.target = target, .angle = angle, .mu = mu, .cohesion = cohesion, .dt = dt});
            INFO(stability::markdown_row(o));
            CHECK(o.passed());
            // it did slide along its partner (every mu here is above zero)
            const auto sliding = std::find_if(o.figures.begin(), o.figures.end(),
                                              [](const auto& f) { return f.first == "sliding_J"; });
            REQUIRE(sliding != o.figures.end());
            CHECK(sliding->second > 0.0);
          }
        }
      }
    }
  }
}
