// The registry of built-in models: users pick them by name. Adding a model is one file in
// models/ and one line in models/registry.cpp. A model file (models/file_model.h) gives an
// entry of the same shape (ModelFile::entry) without being registered here.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"

namespace frdp {

struct ModelEntry {
  std::string name;
  std::string summary;                                          // one line, for listings
  std::function<ParamSet()> defaults;                           // every parameter
  std::function<std::unique_ptr<Model>(const ParamSet&)> make;  // validates the values
};

/// Every registered model, in listing order.
const std::vector<ModelEntry>& Models();
/// The entry named `name`; throws UserError listing the known names otherwise.
const ModelEntry& FindModel(const std::string& name);
/// The model `name` made with `params` (typically FindModel(name).defaults() with the
/// user's --set assignments applied); throws UserError for an unknown name or a bad value.
std::unique_ptr<Model> MakeModel(const std::string& name, const ParamSet& params);

}  // namespace frdp
