#pragma once
// Reads a CSV time series written by TimeSeries (header line, then numbers), and the measured
// series of docs/reference.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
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

// The last two columns (time and the measured value) of a series' rows in docs/reference: all
// rows, or those whose first column is `key` (a column width, a probe's name).
inline std::vector<std::pair<double, double>> reference_points(const std::string& name,
                                                               const std::string& key = "") {
  std::ifstream in(std::string(MPSFEM_SOURCE_DIR) + "/docs/reference/" + name);
  std::vector<std::pair<double, double>> data;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (fields.size() < 2 || (!key.empty() && fields[0] != key)) continue;
    char* end = nullptr;
    const double t = std::strtod(fields[fields.size() - 2].c_str(), &end);
    if (*end != '\0') continue;  // the header
    data.emplace_back(t, std::stod(fields.back()));
  }
  return data;
}

// A time series' value at t (linear between its samples; t no later than its last sample).
inline double interpolate(const std::vector<std::pair<double, double>>& series, double t) {
  const auto hi = std::lower_bound(series.begin(), series.end(), std::make_pair(t, -1e300));
  if (hi == series.begin()) return hi->second;
  const auto lo = hi - 1;
  return lo->second + (t - lo->first) / (hi->first - lo->first) * (hi->second - lo->second);
}

// Each sample replaced by the mean of the samples within half_width of it in time (the level
// gauges see single particles; a wave probe reads a smooth surface).
inline std::vector<std::pair<double, double>> moving_average(
    const std::vector<std::pair<double, double>>& series, double half_width) {
  std::vector<std::pair<double, double>> out(series.size());
  for (std::size_t i = 0, lo = 0, hi = 0; i < series.size(); ++i) {
    while (series[i].first - series[lo].first > half_width) ++lo;
    while (hi < series.size() && series[hi].first - series[i].first <= half_width) ++hi;
    double sum = 0.0;
    for (std::size_t j = lo; j < hi; ++j) sum += series[j].second;
    out[i] = {series[i].first, sum / static_cast<double>(hi - lo)};
  }
  return out;
}

}  // namespace mpsfem::testing
