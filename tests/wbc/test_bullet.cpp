// The Bullet backend in closed loop, through the real host, against MuJoCo: standing with the
// same foot forces, walking on flat ground, the paper's obstacle experiments; wbc_crossval.
#include <map>

#include "support/test_util.hpp"
#include "support/walk_log.hpp"
#include "wbc/model/robot_description.hpp"

using namespace wbc;
using namespace wbc::test;
using ::testing::HasSubstr;

namespace {

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;

GraphRun run(const std::string& graph, const std::string& name, const std::string& args, bool log = false) {
  return run_graph(kRoot, kHost, "configs/graphs/" + graph, "bullet_" + name, args, log);
}

// Mean F/T z of each foot over t in [from, end).
std::array<double, 2> mean_foot_forces(const std::filesystem::path& log, double from) {
  Columns c = read_csv((log / "sim.state.csv").string());
  std::array<double, 2> sum{};
  int n = 0;
  for (size_t i = 0; i < c["time"].size(); ++i) {
    if (c["time"][i] < from) continue;
    sum[0] += c["left_fz"][i];
    sum[1] += c["right_fz"][i];
    ++n;
  }
  return {sum[0] / n, sum[1] / n};
}

}  // namespace

TEST(Bullet, StandsAndItsFootForcesAgreeWithMujoco) {
  GraphRun m = run("stand.xml", "stand_mujoco", "--duration 3", true);
  GraphRun b = run("stand.xml", "stand_bullet", "--duration 3 --set sim.backend=bullet", true);
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  EXPECT_THAT(b.summary, HasSubstr("\"backend\": \"bullet\""));
  EXPECT_THAT(b.summary, HasSubstr("\"fell\": false"));
  EXPECT_LT(summary_number(b.summary, "max_base_tilt_deg"), 1.0);
  const auto fm = mean_foot_forces(m.log, 0.5), fb = mean_foot_forces(b.log, 0.5);
  const RobotDescription robot = load_robot_description(kRoot + "/configs/robots/humanoid28.xml");
  const double above = robot.mass_above_ft_sensors() * 9.81;
  std::printf("mean F/T z left/right: MuJoCo %.1f / %.1f N, Bullet %.1f / %.1f N (weight above the sensors %.1f N)\n",
              fm[0], fm[1], fb[0], fb[1], above);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(fb[k], fm[k], 0.02 * fm[k]) << k;
  EXPECT_NEAR(fb[0] + fb[1], above, 0.02 * above);
}

TEST(Bullet, WalksOnFlatGroundWithTheQpAlone) {
  GraphRun b = run("walk_qp_only.xml", "walk_qp", "--set sim.backend=bullet");
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  EXPECT_THAT(b.summary, HasSubstr("\"success\": true"));
  EXPECT_LT(summary_number(b.summary, "max_base_tilt_deg"), 5.0);
}

TEST(Bullet, WalksOnFlatGroundWithImpedance) {
  GraphRun b = run("walk_impedance.xml", "walk_imp", "--set sim.backend=bullet");
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  EXPECT_THAT(b.summary, HasSubstr("\"success\": true"));
  EXPECT_LT(summary_number(b.summary, "max_base_tilt_deg"), 5.0);
}

