#pragma once
// Reading wbc_host --log CSV files in tests: columns by name.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace wbc::test {

using Columns = std::map<std::string, std::vector<double>>;

inline Columns read_csv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  Columns cols;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string v;
    for (size_t i = 0; i < names.size() && std::getline(ls, v, ','); ++i) cols[names[i]].push_back(std::stod(v));
  }
  return cols;
}

}  // namespace wbc::test
