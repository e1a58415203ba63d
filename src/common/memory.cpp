#include "common/memory.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace frdp {

std::uint64_t AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t value = 0;
  std::string unit;
  while (in >> key >> value >> unit) {
    if (key == "MemAvailable:") return value * 1024;
  }
  return 0;
}

double ProcessStatusBytes(const std::string& field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(field + ":", 0) != 0) continue;
    std::istringstream in(line.substr(field.size() + 1));
    double kb = -1;
    in >> kb;
    return kb < 0 ? -1 : kb * 1024;
  }
  return -1;
}

std::string FormatBytes(double bytes) {
  char buf[64];
  if (bytes >= 1e9) {
    std::snprintf(buf, sizeof buf, "%.2f GB", bytes / 1e9);
  } else if (bytes >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.1f MB", bytes / 1e6);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f kB", bytes / 1e3);
  }
  return buf;
}

void RequireMemory(const std::string& what, double estimate, std::uint64_t limit) {
  const std::uint64_t avail = limit ? limit : AvailableMemoryBytes();
  if (avail == 0) return;  // unknown: cannot judge
  FRDP_THROW_UNLESS(estimate <= static_cast<double>(avail),
                    Str(what, " needs an estimated ", FormatBytes(estimate), " but only ",
                        FormatBytes(static_cast<double>(avail)),
                        " is available (--max-memory or MemAvailable); use a coarser grid, "
                        "fewer actions, or simplex interpolation"));
}

}  // namespace frdp
