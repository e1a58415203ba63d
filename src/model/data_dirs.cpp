#include "model/data_dirs.h"

#ifndef FRDP_GRID_DIR
#define FRDP_GRID_DIR "grids"
#endif
#ifndef FRDP_MODELS_DIR
#define FRDP_MODELS_DIR "models"
#endif

namespace frdp {
namespace {
std::string& Root() {
  static std::string root;  // "" = the compiled-in source tree
  return root;
}
}  // namespace

std::string GridDataDir() { return Root().empty() ? FRDP_GRID_DIR : Root() + "/grids"; }
std::string ModelsDataDir() { return Root().empty() ? FRDP_MODELS_DIR : Root() + "/models"; }
void SetDataDir(const std::string& root) { Root() = root; }

}  // namespace frdp
