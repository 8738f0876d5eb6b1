// The front as a mass fraction (output.front_mass_fraction): against the exact order statistic
// of particles on a line, both travel directions, and the farthest particle for fraction 0.
#include <gtest/gtest.h>

#include "cases.hpp"

using namespace slidechain::sph;

TEST(Front, MassFractionOfParticlesOnALine) {
  cases::Built b;
  const double dx = 0.1;
  b.c.dx = dx;
  b.c.end_time = 1.0;
  b.c.rheology.law = RheologyLaw::Newtonian;
  b.c.rheology.mu = 1.0;
  b.c.gy = 0.0;
  b.c.sound_speed = 10.0;
  cases::fill_block(b.in, dx, 0.0, 0.0, 100 * dx, dx);  // x_i = (i + 1/2) dx, i = 0..99, equal masses
  {
    Solver s(b.c, b.in);
    EXPECT_NEAR(s.front_at(0.0), 100 * dx, 1e-12);   // farthest particle + dx/2
    // 5 % beyond: the sixth particle from the +x end (i = 94) carries the mass past 5 %
    EXPECT_NEAR(s.front_at(0.05), 95 * dx, 1e-12);
    EXPECT_NEAR(s.front_at(0.5), 50 * dx, 1e-12);    // i = 49: 51 % beyond
  }
  {
    // the two particles beyond x = 98 dx leave the domain (removed at the start): their mass
    // stays counted beyond the front: 2 gone + i = 97..94 is the first count above 5 (i = 94), the
    // same front as with the two still there
    cases::Built c = b;
    c.c.has_domain = true;
    c.c.domain[0] = -1.0; c.c.domain[1] = 98 * dx; c.c.domain[2] = -1.0; c.c.domain[3] = 1.0;
    Solver s(c.c, c.in);
    EXPECT_EQ(s.removed(), 2);
    EXPECT_NEAR(s.front_at(0.05), 95 * dx, 1e-12);
    EXPECT_NEAR(s.front_at(0.01), 98 * dx, 1e-12);  // more than 1 % gone: the farthest remaining
  }
  b.c.front_positive_x = false;
  {
    Solver s(b.c, b.in);
    EXPECT_NEAR(s.front_at(0.0), 0.0, 1e-12);
    EXPECT_NEAR(s.front_at(0.05), 5 * dx, 1e-12);    // i = 5, minus dx/2
  }
}
