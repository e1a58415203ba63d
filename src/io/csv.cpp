#include "io/csv.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace frdp {

std::string TrimCsvCell(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  std::string t = s.substr(b, e - b + 1);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(TrimCsvCell(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::optional<double> ParseCsvNumber(const std::string& cell) {
  const char* b = cell.c_str();
  char* end = nullptr;
  const double v = std::strtod(b, &end);
  if (end == b) return std::nullopt;
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  if (*end != '\0') return std::nullopt;
  return v;
}

std::vector<std::vector<std::string>> ReadCsvFile(const std::string& path) {
  std::ifstream in(path);
  FRDP_THROW_UNLESS(in.good(), Str(path, ": cannot be read"));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line))
    rows.push_back(TrimCsvCell(line).empty() ? std::vector<std::string>{} : SplitCsvLine(line));
  return rows;
}

}  // namespace frdp
