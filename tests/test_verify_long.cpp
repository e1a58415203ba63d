// frdp verify on acc-fine (LABELS long, ~1 min): the acceptance numbers.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

int RunFrdp(const std::string& args) {
  const std::string cmd = std::string(FRDP_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json FindCheck(const nlohmann::json& v, const std::string& name) {
  for (const auto& c : v.at("checks"))
    if (c.at("name") == name) return c;
  return nullptr;
}

}  // namespace

TEST(VerifyAccFine, CertifiesAtLeast99PercentOfNodesAndSimulatedClaimsReachTheGoal) {
  const fs::path dir =
      fs::temp_directory_path() / ("frdp-test-verify-fine-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(RunFrdp("solve acc --grid acc-fine -q --out " + dir.string()), 0);
  const int rc = RunFrdp("verify " + dir.string() + " -q");
  std::ifstream in(dir / "verify.json");
  const auto v = nlohmann::json::parse(in);
  const auto cert = FindCheck(v, "certified_fraction");
  ASSERT_FALSE(cert.is_null());
  EXPECT_GE(cert["details"]["fraction_certified"].get<double>(), 0.99);
  const auto sim = FindCheck(v, "simulation_fr");
  ASSERT_FALSE(sim.is_null());
  EXPECT_GE(sim["details"]["fraction_reached"].get<double>(), 0.99);
  EXPECT_EQ(rc, 0) << v.at("failed_checks").dump();
  fs::remove_all(dir);
}
