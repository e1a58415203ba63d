// Helpers of the model-file tests: the examples' paths, a small model to edit line by line,
// and the check that a text is refused with a message.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "model/model.h"
#include "model/registry.h"
#include "models/file_model.h"

namespace frdp {

inline std::string Example(const std::string& name) {
  return std::string(FRDP_SOURCE_DIR) + "/models/examples/" + name;
}

inline std::unique_ptr<Model> MakeFromFile(const std::string& path) {
  const auto file = models::ReadModelFile(path);
  return file->entry().make(file->entry().defaults());
}

// A model file by its path (ending in .toml) or a built-in model by its name, with its
// defaults and then the assignments `sets` ("name=value").
inline std::unique_ptr<Model> MakeModelOrFile(const std::string& model,
                                              const std::vector<std::string>& sets = {}) {
  const bool file = model.ends_with(".toml");
  const ModelEntry entry = file ? models::ReadModelFile(model)->entry() : FindModel(model);
  ParamSet p = entry.defaults();
  for (const auto& a : sets) p.SetAssignment(a);
  return file ? entry.make(p) : MakeModel(model, p);
}

// A small model; the bad-input tests edit one line of it.
/// A point drifting right at 5 m/s (0.1 m per step of 0.02 s, one action) on [lo, hi] towards
/// the goal [goal_lo, goal_hi]: a model file whose answer is a closed form.
inline std::string DriftText(double lo, double hi, double goal_lo, double goal_hi) {
  std::ostringstream s;
  s << std::setprecision(17) << "name = \"drift\"\ndt = 0.02\ngamma = 0.99\n[[state]]\nname = "
    << "\"x\"\nlo = " << lo << "\nhi = " << hi << "\n[[action]]\nname = \"u\"\nvalues = [0]\n"
    << "[dynamics]\nx = \"5\"\n[[goal]]\ninside_box = { x = [" << goal_lo << ", " << goal_hi
    << "] }\n";
  return s.str();
}

inline const std::string kToy = R"(name = "toy"
dt = 0.1
gamma = 0.9
[params]
k = { value = 2.0, unit = "1/s^2" }
[[state]]
name = "p"
unit = "m"
lo = -1.0
hi = 1.0
[[state]]
name = "q"
unit = "m/s"
lo = -1.0
hi = 1.0
[[action]]
name = "u"
values = [-1, 1]
[dynamics]
p = "q"
q = "k*u"
[[constraint]]
h = "abs(p) - 0.9"
[[goal]]
inside_box = { p = [-0.1, 0.1] }
)";

// kToy with the line starting with `line` replaced by `by` ("" deletes it).
inline std::string Edit(const std::string& line, const std::string& by) {
  std::string s = "\n" + kToy;
  const size_t at = s.find("\n" + line);
  EXPECT_NE(at, std::string::npos) << line;
  const size_t end = s.find('\n', at + 1);
  s.replace(at + 1, end - at, by.empty() ? "" : by + "\n");
  return s.substr(1);
}

// The 1-based line of kToy that starts with `line`.
inline int LineOf(const std::string& text, const std::string& line) {
  const std::string s = "\n" + text;
  const size_t at = s.find("\n" + line);
  EXPECT_NE(at, std::string::npos) << line;
  return static_cast<int>(std::count(s.begin(), s.begin() + at + 1, '\n'));
}

// Parsing and making `text` throws a UserError whose message has every one of `needles`.
inline void ExpectRefused(const std::string& text, const std::vector<std::string>& needles) {
  try {
    const auto file = models::ParseModelFile(text, "toy.toml");
    const auto model = file->entry().make(file->entry().defaults());
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const UserError& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

}  // namespace frdp
