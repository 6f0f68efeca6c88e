#include "dexhand/slip/permissible_twists.hpp"

#include <stdexcept>

namespace dexhand::slip {

std::string constraint_state_string(const ConstraintState& state) {
  std::string s = "[";
  for (size_t i = 0; i < state.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(static_cast<int>(state[i]));
  }
  return s + "]";
}

std::vector<ConstraintState> all_constraint_states(int num_contacts,
                                                   const std::vector<ContactType>& types) {
  if (num_contacts < 0) {
    throw std::invalid_argument("all_constraint_states: num_contacts " +
                                std::to_string(num_contacts) + " < 0");
  }
  double count = 1.0;
  for (int i = 0; i < num_contacts; ++i) count *= static_cast<double>(types.size());
  if (count > 1048576.0) {
    throw std::invalid_argument("all_constraint_states: " + std::to_string(count) +
                                " states is more than 2^20");
  }
  std::vector<ConstraintState> out;
  ConstraintState s(static_cast<size_t>(num_contacts));
  std::vector<size_t> idx(static_cast<size_t>(num_contacts), 0);
  if (types.empty() && num_contacts > 0) return out;
  for (;;) {
    for (size_t i = 0; i < idx.size(); ++i) s[i] = types[idx[i]];
    out.push_back(s);
    // Odometer, last contact fastest.
    int k = num_contacts - 1;
    while (k >= 0 && ++idx[static_cast<size_t>(k)] == types.size()) {
      idx[static_cast<size_t>(k--)] = 0;
    }
    if (k < 0) break;
  }
  return out;
}

ConeRows contact_wrench_rows(const SpatialTransform& frame, ContactType type) {
  const std::vector<Wrench> basis = basis_wrenches(type);
  ConeRows rows(static_cast<Eigen::Index>(basis.size()), 6);
  for (size_t j = 0; j < basis.size(); ++j) {
    rows.row(static_cast<Eigen::Index>(j)) = frame.apply_to_wrench(basis[j]).transpose();
  }
  return rows;
}

TwistCone permissible_twists(const SpatialTransform& frame, ContactType type) {
  return TwistCone(contact_wrench_rows(frame, type));
}

TwistCone permissible_twists(const std::vector<SpatialTransform>& frames,
                             const ConstraintState& state) {
  if (frames.size() != state.size()) {
    throw std::invalid_argument("permissible_twists: " + std::to_string(frames.size()) +
                                " contact frames but a constraint state of " +
                                std::to_string(state.size()) + " contacts");
  }
  Eigen::Index n = 0;
  std::vector<ConeRows> parts;
  for (size_t i = 0; i < frames.size(); ++i) {
    parts.push_back(contact_wrench_rows(frames[i], state[i]));
    n += parts.back().rows();
  }
  ConeRows rows(n, 6);
  Eigen::Index r = 0;
  for (const auto& p : parts) {
    rows.middleRows(r, p.rows()) = p;
    r += p.rows();
  }
  return TwistCone(rows);
}

}  // namespace dexhand::slip
