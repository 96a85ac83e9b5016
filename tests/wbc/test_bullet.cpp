// The Bullet backend in closed loop, through the real host, against MuJoCo: standing with the
// same foot forces, walking on flat ground, the paper's obstacle experiments; wbc_crossval.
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
