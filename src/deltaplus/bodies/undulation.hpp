#pragma once
// Travelling-wave kinematics of the swimming foil (Sun, Colagrossi & Zhang 2018, TAML 8:115;
// formulation.md "The fish body"): the midline's lateral displacement
//   h(x, t) = h_max a1(s) a2(t) sin[2π(x/λ − t/T)],  s = x/L,
//   a1(s) = ((s − s_r)/(1 − s_r))² for s > s_r (s_r = 0.2: the rigid head), 0 before,
//   a2(t) = the smooth start of ramp time t0,
// with its time derivatives taken analytically, so body particles carry exact velocities and
// accelerations into the pressure extrapolation.
#include <array>

namespace dp {

/// The smooth start s(t) = t/t0 − sin(2πt/t0)/(2π) for t < t0, 1 after, and its first two
/// derivatives (shared by the fish's a2 and the bodies' prescribed motions).
std::array<double, 3> smooth_start(double t, double t0);

struct Undulation {
  double length = 1.0;          ///< L, the chord
  double amplitude = 0.1;       ///< h_max
  double wavelength = 1.0;      ///< λ
  double period = 1.0;          ///< T
  double ramp_time = 0.0;       ///< t0 (0: no smooth start)
  double rigid_fraction = 0.2;  ///< s_r: the front of the body that does not bend

  /// a1(s) (the amplitude envelope along the chord).
  [[nodiscard]] double envelope(double s) const;

  /// h, ∂h/∂t, ∂²h/∂t² at chord position x (from the leading edge) and time t.
  [[nodiscard]] std::array<double, 3> displacement(double x, double t) const;

  /// ∂h/∂x (the midline slope: how much a lateral-shift-only body stretches, sqrt(1 + h_x²)).
  [[nodiscard]] double slope(double x, double t) const;
};

}  // namespace dp
