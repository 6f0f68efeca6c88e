#include "dexhand/envelop/polyhedral_friction_cone.hpp"

#include <stdexcept>
#include <string>

namespace dexhand {

Eigen::MatrixXd polyhedral_cone_span(const Contact& contact, int sides, PyramidKind kind) {
  if (contact.model() != ContactModel::kHardFinger) {
    throw std::invalid_argument(std::string("polyhedral_cone_span: contact model is ") +
                                to_string(contact.model()) +
                                "; seed 001's cones are for point contacts with friction (hard)");
  }
  if (!(contact.mu() > 0.0)) {
    throw std::invalid_argument("polyhedral_cone_span: friction coefficient mu must be > 0");
  }
  if (sides < 3) {
    throw std::invalid_argument("polyhedral_cone_span: L = " + std::to_string(sides) +
                                " faces; need L >= 3");
  }
  // Edges in contact components [f_n, f_t, f_o] with f_n = 1, then to the palm frame.
  Eigen::MatrixXd V = contact.frame() * pyramid_generators(contact, sides, kind);
  V.colwise().normalize();
  return V;
}

Eigen::MatrixXd polyhedral_cone_span(const std::vector<Contact>& contacts, int sides,
                                     PyramidKind kind) {
  if (contacts.empty()) {
    throw std::invalid_argument("polyhedral_cone_span: empty contact list");
  }
  const long m = static_cast<long>(contacts.size());
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(3 * m, sides * m);
  for (long j = 0; j < m; ++j) {
    V.block(3 * j, sides * j, 3, sides) =
        polyhedral_cone_span(contacts[static_cast<size_t>(j)], sides, kind);
  }
  return V;
}

}  // namespace dexhand
