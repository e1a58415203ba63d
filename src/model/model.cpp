#include "model/model.h"

#include <array>

#include "common/error.h"

namespace frdp {

bool ContinuousModel::Violates(const double* x, ModelWorkspace* ws) const {
  std::array<double, 32> h;
  FRDP_ASSERT(num_constraints() <= static_cast<int>(h.size()));
  Constraints(x, h.data(), ws);
  for (int i = 0; i < num_constraints(); ++i)
    if (!(h[i] <= 0)) return true;  // NaN counts as a violation
  return false;
}

void ContinuousModel::Rewards(const double* x, double* r, ModelWorkspace* ws) const {
  for (int a = 0; a < num_actions(); ++a) r[a] = Reward(x, actions_[a].data(), ws);
}

std::vector<std::string> ContinuousModel::constraint_names() const {
  std::vector<std::string> names;
  for (int i = 0; i < num_constraints(); ++i) names.push_back(Str("h", i + 1, " <= 0"));
  return names;
}

}  // namespace frdp
