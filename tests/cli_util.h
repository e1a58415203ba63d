// Running the frdp binary from a test: exit code and the combined stdout + stderr.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace frdp::test_util {

struct CliResult {
  int code;
  std::string output;  // stdout and stderr
};

/// Runs `FRDP_BINARY args` through the shell (so args may hold redirections and quotes).
inline CliResult Frdp(const std::string& args) {
  const std::string cmd = std::string(FRDP_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace frdp::test_util
