#include "deltaplus/bodies/undulation.hpp"

#include <cmath>
#include <numbers>

namespace dp {

std::array<double, 3> smooth_start(double t, double t0) {
  if (t0 <= 0.0 || t >= t0) return {1.0, 0.0, 0.0};
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double arg = two_pi * t / t0;
  return {t / t0 - std::sin(arg) / two_pi, (1.0 - std::cos(arg)) / t0, two_pi * std::sin(arg) / (t0 * t0)};
}

double Undulation::envelope(double s) const {
  if (s <= rigid_fraction) return 0.0;
  const double r = (s - rigid_fraction) / (1.0 - rigid_fraction);
  return r * r;
}

std::array<double, 3> Undulation::displacement(double x, double t) const {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double a1 = envelope(x / length);
  const auto [a2, da2, dda2] = smooth_start(t, ramp_time);
  const double phase = two_pi * (x / wavelength - t / period);
  const double w = two_pi / period;  // dφ/dt = −w
  const double sn = std::sin(phase), cs = std::cos(phase);
  const double A = amplitude * a1;
  return {A * a2 * sn, A * (da2 * sn - w * a2 * cs), A * (dda2 * sn - 2.0 * w * da2 * cs - w * w * a2 * sn)};
}

double Undulation::slope(double x, double t) const {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double s = x / length;
  const double a2 = smooth_start(t, ramp_time)[0];
  const double phase = two_pi * (x / wavelength - t / period);
  double da1 = 0.0;
  if (s > rigid_fraction) da1 = 2.0 * (s - rigid_fraction) / ((1.0 - rigid_fraction) * (1.0 - rigid_fraction) * length);
  return amplitude * a2 * (da1 * std::sin(phase) + envelope(s) * std::cos(phase) * two_pi / wavelength);
}

}  // namespace dp
