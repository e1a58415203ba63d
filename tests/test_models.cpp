// The model contract, one suite instantiated for every registered continuous model
// (like OMPL's StateSpace::sanityChecks): finite f, h, r over the default box; drift-free
// axes really do not enter f; the flow commutes with translations along them; the default
// grid matches the state. Model files (models/examples/*.toml) are held to the same contract.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>

#include "common/error.h"
#include "dynamics/integrator.h"
#include "model/data_dirs.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"

namespace frdp {
namespace {

class ContinuousModelContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam().ends_with(".toml")) {
      file_ = models::ReadModelFile(std::string(FRDP_SOURCE_DIR) + "/" + GetParam());
      model_ = file_->entry().make(file_->entry().defaults());
    } else {
      model_ = MakeModel(GetParam(), FindModel(GetParam()).defaults());
    }
    m_ = dynamic_cast<const ContinuousModel*>(model_.get());
    ASSERT_NE(m_, nullptr);
  }
  std::vector<double> RandomState(std::mt19937& rng) const {
    std::vector<double> x;
    for (const StateAxis& a : m_->state())
      x.push_back(std::uniform_real_distribution<double>(a.lo, a.hi)(rng));
    return x;
  }
  std::shared_ptr<const models::ModelFile> file_;
  std::unique_ptr<Model> model_;
  const ContinuousModel* m_ = nullptr;
};

TEST_P(ContinuousModelContract, FunctionsAreFiniteOverTheBox) {
  std::mt19937 rng(11);
  const int n = m_->state_dim();
  std::vector<double> xdot(n), h(m_->num_constraints());
  const auto ws = m_->NewWorkspace();
  for (int trial = 0; trial < 500; ++trial) {
    const auto x = RandomState(rng);
    for (const auto& u : m_->actions()) {
      ASSERT_EQ(u.size(), m_->action_names().size());
      m_->Rhs(x.data(), u.data(), xdot.data(), ws.get());
      for (double v : xdot) ASSERT_TRUE(std::isfinite(v));
      ASSERT_TRUE(std::isfinite(m_->Reward(x.data(), u.data(), ws.get())));
    }
    m_->Constraints(x.data(), h.data(), ws.get());
    for (double v : h) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST_P(ContinuousModelContract, DriftFreeAxesDoNotEnterTheRightHandSide) {
  std::mt19937 rng(12);
  const int n = m_->state_dim();
  std::vector<double> f0(n), f1(n);
  const auto ws = m_->NewWorkspace();
  for (int d : m_->drift_free_axes()) {
    for (int trial = 0; trial < 200; ++trial) {
      auto x = RandomState(rng);
      const auto& u = m_->actions()[trial % m_->num_actions()];
      m_->Rhs(x.data(), u.data(), f0.data(), ws.get());
      x[d] += std::uniform_real_distribution<double>(-3, 3)(rng);
      m_->Rhs(x.data(), u.data(), f1.data(), ws.get());
      for (int k = 0; k < n; ++k) ASSERT_EQ(f0[k], f1[k]) << "axis " << d << " enters f_" << k;
    }
  }
}

TEST_P(ContinuousModelContract, FlowCommutesWithTranslationsAlongDriftFreeAxes) {
  std::mt19937 rng(13);
  const int n = m_->state_dim();
  const IntegratorOptions opt{1e-10, 1e-12};
  FlowIntegrator flow(*m_, opt);
  std::vector<double> y0(n), y1(n);
  for (int d : m_->drift_free_axes()) {
    for (int trial = 0; trial < 20; ++trial) {
      auto x = RandomState(rng);
      const auto& u = m_->actions()[trial % m_->num_actions()];
      flow.Step(x.data(), u.data(), m_->dt(), y0.data());
      const double t = std::uniform_real_distribution<double>(-1, 1)(rng);
      x[d] += t;
      flow.Step(x.data(), u.data(), m_->dt(), y1.data());
      y1[d] -= t;
      // Both solves carry a local error ~ rtol |y| + atol per step; allow a few hundred.
      for (int k = 0; k < n; ++k) EXPECT_NEAR(y0[k], y1[k], 1e-7 * (1 + std::abs(y0[k])));
    }
  }
}

TEST_P(ContinuousModelContract, DefaultGridMatchesTheState) {
  // A model file's inline [grid] is its default.
  const Grid g = file_ && file_->grid() ? GridFromToml(*file_->grid(), *m_, "inline", GetParam())
                                        : LoadGrid(m_->default_grid(), *m_);
  const auto s = m_->state();
  ASSERT_EQ(g.dim(), static_cast<int>(s.size()));
  for (int d = 0; d < g.dim(); ++d) {
    EXPECT_EQ(g.axis(d).name, s[d].name);
    EXPECT_EQ(g.axis(d).periodic, s[d].periodic);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ContinuousModelContract,
                         ::testing::Values("acc", "quad-hover", "quad-track"));
INSTANTIATE_TEST_SUITE_P(ModelFiles, ContinuousModelContract,
                         ::testing::Values("models/examples/acc.toml",
                                           "models/examples/unicycle.toml"));

// Every grid shipped in grids/ states its size in its description ("9 x 7 x 5 = 315 nodes",
// "21^6 = 85,766,121 nodes", "201 x 101 nodes"), which `frdp grids` prints and the README
// quotes: the factors and the total must be the grid's own, and a grid of a built-in model
// must load for it.
TEST(NamedGrids, EveryShippedGridsDescriptionStatesItsOwnNodeCountAndItLoads) {
  const std::regex size(R"((\d+(?:\^\d+|(?: ?x ?\d+)+))(?: = ([\d,]+))? nodes)");
  int checked = 0;
  for (const GridSpecInfo& g : ListGridSpecs()) {
    if (g.path.rfind(GridDataDir(), 0) != 0) continue;  // only the shipped ones
    ++checked;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(g.description, m, size)) << g.name << ": " << g.description;
    std::int64_t product = 1;
    const std::string dims = m[1];
    if (const auto caret = dims.find('^'); caret != std::string::npos) {
      for (int k = std::stoi(dims.substr(caret + 1)); k > 0; --k)
        product *= std::stoll(dims.substr(0, caret));
    } else {
      const std::regex factor(R"(\d+)");
      for (auto it = std::sregex_iterator(dims.begin(), dims.end(), factor);
           it != std::sregex_iterator(); ++it)
        product *= std::stoll(it->str());
    }
    EXPECT_EQ(product, g.nodes) << g.name << ": " << g.description;
    if (m[2].matched) {
      std::string total = m[2];
      std::erase(total, ',');
      EXPECT_EQ(std::stoll(total), g.nodes) << g.name << ": " << g.description;
    }
    bool built_in = false;
    for (const ModelEntry& e : Models()) built_in = built_in || e.name == g.model;
    if (!built_in) continue;  // model files (point-goal, unicycle): their own suites load them
    const auto model = MakeModel(g.model, FindModel(g.model).defaults());
    EXPECT_EQ(LoadGrid(g.name, *model).size(), g.nodes) << g.name;
  }
  EXPECT_GE(checked, 20);
}

TEST(Params, UnknownParameterIsNamedWithTheKnownOnes) {
  ParamSet p = FindModel("acc").defaults();
  try {
    p.SetAssignment("gama=0.9");
    FAIL();
  } catch (const UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown parameter 'gama'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("gamma"), std::string::npos) << msg;
  }
}

TEST(Params, IllTypedValueNamesTheExpectedType) {
  ParamSet p = FindModel("acc").defaults();
  try {
    p.SetAssignment("num_actions=2.5");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("'num_actions' expects a integer, got '2.5'"),
              std::string::npos)
        << e.what();
  }
  p.SetAssignment("dt=0.05");
  EXPECT_DOUBLE_EQ(p.Double("dt"), 0.05);
}

