#pragma once
/// \file
/// The contact type from the contact wrench (seed 000 ch. 6): Coulomb friction in two
/// dimensions (eq. 6.2) and, in three, Coulomb friction for the tangential force with
/// the Hertz twisting limit M = beta F^(4/3) for the moment about the normal
/// (eq. 6.17-6.19). Wrenches are the finger's on the object in the contact frame (z the
/// outward normal), so the normal force the finger presses with is F = -f_z.

#include "dexhand/slip/contact_type.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand::slip {

/// \brief Seed 000 eq. 6.2 in the fingertip numbering: a planar contact with tangential
/// force \p tangential and normal component \p normal (f_z in the contact frame, N;
/// pressing is negative): no contact (4) if normal >= 0; point with friction (2) if
/// |tangential| < mu |normal|; else point without friction (3, sliding). (The thesis
/// numbers these 1, 2, 3 in its 2D section.)
/// \throws std::invalid_argument if mu < 0 or an input is not finite.
ContactType coulomb_contact_type_2d(double tangential, double normal, double mu);

/// \brief The 3D relation (after seed 000 sec. 6.3, whose text stops at eq. 6.19; this
/// composition is ours): with F = -f_z,
/// - F <= 0: no contact (4);
/// - |(f_x, f_y)| >= mu F: the contact slides, point without friction (3);
/// - else |m_z| >= twisting_coefficient F^(4/3) (eq. 6.17): it twists, point with
///   friction (2);
/// - else it sticks and resists twisting, soft finger (1).
/// \param[in] twisting_coefficient beta of eq. 6.17-6.18 (N^(-1/3) m), from
///            hertz_twisting_coefficient(); 0 makes every pressing contact that does not
///            slide a point contact with friction (no twisting limit).
/// \throws std::invalid_argument if mu < 0, beta < 0 or an input is not finite.
ContactType contact_type_from_wrench(const Wrench& contact_wrench, double mu,
                                     double twisting_coefficient);

}  // namespace dexhand::slip