TEST(Bullet, TheRobotFilesContactSpringIsTheSolesGive) {
  // The robot file's numeric bullet_contact (contact_spring.hpp): a spring per contact point that
  // gives an eighth of the robot's mass the declared time constant, i.e. a stiffness ∝ 1/TIMECONST²,
  // so standing on joint PD the soles sink ∝ TIMECONST². Declaring 5 ms is the same as none.
  auto dir = temp_dir("bullet_contact");
  const std::string robot = read_file(kRoot + "/configs/robots/humanoid28.xml");
  const std::string declared = "<numeric name=\"bullet_contact\" data=\"0.0075 1\"/>";
  const size_t at = robot.find(declared);
  ASSERT_NE(at, std::string::npos);
  auto variant = [&](const std::string& name, const std::string& decl) {
    std::string text = robot;
    text.replace(at, declared.size(), decl);
    write_file(dir / (name + ".xml"), text);
    return "--set sim.backend=bullet --duration 1.5 --set sim.robot=" + (dir / (name + ".xml")).string();
  };
  auto mean_base_z = [](const GraphRun& g) {
    Columns c = read_csv((g.log / "sim.state.csv").string());
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < c["time"].size(); ++i)
      if (c["time"][i] >= 0.5) sum += c["base_z"][i], ++n;
    return sum / n;
  };
  std::map<std::string, double> z;
  std::filesystem::path log_5ms;
  for (const char* tc : {"0.005", "0.01", "0.015"}) {
    GraphRun g = run("pd_hold.xml", std::string("spring_") + tc,
                     variant(tc, std::string("<numeric name=\"bullet_contact\" data=\"") + tc + " 1\"/>"), true);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    z[tc] = mean_base_z(g);
    if (z.size() == 1) log_5ms = g.log;
  }
  const double ratio = (z["0.005"] - z["0.015"]) / (z["0.005"] - z["0.01"]);
  std::printf("base sinks %.2f mm (10 ms) and %.2f mm (15 ms) below the 5 ms stand: ratio %.2f (springs: 8/3)\n",
              1000 * (z["0.005"] - z["0.01"]), 1000 * (z["0.005"] - z["0.015"]), ratio);
  EXPECT_GT(z["0.005"] - z["0.01"], 2e-4);
  EXPECT_NEAR(ratio, 8.0 / 3.0, 0.4);
  GraphRun none = run("pd_hold.xml", "spring_none", variant("none", ""), true);
  ASSERT_EQ(none.r.exit_code, 0) << none.r.err;
  EXPECT_EQ(read_file(none.log / "sim.state.csv"), read_file(log_5ms / "sim.state.csv"));
  // A declaration the backend cannot use: one line naming the robot file, nothing runs.
  for (const std::string& bad : {std::string("0 1"), std::string("0.005 -1"), std::string("0.005 1 2")}) {
    RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/pd_hold.xml --quiet " +
                              variant("bad", "<numeric name=\"bullet_contact\" data=\"" + bad + "\"/>"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("bad.xml': numeric 'bullet_contact' needs ")) << bad;
  }
}

// The paper's experiments in Bullet: tests/wbc/test_paper_table.cpp (paper_table_bullet_tests).

TEST(BulletContactWrench, SwingFootReadsNoGroundForce) {
  GraphRun b = run("walk_impedance.xml", "swing_wrench", "--set sim.backend=bullet", true);
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  const SwingWrench sw = swing_contact_wrench(b.log.string());
  std::printf("Bullet swing: |F_z| <= %.3f N, |tau_x| <= %.4f, |tau_y| <= %.4f N m over %d ticks\n", sw.fz, sw.tx, sw.ty,
              sw.ticks);
  EXPECT_GT(sw.ticks, 3000);
  EXPECT_LE(sw.fz, 2.0);
  EXPECT_LE(sw.tx, 0.3);
  EXPECT_LE(sw.ty, 0.3);
  EXPECT_EQ(sw.false_contacts, 0);
  EXPECT_THAT(b.summary, HasSubstr("\"landings\": ["));
}

TEST(Crossval, ReportAndFigureForStanding) {
  auto out = temp_dir("crossval_tool");
  RunResult r = run_command("cd " + kRoot + " && /usr/bin/python3 tools/wbc_crossval.py configs/graphs/stand.xml "
                            "--set sim.push.force=30,0,0 --set sim.push.start=0.5 --set sim.push.duration=0.1 "
                            "--out " + out.string() + " --host " + kHost);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string report = read_file(out / "report.md");
  EXPECT_THAT(report, HasSubstr("| signal | RMS difference | largest difference | at t (s) |"));
  EXPECT_THAT(report, HasSubstr("| CoM x [m] |"));
  EXPECT_THAT(report, HasSubstr("| torque 0 [N m] |"));
  EXPECT_THAT(report, HasSubstr("Divergence (base 1 cm or 2 deg apart): none over the run"));
  EXPECT_GT(std::filesystem::file_size(out / "crossval.png"), 20000u);
  // The tool runs both backends itself.
  r = run_command("cd " + kRoot + " && /usr/bin/python3 tools/wbc_crossval.py configs/graphs/stand.xml --set sim.backend=bullet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--set sim.backend: the tool runs both backends itself"));
  std::filesystem::remove_all(out);
}

TEST(Bullet, ADivergedSimulationEndsTheRun) {
  // A 10¹² N push: Bullet clamps the blown-up velocities (~1,000 m/s) instead of going
  // non-finite; the simulator calls a base faster than 100 m/s diverged physics: exit 1, the time.
  RunResult r = run_command("cd " + kRoot + " && " + kHost +
                            " configs/graphs/pd_hold.xml --quiet --duration 0.5 --set sim.backend=bullet "
                            "--set sim.stop_on_fall=false --set sim.push.force=1e12,0,0 --set sim.push.start=0.2 "
                            "--set sim.push.duration=0.01");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("simulator (bullet): the base moves at "));
  EXPECT_THAT(r.err, HasSubstr(" m/s at t = 0.200"));
  EXPECT_THAT(r.err, HasSubstr("the physics diverged"));
}
