#pragma once
// Reading wbc_host --log CSV files in tests: columns by name.
#include <algorithm>
#include <cmath>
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

// The contact estimator's view of the feet while they swing in the air (the plan says swing and
// the simulator sees no contact on this tick or the one before): the largest |F_z|, |τ_x|, |τ_y|
// and the ticks it flagged a contact.
struct SwingWrench {
  double fz = 0, tx = 0, ty = 0;
  int false_contacts = 0, ticks = 0;
};
inline SwingWrench swing_contact_wrench(const std::string& log_dir) {
  Columns s = read_csv(log_dir + "/sim.state.csv"), c = read_csv(log_dir + "/contact.contact.csv"),
          sup = read_csv(log_dir + "/planner.support.csv");
  SwingWrench w;
  for (const char* f : {"left", "right"}) {
    const std::string k(f);
    for (size_t i = 1; i < s["time"].size(); ++i) {
      if (sup[k + "_support"][i] > 0.5 || s[k + "_contact"][i] > 0.5 || s[k + "_contact"][i - 1] > 0.5) continue;
      w.fz = std::max(w.fz, std::fabs(c[k + "_fz"][i]));
      w.tx = std::max(w.tx, std::fabs(c[k + "_tx"][i]));
      w.ty = std::max(w.ty, std::fabs(c[k + "_ty"][i]));
      w.false_contacts += c[k + "_contact"][i] > 0.5;
      ++w.ticks;
    }
  }
  return w;
}

}  // namespace wbc::test
