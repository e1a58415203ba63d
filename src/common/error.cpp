#include "common/error.h"

namespace frdp::internal {

void ThrowInternal(const char* cond, const char* file, int line) {
  throw InternalError(Str("internal error: ", cond, " failed at ", file, ":", line,
                          " (this is a bug in frdp)"));
}

}  // namespace frdp::internal
