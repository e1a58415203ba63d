// The registry of known models: users pick them by name. Adding a model is one file in
// models/ and one line in models/registry.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"

namespace frdp {

struct ModelEntry {
  std::string name;
  std::string summary;
  std::function<ParamSet()> defaults;
  std::function<std::unique_ptr<Model>(const ParamSet&)> make;
};

/// Every registered model, in listing order.
const std::vector<ModelEntry>& Models();
/// The entry named `name`; throws UserError listing the known names otherwise.
const ModelEntry& FindModel(const std::string& name);
/// Default parameters of `name` with `assignments` ("k=v") applied, then the model.
std::unique_ptr<Model> MakeModel(const std::string& name, const ParamSet& params);

}  // namespace frdp
