#pragma once
// Reads a CSV time series written by TimeSeries: header line, then numbers.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace mpsfem::testing {

using Columns = std::map<std::string, std::vector<double>>;

inline Columns read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line, cell;
  std::vector<std::string> names;
  Columns cols;
  if (!std::getline(in, line)) return cols;
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (size_t c = 0; c < names.size() && std::getline(row, cell, ','); ++c)
      cols[names[c]].push_back(std::stod(cell));
  }
  return cols;
}

}  // namespace mpsfem::testing
