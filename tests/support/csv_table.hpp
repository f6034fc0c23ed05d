#pragma once
// The CSV files the lab and `swarmpilot run` write, read back for tests: a header line, then
// rows of comma-separated cells (no quoting: the files never quote).
#include <map>
#include <string>
#include <vector>

namespace testing_support {

using CsvRow = std::map<std::string, std::string>;

// The rows of the file at `path` as maps from column name to text; empty when it is missing.
std::vector<CsvRow> read_csv(const std::string& path);

}  // namespace testing_support
