// frdp models / frdp grids: what exists, with parameters and sizes.
#include <cstdio>

#include "cli/commands.h"
#include "common/error.h"
#include "model/grid_spec.h"
#include "model/model.h"
#include "model/registry.h"

namespace frdp::cli {
namespace {

// The action set in the order policy.npy indexes it, wrapped to ~90 columns.
void PrintActions(const Model& m) {
  const std::vector<std::string> names = m.action_names();
  std::string head = names.size() == 1 ? names[0] : "(" + names[0];
  for (size_t k = 1; k < names.size(); ++k)
    head += ", " + names[k] + (k + 1 == names.size() ? ")" : "");
  std::string line = Str("    actions, in policy.npy's index order: ", head, " =");
  for (int a = 0; a < m.num_actions(); ++a) {
    const std::vector<double>& u = m.actions()[a];
    std::string item = u.size() == 1 ? Short(u[0], 4) : "(" + Short(u[0], 4);
    for (size_t k = 1; k < u.size(); ++k)
      item += ", " + Short(u[k], 4) + (k + 1 == u.size() ? ")" : "");
    item = Str(" ", a, ": ", item, a + 1 < m.num_actions() ? "," : "");
    if (line.size() + item.size() > 90) {
      std::printf("%s\n", line.c_str());
      line = "     ";
    }
    line += item;
  }
  std::printf("%s\n", line.c_str());
}

}  // namespace

void AddListCommands(CLI::App& app, int* exit_code) {
  auto* models = app.add_subcommand("models", "list the known models with their parameters");
  models->callback([exit_code]() {
    for (const ModelEntry& e : Models()) {
      std::printf("%s — %s\n", e.name.c_str(), e.summary.c_str());
      const ParamSet defaults = e.defaults();
      for (const Param& p : defaults.all()) {
        const std::string unit = p.unit.empty() ? "" : " [" + p.unit + "]";
        std::printf("    %-12s = %-22s %s%s\n", p.name.c_str(), ParamSet::Format(p.value).c_str(),
                    p.doc.c_str(), unit.c_str());
      }
      PrintActions(*e.make(defaults));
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
