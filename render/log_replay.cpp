#include "log_replay.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "render_options.hpp"
#include "wbc/error.hpp"

namespace wbc::render {

int LogReplay::row_at(double t) const {
  const auto it = std::upper_bound(time.begin(), time.end(), t + 1e-9);
  return std::max(0, static_cast<int>(it - time.begin()) - 1);
}

namespace {

// A numeric CSV with a header row, as PortLogger writes it.
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& file, const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw UsageError(file + ": no column '" + name + "'");
    return static_cast<int>(it - columns.begin());
  }
};

Csv read_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UsageError(file + ": cannot read");
  Csv c;
  std::string line;
  if (!std::getline(in, line)) throw UsageError(file + ": empty");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) c.columns.push_back(name);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<double> row;
    row.reserve(c.columns.size());
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) throw UsageError(file + ":" + std::to_string(n) + ": not a number");
      row.push_back(v);
      p = *end == ',' ? end + 1 : end;
      if (*end && *end != ',') throw UsageError(file + ":" + std::to_string(n) + ": not a number");
    }
    if (row.size() != c.columns.size())
      throw UsageError(file + ":" + std::to_string(n) + ": " + std::to_string(row.size()) + " values, the header has " +
                       std::to_string(c.columns.size()));
    c.rows.push_back(std::move(row));
  }
  if (c.rows.empty()) throw UsageError(file + ": no rows");
  return c;
}

}  // namespace

LogReplay read_log(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw UsageError("'" + dir + "' is not a directory");
  LogReplay r;
  r.dir = dir;
  const std::string summary_file = dir + "/summary.json";
  std::ifstream sin(summary_file);
  if (!sin) throw UsageError(summary_file + ": not found (wbc_host --log writes it)");
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(sin);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(summary_file + ": " + e.what());
  }
  if (!s.contains("world"))
    throw UsageError(summary_file + ": no \"world\": not a simulator's log (in a distributed run, render the "
                     "simulator process's --log)");
  try {
    const auto& w = s.at("world");
    r.graph = s.value("graph", "");
    r.backend = s.value("backend", "");
    r.timestep = w.at("timestep").get<double>();
    r.friction = w.at("friction").get<double>();
    r.scene.file = summary_file;
    r.scene.ground_z = w.at("ground_z").get<double>();
    for (const auto& b : w.at("boxes")) {
      SceneBox box;
      box.name = b.at("name").get<std::string>();
      box.x = b.at("x").get<double>();
      box.y = b.at("y").get<double>();
      box.height = b.at("height").get<double>();
      box.size_x = b.at("size_x").get<double>();
      box.size_y = b.at("size_y").get<double>();
      box.tilt_x_deg = b.at("tilt_x_deg").get<double>();
      box.tilt_y_deg = b.at("tilt_y_deg").get<double>();
      r.scene.boxes.push_back(box);
    }
    const std::string robot = w.at("robot").get<std::string>();
    try {
      r.robot = load_robot_description(robot);
    } catch (const ConfigError& e) {
      throw UsageError(summary_file + ": its robot: " + e.what());
    }
    if (s.contains("planned_footsteps"))
      for (const auto& f : s.at("planned_footsteps"))
        r.footsteps.push_back({f.at("foot").get<std::string>() == "left" ? 0 : 1, f.at("x").get<double>(),
                               f.at("y").get<double>(), f.at("z").get<double>(),
                               f.value("yaw_deg", 0.0) * M_PI / 180.0});  // logs before plans turned: 0
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(summary_file + ": \"world\" or \"planned_footsteps\": " + e.what());
  }

  const std::string state_file = dir + "/sim.state.csv";
  if (!fs::exists(state_file)) {
    if (fs::exists(state_file + ".partial"))
      throw UsageError(state_file + ": only its .partial is there: the run could not finish writing its logs");
    throw UsageError(state_file + ": not found (the graph logs no sim.state)");
  }
  const Csv c = read_csv(state_file);
  const int nj = static_cast<int>(r.robot.joints.size());
  if (std::find(c.columns.begin(), c.columns.end(), "q" + std::to_string(nj)) != c.columns.end())
    throw UsageError(state_file + ": more joints than robot '" + r.robot.file + "' has (" + std::to_string(nj) +
                     "): a log of another robot");
  const int t_col = c.column(state_file, "time");
  std::array<int, 7> base{};
  const char* base_names[] = {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (int i = 0; i < 7; ++i) base[i] = c.column(state_file, base_names[i]);
  std::vector<int> qcol(nj);
  for (int j = 0; j < nj; ++j) {
    const std::string name = "q" + std::to_string(j);
    if (std::find(c.columns.begin(), c.columns.end(), name) == c.columns.end())
      throw UsageError(state_file + ": no column '" + name + "': a log of another robot than '" + r.robot.file + "'");
    qcol[j] = c.column(state_file, name);
  }
  std::array<int, 12> gcol{};
  std::array<int, 2> ccol{};
  const char* sides[] = {"left", "right"};
  const char* gnames[] = {"_gfx", "_gfy", "_gfz", "_gtx", "_gty", "_gtz"};
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 6; ++i) gcol[6 * k + i] = c.column(state_file, std::string(sides[k]) + gnames[i]);
    ccol[k] = c.column(state_file, std::string(sides[k]) + "_contact");
  }
  r.time.reserve(c.rows.size());
  for (const auto& row : c.rows) {
    r.time.push_back(row[t_col]);
    Eigen::VectorXd q = r.robot.q_stand;
    for (int i = 0; i < 7; ++i) q[i] = row[base[i]];
    for (int j = 0; j < nj; ++j) q[r.robot.joints[j].qadr] = row[qcol[j]];
    if (!q.allFinite()) throw UsageError(state_file + ": a non-finite state at t = " + std::to_string(row[t_col]));
    r.qpos.push_back(std::move(q));
    std::array<double, 12> g{};
    for (int i = 0; i < 12; ++i) g[i] = row[gcol[i]];
    r.ground.push_back(g);
    r.contact.push_back({row[ccol[0]] != 0, row[ccol[1]] != 0});
  }

  const std::string plan_file = dir + "/planner.com_ref.csv";
  if (fs::exists(plan_file)) {
    const Csv p = read_csv(plan_file);
    const int pc[] = {p.column(plan_file, "com_x"), p.column(plan_file, "com_y"), p.column(plan_file, "zmp_x"),
                      p.column(plan_file, "zmp_y")};
    if (p.rows.size() == c.rows.size()) {
      r.has_plan = true;
      for (const auto& row : p.rows) r.plan.push_back({row[pc[0]], row[pc[1]], row[pc[2]], row[pc[3]]});
    }
  }
  const std::string support_file = dir + "/planner.support.csv";
  if (fs::exists(support_file)) {
    const Csv p = read_csv(support_file);
    const int lc = p.column(support_file, "left_support"), rc = p.column(support_file, "right_support");
    if (p.rows.size() == c.rows.size()) {
      r.has_support = true;
      for (const auto& row : p.rows) r.support.push_back({row[lc] != 0, row[rc] != 0});
    }
  }
  return r;
}

}  // namespace wbc::render
