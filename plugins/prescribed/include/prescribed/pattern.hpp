#pragma once
/// @file pattern.hpp  The pattern generators of Harischandra, Cabelguen & Ekeberg (2010), §2.2:
///
///     Eq. 2:  E_p = A ||sin^3(theta)||          (protractor, abductor, extensor, axial muscles)
///     Eq. 3:  E_r = A (1 - ||sin^3(theta)||)    (retractor, adductor, flexor)
///
/// with theta = 2 pi f t + phi_i. ||x|| is the half-wave rectification max(x, 0) by default
/// (Rectify::kHalf) or |x| (Rectify::kAbs). Header-only and free of any simulator dependency.
#include <cmath>
#include <stdexcept>
#include <string>

namespace salamander::prescribed {

enum class Rectify { kHalf, kAbs };

/// Parses "half" / "abs". @throws std::invalid_argument listing both.
inline Rectify ParseRectify(const std::string& s) {
  if (s == "half") return Rectify::kHalf;
  if (s == "abs") return Rectify::kAbs;
  throw std::invalid_argument("prescribed: rectify must be 'half' or 'abs', got '" + s + "'");
}

/// ||sin^3(theta)|| in [0, 1].
inline double RectifiedSinCubed(double theta, Rectify mode) {
  const double s = std::sin(theta);
  const double c = s * s * s;
  return mode == Rectify::kHalf ? (c > 0 ? c : 0.0) : std::fabs(c);
}

/// Eq. 2: A ||sin^3(theta)||.
inline double PatternEp(double amplitude, double theta, Rectify mode = Rectify::kHalf) {
  return amplitude * RectifiedSinCubed(theta, mode);
}

/// Eq. 3: A (1 - ||sin^3(theta)||).
inline double PatternEr(double amplitude, double theta, Rectify mode = Rectify::kHalf) {
  return amplitude * (1.0 - RectifiedSinCubed(theta, mode));
}

}  // namespace salamander::prescribed
