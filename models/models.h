// Factories of the built-in models, one .cpp each; registered in registry.cpp.
#pragma once

#include <memory>

#include "model/model.h"

namespace frdp::models {

ParamSet AccDefaults();
std::unique_ptr<Model> MakeAcc(const ParamSet&);

ParamSet QuadHoverDefaults();
ParamSet QuadTrackDefaults();
std::unique_ptr<Model> MakeQuadHover(const ParamSet&);
std::unique_ptr<Model> MakeQuadTrack(const ParamSet&);

ParamSet FrozenLakeDefaults();
std::unique_ptr<Model> MakeFrozenLake(const ParamSet&);

}  // namespace frdp::models
