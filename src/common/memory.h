// Memory budgeting: large allocations are estimated first and refused, with the estimate,
// when they would not fit.
#pragma once

#include <cstdint>
#include <string>

namespace frdp {

/// Bytes the kernel reports as available (MemAvailable in /proc/meminfo); 0 if unknown.
std::uint64_t AvailableMemoryBytes();

/// A size field of /proc/self/status in bytes ("VmRSS": resident now, "VmHWM": the peak
/// resident size so far); -1 if unknown.
double ProcessStatusBytes(const std::string& field);

/// "1.23 GB" style formatting.
std::string FormatBytes(double bytes);

/// Throws UserError naming `what`, the estimate and the limit when `estimate` exceeds
/// `limit` (0 = use AvailableMemoryBytes()).
void RequireMemory(const std::string& what, double estimate, std::uint64_t limit);

}  // namespace frdp
