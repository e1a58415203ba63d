// Fuzz target: model files (models/file_model.h) as `frdp solve MODEL.toml` reads them,
// then the model built from their default parameters.
#include <cstdint>
#include <string>

#include "common/error.h"
#include "models/file_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto file = frdp::models::ParseModelFile(text, "fuzz.toml");
    const frdp::ModelEntry entry = file->entry();
    const auto model = entry.make(entry.defaults());
    if (!model || model->num_actions() < 1) __builtin_trap();
  } catch (const frdp::UserError&) {
  }
  return 0;
}
