#pragma once
/// \file
/// Hertz contact of a hemispherical compliant fingertip on a flat counter-surface
/// (seed 000 sec. 6.3, eq. 6.3-6.19), in SI units (N, m, Pa). The counter-surface is
/// rigid unless its modulus is given (eq. 6.8; eq. 6.11 is the rigid case).

#include <limits>

namespace dexhand::slip {

/// \brief Seed 000 eq. 6.8 / 6.11: Delta = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 (1/Pa); a rigid
/// counter-surface (E2 = inf) gives (1 - nu1^2)/E1.
/// \throws std::invalid_argument on a modulus <= 0 or a Poisson ratio outside [0, 0.5].
double hertz_compliance(double modulus, double poisson,
                        double modulus2 = std::numeric_limits<double>::infinity(),
                        double poisson2 = 0.0);

/// \brief Seed 000 eq. 6.9: the contact radius a = (3 F R Delta / 4)^(1/3) (m) of a
/// hemisphere of radius \p radius (m) pressed with normal force \p force (N >= 0).
/// \throws std::invalid_argument on a negative force or radius <= 0, or bad moduli.
double hertz_contact_radius(double force, double radius, double modulus, double poisson,
                            double modulus2 = std::numeric_limits<double>::infinity(),
                            double poisson2 = 0.0);

/// \brief Seed 000 eq. 6.4-6.5: the peak pressure P0 = 3 F / (2 pi a^2) (Pa); 0 for F = 0.
double hertz_peak_pressure(double force, double radius, double modulus, double poisson,
                           double modulus2 = std::numeric_limits<double>::infinity(),
                           double poisson2 = 0.0);

/// \brief Seed 000 eq. 6.13-6.15: the largest moment about the normal the contact
/// carries before it twists, M = 3 pi mu a F / 16 (N m), with a of eq. 6.9.
double hertz_max_twisting_moment(double force, double mu, double radius, double modulus,
                                 double poisson,
                                 double modulus2 = std::numeric_limits<double>::infinity(),
                                 double poisson2 = 0.0);

/// \brief Seed 000 eq. 6.17-6.18: the coefficient beta of M = beta F^(4/3),
/// beta = (3 pi mu / 16) (3 R Delta / 4)^(1/3) (N^(-1/3) m).
double hertz_twisting_coefficient(double mu, double radius, double modulus, double poisson,
                                  double modulus2 = std::numeric_limits<double>::infinity(),
                                  double poisson2 = 0.0);

}  // namespace dexhand::slip
