#include "model/model.h"

#include <array>

#include "common/error.h"

namespace frdp {

bool ContinuousModel::Violates(const double* x) const {
  std::array<double, 32> h;
  FRDP_ASSERT(num_constraints() <= static_cast<int>(h.size()));
  Constraints(x, h.data());
  for (int i = 0; i < num_constraints(); ++i)
    if (!(h[i] <= 0)) return true;  // NaN counts as a violation
  return false;
}

}  // namespace frdp
