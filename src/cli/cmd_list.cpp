// frdp models / frdp grids: what exists, with parameters and sizes.
#include <cstdio>

#include "cli/commands.h"
#include "model/grid_spec.h"
#include "model/registry.h"

namespace frdp::cli {

void AddListCommands(CLI::App& app, int* exit_code) {
  auto* models = app.add_subcommand("models", "list the known models with their parameters");
  models->callback([exit_code]() {
    for (const ModelEntry& e : Models()) {
      std::printf("%s — %s\n", e.name.c_str(), e.summary.c_str());
      const ParamSet defaults = e.defaults();
      for (const Param& p : defaults.all()) {
        const std::string unit = p.unit.empty() ? "" : " [" + p.unit + "]";
        std::printf("    %-12s = %-22s %s%s\n", p.name.c_str(),
                    ParamSet::Format(p.value).c_str(), p.doc.c_str(), unit.c_str());
      }
      std::printf("\n");
    }
    *exit_code = 0;
  });
  auto* grids = app.add_subcommand("grids", "list the named grids");
  grids->callback([exit_code]() {
    for (const GridSpecInfo& g : ListGridSpecs())
      std::printf("%-20s model %-12s %12lld nodes  %s\n", g.name.c_str(), g.model.c_str(),
                  static_cast<long long>(g.nodes), g.description.c_str());
    std::printf("(tabular models such as frozen-lake need no grid)\n");
    *exit_code = 0;
  });
}

}  // namespace frdp::cli
