#pragma once
/// \file
/// Seed 002 sec. 3: m objects held by n fingers with r object-object contacts, every
/// contact rolling (no slip, no spin about the normal), and the motion constraint
/// D_L p_LF = D_B p_B (eq. 1-3).
///
/// Spatial grasps: object i has the twist p_Bi = [v_i; w_i] (6, palm frame, v at its
/// centre of gravity); a contact gives 4 rows: the velocity of the object's material
/// point at the contact, v_i + w_i x r, and the spin about the contact normal, n^T w_i
/// (eq. 1-2: D_Bij = [I, -(r x); 0, n^T], r = contact point - centre). Planar grasps
/// (sec. 7): p_Bi = [v_x, v_y, w] (3) and 2 rows per contact (no spin about an in-plane
/// normal): [1, 0, -r_y; 0, 1, r_x]. With c = 4 (spatial) or 2 (planar) rows per contact
/// and d = 6 or 3 object coordinates:
///   D_L = [I_cn; 0]  ((cn + cr) x cn)   D_LB (cn x dm)   D_O (cr x dm)   D_B = [D_LB; D_O]
/// and for the object-object contact t between objects i < l, D_O's row block is
/// D_Oi (at i) - D_Ol (at l): the two material points move together.
///
/// Contact wrenches (sec. 4, eq. 8): f_CB and f_CO stack per contact [f; n_n] (spatial,
/// force and moment about the normal) or [f_x; f_y] (planar), palm frame; object l
/// applies f_COt to object i (i < l), and -f_COt to object l.

#include <vector>

#include <Eigen/Core>

namespace dexhand {

enum class GraspSpace { kPlanar, kSpatial };

struct GraspObject {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< centre of gravity (m; z ignored if planar)
  double mass = 1.0;                                 ///< kg, > 0
  /// Rotational inertia about the centre (kg m^2), palm axes; planar grasps use (2, 2).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();
};

struct FingerObjectContact {
  int object = -1;                                   ///< index of the touched object
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< m, palm frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX(); ///< into the object (normalised)
  double mu = 0.5;          ///< Coulomb friction (> 0)
  double mu_torsion = 0.0;  ///< m, spin friction |n_n| <= mu_torsion f_n (spatial)
};

struct ObjectObjectContact {
  int object_i = -1;  ///< the object the force f_CO acts on (object_i < object_l)
  int object_l = -1;  ///< the object that applies it
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< m, palm frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< into object_i
  double mu = 0.5;
  double mu_torsion = 0.0;
};

class MultiObjectGrasp {
 public:
  /// \throws std::invalid_argument on no object, no contact at all, an object index
  ///         out of range, object_i >= object_l, a non-finite or degenerate entry,
  ///         mass <= 0, an inertia that is not symmetric positive definite, mu <= 0.
  MultiObjectGrasp(GraspSpace space, std::vector<GraspObject> objects,
                   std::vector<FingerObjectContact> finger_contacts,
                   std::vector<ObjectObjectContact> object_contacts);

  GraspSpace space() const { return space_; }
  int num_objects() const { return static_cast<int>(objects_.size()); }        ///< m
  int num_fingers() const { return static_cast<int>(finger_contacts_.size()); }  ///< n
  int num_object_contacts() const { return static_cast<int>(object_contacts_.size()); }  ///< r
  int rows_per_contact() const { return space_ == GraspSpace::kSpatial ? 4 : 2; }  ///< c
  int coordinates_per_object() const { return space_ == GraspSpace::kSpatial ? 6 : 3; }  ///< d

  const std::vector<GraspObject>& objects() const { return objects_; }
  const std::vector<FingerObjectContact>& finger_contacts() const { return finger_contacts_; }
  const std::vector<ObjectObjectContact>& object_contacts() const { return object_contacts_; }

  Eigen::MatrixXd D_L() const;   ///< (cn + cr) x cn, eq. 3
  Eigen::MatrixXd D_LB() const;  ///< cn x dm
  Eigen::MatrixXd D_O() const;   ///< cr x dm
  Eigen::MatrixXd D_B() const;   ///< (cn + cr) x dm = [D_LB; D_O]
  /// Block-diagonal object inertia M_B (dm x dm): diag(m I, I_c) per object (at rest,
  /// so h_B = 0).
  Eigen::MatrixXd mass_matrix() const;

  /// Rows of one contact of object \p object at \p point with normal \p n (c x d).
  Eigen::MatrixXd contact_rows(int object, const Eigen::Vector3d& point,
                               const Eigen::Vector3d& n) const;

 private:
  GraspSpace space_;
  std::vector<GraspObject> objects_;
  std::vector<FingerObjectContact> finger_contacts_;
  std::vector<ObjectObjectContact> object_contacts_;
};

}  // namespace dexhand
