// Running the frdp binary from a test: exit code and the combined stdout + stderr.
#pragma once

#include <unistd.h>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace frdp::test_util {

struct CliResult {
  int code;
  std::string output;  // stdout and stderr
};

/// Runs `command` through the shell, stderr joined to stdout.
inline CliResult Shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// Runs `FRDP_BINARY args` through the shell (so args may hold redirections and quotes).
inline CliResult Frdp(const std::string& args) {
  return Shell(std::string(FRDP_BINARY) + " " + args);
}

/// A test with its own empty scratch directory (removed afterwards) for frdp's outputs.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("frdp-cli-" + std::to_string(::getpid()) + "-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  // Exit 2, the message contains `needle`, and nothing was written under dir_.
  void ExpectRefused(const std::string& args, const std::string& needle) {
    const CliResult r = Frdp(args + " --out " + Out("run") + " -q");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir_)) << "output left behind for: " << args;
  }
  std::filesystem::path dir_;
};

}  // namespace frdp::test_util