TEST(Models, QuadrotorHoverThrustBalancesGravity) {
  const auto m = MakeModel("quad-hover", FindModel("quad-hover").defaults());
  const auto& q = dynamic_cast<const ContinuousModel&>(*m);
  const double t0 = 0.027 * 9.8 / 2;
  const double x[6] = {0, 0, 0, 0, 0, 0};
  const double u[2] = {t0, t0};
  double xdot[6];
  q.Rhs(x, u, xdot, q.NewWorkspace().get());
  EXPECT_NEAR(xdot[3], 0.0, 1e-12);  // z'' = 2 T0 / m - g0 = 0
  EXPECT_NEAR(xdot[5], 0.0, 1e-12);
  EXPECT_EQ(q.num_actions(), 15);
}

// Paper eq. 23 written out by hand: r = -‖p - p_ref‖² - 0.1 θ̇² - θ² - 0.1 Σ_j (T_j - T0)²,
// no velocity term; r = 1 in the goal. Both tasks share it (track: p_ref on the circle).
TEST(Models, QuadrotorDefaultRewardIsThePapersEquation23) {
  const double t0 = 0.027 * 9.8 / 2;
  for (const std::string name : {"quad-hover", "quad-track"}) {
    const auto m = MakeModel(name, FindModel(name).defaults());
    const auto& q = dynamic_cast<const ContinuousModel&>(*m);
    const auto ws = q.NewWorkspace();
    const double phase = 0.7, xr = name == "quad-hover" ? 0 : 0.5 * std::cos(phase),
                 zr = name == "quad-hover" ? 0 : 0.5 * std::sin(phase);
    const double x[7] = {xr + 0.2, zr - 0.1, 0.9, -0.8, 0.15, -1.2, phase};
    const double u[2] = {0.1, 0.2};
    const double expected = -(0.2 * 0.2 + 0.1 * 0.1) - 0.1 * 1.2 * 1.2 - 0.15 * 0.15 -
                            0.1 * (0.1 - t0) * (0.1 - t0) - 0.1 * (0.2 - t0) * (0.2 - t0);
    EXPECT_NEAR(q.Reward(x, u, ws.get()), expected, 1e-14) << name;
    const double goal[7] = {xr + 0.01, zr, 0.9, -0.8, 0.15, -1.2, phase};
    EXPECT_EQ(q.Reward(goal, u, ws.get()), 1.0) << name;
  }
}

TEST(Models, AccActionsAreEvenlySpacedOnTheBound) {
  const auto m = MakeModel("acc", FindModel("acc").defaults());
  ASSERT_EQ(m->num_actions(), 21);
  EXPECT_EQ(m->actions().front()[0], -1.0);
  EXPECT_EQ(m->actions().back()[0], 1.0);
  EXPECT_EQ(m->actions()[10][0], 0.0);
}

}  // namespace
}  // namespace frdp
