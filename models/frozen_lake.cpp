// FrozenLake (paper 6.3) with Gym's rules: actions 0 Left, 1 Down, 2 Right, 3 Up; a move
// into a wall stays in place; with `slippery` the agent moves in direction (a-1) mod 4, a
// or (a+1) mod 4, each with probability 1/3. Holes H violate the constraint, G is the goal;
// reward +1 on entering G. State index = row * cols + col (row 0 is the top row).
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "model/data_dirs.h"
#include "models/models.h"

namespace frdp::models {
namespace {

std::vector<std::string> LoadMap(const std::string& spec) {
  std::string path = spec;
  if (spec.find('/') == std::string::npos && spec.find(".txt") == std::string::npos) {
    path = ModelsDataDir() + "/frozen_lake/" + spec + ".txt";
  }
  std::ifstream in(path);
  FRDP_THROW_UNLESS(in.good(), Str("frozen-lake: cannot read map '", spec, "' (", path,
                                   "); built-in maps: frpi-11x11, gym-4x4, gym-8x8"));
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    rows.push_back(line);
  }
  FRDP_THROW_UNLESS(!rows.empty(), Str("frozen-lake: map ", path, " is empty"));
  int goals = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    FRDP_THROW_UNLESS(rows[r].size() == rows[0].size(),
                      Str("frozen-lake: map ", path, " row ", r, " has ", rows[r].size(),
                          " cells, expected ", rows[0].size()));
    for (char ch : rows[r]) {
      FRDP_THROW_UNLESS(ch == 'S' || ch == 'F' || ch == 'H' || ch == 'G',
                        Str("frozen-lake: map ", path, " row ", r, " has '", ch,
                            "', expected one of S F H G"));
      goals += ch == 'G';
    }
  }
  FRDP_THROW_UNLESS(goals >= 1, Str("frozen-lake: map ", path, " has no goal G"));
  FRDP_THROW_UNLESS(rows.size() >= 2 && rows[0].size() >= 2,
                    Str("frozen-lake: map ", path, " must be at least 2x2"));
  return rows;
}

class FrozenLake final : public TabularModel {
 public:
  explicit FrozenLake(const ParamSet& p)
      : TabularModel("frozen-lake", p), map_(LoadMap(p.String("map"))) {
    FRDP_THROW_UNLESS(gamma() > 0 && gamma() < 1,
                      Str("frozen-lake: gamma must be in (0, 1), got ", gamma()));
    slippery_ = p.Bool("slippery");
    rows_ = static_cast<int>(map_.size());
    cols_ = static_cast<int>(map_[0].size());
    actions_ = {{0}, {1}, {2}, {3}};
  }
  std::string description() const override {
    return Str("FrozenLake ", rows_, "x", cols_, slippery_ ? " slippery" : " not slippery");
  }
  std::vector<StateAxis> state() const override {
    return {{"row", "cell", 0, double(rows_ - 1)}, {"col", "cell", 0, double(cols_ - 1)}};
  }
  std::vector<std::string> action_names() const override { return {"move"}; }
  std::string default_grid() const override { return ""; }
  Grid grid() const override {
    return Grid({{"row", "cell", 0, double(rows_ - 1), rows_, false},
                 {"col", "cell", 0, double(cols_ - 1), cols_, false}},
                Interpolation::kMultilinear, "map-" + std::to_string(rows_) + "x" +
                                                 std::to_string(cols_));
  }
  std::int64_t num_states() const override { return std::int64_t(rows_) * cols_; }
  std::vector<std::string> map_rows() const override { return map_; }

  std::vector<Outcome> Transitions(std::int64_t s, int a) const override {
    std::vector<Outcome> out;
    if (slippery_) {
      for (int d : {(a + 3) % 4, a, (a + 1) % 4}) out.push_back(Move(s, d, 1.0 / 3.0));
    } else {
      out.push_back(Move(s, a, 1.0));
    }
    return out;
  }
  bool InGoal(std::int64_t s) const override { return Cell(s) == 'G'; }
  bool Violates(std::int64_t s) const override { return Cell(s) == 'H'; }
  std::vector<std::int64_t> initial_states() const override {
    std::vector<std::int64_t> s;
    for (std::int64_t i = 0; i < num_states(); ++i)
      if (Cell(i) == 'S') s.push_back(i);
    return s;
  }

 private:
  char Cell(std::int64_t s) const { return map_[s / cols_][s % cols_]; }
  Outcome Move(std::int64_t s, int dir, double p) const {
    int r = static_cast<int>(s / cols_), c = static_cast<int>(s % cols_);
    if (dir == 0) c = std::max(c - 1, 0);
    if (dir == 1) r = std::min(r + 1, rows_ - 1);
    if (dir == 2) c = std::min(c + 1, cols_ - 1);
    if (dir == 3) r = std::max(r - 1, 0);
    const std::int64_t next = std::int64_t(r) * cols_ + c;
    return {next, p, map_[r][c] == 'G' ? 1.0 : 0.0};
  }

  std::vector<std::string> map_;
  bool slippery_;
  int rows_, cols_;
};

}  // namespace

ParamSet FrozenLakeDefaults() {
  ParamSet p;
  p.Add("gamma", 0.99, "", "discount factor");
  p.Add("map", "frpi-11x11", "",
        "built-in map (frpi-11x11, gym-4x4, gym-8x8) or a path to a map file");
  p.Add("slippery", true, "", "Gym's is_slippery: move a-1, a, a+1 with probability 1/3 each");
  return p;
}

std::unique_ptr<Model> MakeFrozenLake(const ParamSet& p) {
  return std::make_unique<FrozenLake>(p);
}

}  // namespace frdp::models
