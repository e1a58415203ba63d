// Where frdp finds the data files it ships: the named grids (grids/*.toml), the FrozenLake
// maps (models/frozen_lake/*.txt) and the Safety-Gymnasium task models (models/safety/).
// Compiled in as the source tree's directories; an installed copy of the data (the Python
// package's frdp/data/, put there by setup.py) replaces them at import, so an installed
// wheel does not depend on the tree it was built from.
//
//   SetDataDir("/usr/lib/python3/dist-packages/frdp/data");  // its grids/ and models/
//   GridDataDir();    // ".../frdp/data/grids"
#pragma once

#include <string>

namespace frdp {

/// The directory of the named grids (searched after $FRDP_GRID_PATH, model/grid_spec.h).
std::string GridDataDir();
/// The directory holding frozen_lake/ and safety/.
std::string ModelsDataDir();
/// Uses `root`/grids and `root`/models from now on (not thread-safe: call before any run).
void SetDataDir(const std::string& root);

}  // namespace frdp
