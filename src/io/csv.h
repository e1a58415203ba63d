// Comma-separated text as frdp reads it: check's learned points (`frdp check --learned
// FILE.csv`) and a run's own convergence.csv and trace.csv (`frdp plot`). No quoting rules
// beyond a cell wrapped in one pair of double quotes; blank lines are the callers' to skip.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace frdp {

/// `s` without leading and trailing blanks (space, tab, CR) and without one pair of
/// enclosing double quotes.
std::string TrimCsvCell(const std::string& s);

/// The cells of one line, each trimmed (TrimCsvCell); a trailing comma gives an empty last
/// cell.
std::vector<std::string> SplitCsvLine(const std::string& line);

/// The whole cell as a number ("1e-3", " 2 "; blanks around it allowed), else nullopt. Not
/// checked for finiteness: "inf" and "nan" parse.
std::optional<double> ParseCsvNumber(const std::string& cell);

/// Every line of the file as cells (SplitCsvLine), blank lines as empty rows. Throws
/// UserError naming the file if it cannot be read.
std::vector<std::vector<std::string>> ReadCsvFile(const std::string& path);

}  // namespace frdp
