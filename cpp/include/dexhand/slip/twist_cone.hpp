#pragma once
/// \file
/// A polyhedral cone of twists {t : A t >= 0} (rows of A are wrenches [f; m], the
/// product is the virtual coefficient of seed 000 eq. 2.24, t = [v; w] in the library's
/// order), with an exact membership test and an exact enumeration of its generators
/// (cddlib's double description in GMP rational arithmetic). This is the form of the
/// permissible twists of seed 000 eq. 2.30-2.31 and 2.48 and of the preferred twists of
/// eq. 3.1.
///
/// Exactness: each row is scaled by a power of two so that its largest entry lies in
/// [0.5, 1), then rounded to a multiple of 2^-40 (kRowQuantum). The rounded rows are the
/// cone's definition; every test and enumeration on them is exact. The rounding lets
/// rows that are equal up to floating-point error (a wrench and its opposite written
/// through a rotation) be exactly opposite; with axis-aligned frames it changes nothing.

#include <vector>

#include <Eigen/Core>

#include "dexhand/spatial/twist.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand::slip {

/// Rows of a twist cone: k x 6 wrenches [f; m].
using ConeRows = Eigen::Matrix<double, Eigen::Dynamic, 6>;

/// The generators of a cone: C = span(lineality) + cone(rays).
struct ConeGenerators {
  /// A basis of the largest linear subspace in the cone (each of unit length, twists).
  std::vector<Twist> lineality;
  /// The extreme rays of the cone modulo its lineality (each of unit length), as cddlib
  /// returns them (not necessarily orthogonal to the lineality space).
  std::vector<Twist> rays;
  /// Dimension of the cone's linear hull (0 for {0}).
  int dimension = 0;
  /// With generators(probe): the exact sign (-1, 0, +1) of probe . g for each lineality
  /// vector and each ray (the rational generators, before conversion to double).
  std::vector<int> lineality_probe_sign, ray_probe_sign;
  /// True if the cone is {0}.
  bool is_zero() const { return lineality.empty() && rays.empty(); }
};

/// A polyhedral cone of twists {t : A t >= 0}.
class TwistCone {
 public:
  /// The whole twist space (no rows).
  TwistCone();
  /// \param[in] rows k x 6 wrenches; rows of zeros are dropped.
  /// \throws std::invalid_argument if an entry is not finite (naming the row).
  explicit TwistCone(const ConeRows& rows);

  /// The rows after the rounding described in the file comment (k x 6).
  const ConeRows& rows() const { return rows_; }
  int num_rows() const { return static_cast<int>(rows_.rows()); }

  /// \brief Exact test: every row's virtual coefficient with \p t (the double values
  /// taken exactly) is >= 0.
  bool contains(const Twist& t) const;

  /// \brief Exact sign of row \p i times \p t: -1, 0 or +1.
  int row_sign(int i, const Twist& t) const;

  /// \brief The cone's generators by the double description method (cddlib, GMP
  /// rationals), converted to double at the end.
  /// \throws std::runtime_error if cddlib reports an error.
  ConeGenerators generators() const;
  /// As generators(), with the exact signs of \p probe . g filled in.
  ConeGenerators generators(const Wrench& probe) const;

  /// The cone of the rows of both (the intersection).
  TwistCone intersect(const TwistCone& other) const;

 private:
  ConeGenerators enumerate(const Wrench* probe) const;
  ConeRows rows_;
};

/// \brief Twists that keep the object in a plane: the rows +-f_z, +-m_x, +-m_y of the
/// reference frame, so that v_z = w_x = w_y = 0 (used for the thesis's planar examples
/// of ch. 7.2).
TwistCone planar_motion_cone();

}  // namespace dexhand::slip
