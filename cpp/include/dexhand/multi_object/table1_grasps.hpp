#pragma once
/// \file
/// Seed 002 sec. 7, fig. 3 and table 1: four planar grasps, built from the text (the
/// figure is not in the OCR seed). Discs (uniform, mass 1 kg, I = m R^2 / 2), friction
/// mu = 0.5 at every contact; coordinates are integers in mm (times 1e-3 m), so that
/// tests can compute exact rational ranks from the same numbers.
/// - (a) two discs R = 25 mm side by side, touching; one finger under each, at
///   (-3/5, -4/5) R and (3/5, -4/5) R from its centre: the fingers push up and in, so
///   the pair cannot be accelerated downward (Condition 3 fails).
/// - (b) the same discs with the fingers on the line of centres, at -R and +R: the
///   pair can slide vertically with the fingers fixed (Condition 1 fails).
/// - (c) (a) plus a finger over each disc at (-3/5, 4/5) R and (3/5, 4/5) R.
/// - (d) four discs in pairwise contact along a triangle pair: centres A (0, 0),
///   B (100, 0), C (0, 75), D (72, 96) mm with radii 25, 75, 50, 25 (A-B-C a 3-4-5
///   triangle, D the mirror of A across BC), contacts A-B, A-C, B-C, B-D, C-D, and a
///   finger on each disc.

#include "dexhand/multi_object/multi_object_grasp.hpp"

namespace dexhand {

/// \brief The grasp of fig. 3 (\p which = 'a', 'b', 'c' or 'd').
/// \throws std::invalid_argument for another letter.
MultiObjectGrasp table1_grasp(char which);

}  // namespace dexhand
