// The fish's travelling-wave kinematics (bodies/undulation.hpp) against its own definition:
// derivatives equal finite differences of h, the head does not move, the smooth start is C².
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deltaplus/bodies/undulation.hpp"

using dp::Undulation;

namespace {
Undulation seed_fish() {
  // The seed notes' NACA0012 chord; amplitude, wavelength and period of Sun et al. 2018's order.
  Undulation u;
  u.length = 0.37;
  u.amplitude = 0.1 * 0.37;
  u.wavelength = 0.37;
  u.period = 1.0;
  u.ramp_time = 1.0;
  return u;
}
}  // namespace

TEST(Undulation, DerivativesMatchFiniteDifferences) {
  const Undulation u = seed_fish();
  const double e = 1e-5;
  for (double t : {0.1, 0.5, 0.99, 1.0, 1.3, 2.7})
    for (double s : {0.25, 0.5, 0.8, 1.0}) {
      const double x = s * u.length;
      const auto d = u.displacement(x, t);
      const double fd1 = (u.displacement(x, t + e)[0] - u.displacement(x, t - e)[0]) / (2 * e);
      const double fd2 = (u.displacement(x, t + e)[1] - u.displacement(x, t - e)[1]) / (2 * e);
      EXPECT_NEAR(d[1], fd1, 1e-7) << "t = " << t << ", s = " << s;
      // a2''' jumps at t0, where the central difference of ∂h/∂t is first-order only.
      EXPECT_NEAR(d[2], fd2, (t == u.ramp_time ? 1e-5 : 1e-6) * (1.0 + std::abs(fd2))) << "t = " << t << ", s = " << s;
      const double fdx = (u.displacement(x + e, t)[0] - u.displacement(x - e, t)[0]) / (2 * e);
      if (s < 1.0) EXPECT_NEAR(u.slope(x, t), fdx, 1e-7) << "t = " << t << ", s = " << s;
    }
}

TEST(Undulation, RigidHeadAndTailAmplitude) {
  const Undulation u = seed_fish();
  for (double t : {0.3, 1.0, 2.2})
    for (double s : {0.0, 0.1, 0.2}) {
      const auto d = u.displacement(s * u.length, t);
      EXPECT_EQ(d[0], 0.0);
      EXPECT_EQ(d[1], 0.0);
      EXPECT_EQ(d[2], 0.0);
    }
  // After the start the tail's excursion reaches h_max (a1(1) = 1) over a period.
  double peak = 0.0;
  for (int k = 0; k < 1000; ++k) peak = std::max(peak, std::abs(u.displacement(u.length, 2.0 + k * 1e-3)[0]));
  EXPECT_NEAR(peak, u.amplitude, 1e-6 * u.amplitude);
  EXPECT_NEAR(u.envelope(0.6), 0.25, 1e-15);  // ((0.6 − 0.2)/0.8)²
}

TEST(Undulation, SmoothStartIsTwiceDifferentiable) {
  const double t0 = 0.8;
  const auto before = dp::smooth_start(t0 - 1e-9, t0), after = dp::smooth_start(t0 + 1e-9, t0);
  EXPECT_NEAR(before[0], after[0], 1e-8);
  EXPECT_NEAR(before[1], after[1], 1e-7);
  EXPECT_NEAR(before[2], after[2], 1e-6);
  const auto start = dp::smooth_start(0.0, t0);
  EXPECT_EQ(start[0], 0.0);
  EXPECT_EQ(start[1], 0.0);
  EXPECT_NEAR(dp::smooth_start(0.5 * t0, t0)[0], 0.5, 1e-15);
}
