// Flat-ground walking with the paper's baseline (configs/graphs/walk_qp_only.xml) through the real
// host: 6 and 20 steps without falling, the pelvis where the plan ends, the measured ZMP inside
// the support polygon; the planner's preview gains, ZMP tracking and swing trajectories.
#include <Eigen/LU>
#include <algorithm>
#include <regex>

#include "liftoff_reach.hpp"
#include "preview_control.hpp"
#include "support/component_harness.hpp"
#include "support/standing_state.hpp"
#include "support/test_util.hpp"
#include "swing_trajectory.hpp"
#include "support/walk_log.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/parameter.hpp"
#include "wbc/summary.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

using namespace wbc;
using namespace wbc::test;
using ::testing::HasSubstr;

namespace {

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;

using Walk = GraphRun;

Walk walk(const std::string& name, const std::string& args) {
  return run_graph(kRoot, kHost, "configs/graphs/walk_qp_only.xml", "walk_" + name, args, true);
}

void expect_reached_plan_end(const Walk& w) {
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(summary_number(w.summary, "base_final_pos", i), summary_number(w.summary, "planned_final_base_pos", i),
                0.05)
        << "axis " << i;
}

// Samples where the ZMP of the measured foot wrenches leaves the support polygon (hull of the
// soles of the feet in contact), not counting `impact` seconds after any contact change.
int zmp_outside_support(const std::filesystem::path& log, double impact) {
  Columns st = read_csv((log / "tasks.status.csv").string());
  Columns sim = read_csv((log / "sim.state.csv").string());
  const auto& t = st["time"];
  int outside = 0;
  double last_change = 0;
  bool prev[2] = {true, true};
  for (size_t i = 0; i < t.size(); ++i) {
    const bool c[2] = {sim["left_contact"][i] > 0.5, sim["right_contact"][i] > 0.5};
    if (c[0] != prev[0] || c[1] != prev[1]) last_change = t[i];
    prev[0] = c[0];
    prev[1] = c[1];
    if (t[i] - last_change < impact || (!c[0] && !c[1])) continue;
    // Convex hull of the contacting soles' corners (monotone chain), then a point test.
    std::vector<Eigen::Vector2d> pts;
    for (int k = 0; k < 2; ++k) {
      if (!c[k]) continue;
      const std::string f = k == 0 ? "left" : "right";
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) pts.emplace_back(st[f + "_x"][i] + sx * 0.11, st[f + "_y"][i] + sy * 0.06);
    }
    std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> hull;
    for (int pass = 0; pass < 2; ++pass) {
      const size_t base = hull.size();
      for (size_t j = 0; j < pts.size(); ++j) {
        const auto& p = pass == 0 ? pts[j] : pts[pts.size() - 1 - j];
        while (hull.size() >= base + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0) hull.pop_back();
        hull.push_back(p);
      }
      hull.pop_back();
    }
    const Eigen::Vector2d z(st["zmp_x"][i], st["zmp_y"][i]);
    for (size_t j = 0; j < hull.size(); ++j)
      if (cross(hull[j], hull[(j + 1) % hull.size()], z) < -1e-9) {
        ++outside;
        break;
      }
  }
  return outside;
}

TEST(Walk, SixStepsOnFlatGround) {
  Walk w = walk("6", "");
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  EXPECT_THAT(w.summary, HasSubstr("\"success\": true"));
  EXPECT_THAT(w.summary, HasSubstr("\"steps_planned\": 6"));
  EXPECT_THAT(w.summary, HasSubstr("\"steps_completed\": 6"));
  EXPECT_THAT(w.summary, HasSubstr("\"stop_reason\": \"plan done\""));
  expect_reached_plan_end(w);
  // 1 s initial double support + 6 x 0.7 s + 2 s standing.
  EXPECT_NEAR(summary_number(w.summary, "sim_time_s"), 7.2, 1e-9);
  EXPECT_EQ(zmp_outside_support(w.log, 0.02), 0);
}

TEST(Walk, TwentyStepsOnFlatGround) {
  Walk w = walk("20", "--set planner.steps=20");
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  EXPECT_THAT(w.summary, HasSubstr("\"success\": true"));
  EXPECT_THAT(w.summary, HasSubstr("\"steps_completed\": 20"));
  expect_reached_plan_end(w);
  EXPECT_NEAR(summary_number(w.summary, "base_final_pos", 0), 19 * 0.35, 0.05);
  EXPECT_EQ(zmp_outside_support(w.log, 0.02), 0);
}

TEST(Walk, LogHoldsWhatTheFiguresNeed) {
  Walk w = walk("log", "--set planner.steps=2");
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  Columns ref = read_csv((w.log / "planner.com_ref.csv").string());
  Columns sup = read_csv((w.log / "planner.support.csv").string());
  Columns st = read_csv((w.log / "tasks.status.csv").string());
  Columns sim = read_csv((w.log / "sim.state.csv").string());
  for (const char* c : {"com_x", "zmp_x", "acc_y"}) EXPECT_TRUE(ref.count(c)) << c;
  EXPECT_TRUE(sup.count("phase"));
  for (const char* c : {"com_x", "zmp_y", "left_z", "right_vz", "left_des_z", "right_roll", "left_fz"})
    EXPECT_TRUE(st.count(c)) << c;
  for (const char* c : {"left_fz", "right_tx", "tau0", "q21"}) EXPECT_TRUE(sim.count(c)) << c;
  // The plotting script draws an overview from it.
  RunResult p = run_command("/usr/bin/python3 " + kRoot + "/tools/plot_walk.py " + w.log.string() + " -o " +
                            (w.log / "walk.png").string());
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_GT(std::filesystem::file_size(w.log / "walk.png"), 20000u);
  // The swing reference starts at the foot's actual position at lift-off.
  Columns sw = read_csv((w.log / "planner.swing_ref.csv").string());
  for (size_t i = 1; i < sw["foot"].size(); ++i)
    if (sw["foot"][i] >= 0 && sw["foot"][i - 1] < 0) {
      const std::string f = sw["foot"][i] == 0 ? "left" : "right";
      EXPECT_NEAR(sw["x"][i], st[f + "_x"][i - 1], 2e-3);
      EXPECT_NEAR(sw["z"][i], st[f + "_z"][i - 1], 2e-3);
      break;
    }
}

TEST(Walk, ProgressLineShowsThePhase) {
  // Progress starts after 2 s of wall time; --realtime makes the run last that long.
  RunResult r = run_command("cd " + kRoot + " && " + kHost +
                            " configs/graphs/walk_qp_only.xml --realtime --duration 2.6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("[wbc_host] sim 2."));
  EXPECT_THAT(r.err, ::testing::ContainsRegex("planner: (double|left|right) support"));
}

TEST(Walk, PaperFiguresAndTableFromTwoLogs) {
  Walk qp = walk("fig_qp", "--set planner.steps=2");
  auto dir = temp_dir("fig_imp");
  RunResult imp = run_command("cd " + kRoot + " && " + kHost +
                              " configs/graphs/walk_impedance.xml --quiet --set planner.steps=2 --log " +
                              (dir / "log").string());
  ASSERT_EQ(qp.r.exit_code, 0);
  ASSERT_EQ(imp.exit_code, 0) << imp.err;
  RunResult r = run_command("/usr/bin/python3 " + kRoot + "/tools/paper_figures.py " + qp.log.string() + " " +
                            (dir / "log").string() + " -o " + (dir / "fig").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"fig4_contact_force.png", "fig5_swing_z.png", "fig6_foot_roll.png"})
    EXPECT_GT(std::filesystem::file_size(dir / "fig" / f), 20000u) << f;
  const std::string table = read_file(dir / "fig" / "table.md");
  EXPECT_THAT(table, ::testing::ContainsRegex("\\| QP only \\| [0-9]+\\.[0-9] \\| [0-9]+ \\| 4\\.40 \\|"));
  EXPECT_THAT(table, HasSubstr("| with impedance |"));
  std::filesystem::remove_all(dir);
}

// The obstacle experiments (configs/scenes/step_obstacle.xml: a box under the right foot's
// first landing, unknown to the controller). The paper: QP only 4 cm, with impedance 5 cm.
Walk obstacle(const std::string& name, const std::string& graph, double height) {
  return run_graph(kRoot, kHost, "configs/graphs/" + graph, "obstacle_" + name,
                   "--set sim.scene=configs/scenes/step_obstacle.xml --set sim.scene.obstacle.height=" +
                       std::to_string(height),
                   false);
}

TEST(Obstacle, BothControllersRecoverFromAStepDownOfAnyDepthToFiveCentimetres) {
  // configs/scenes/step_down.xml: the right foot's first landing is lower than planned, and the
  // next right step climbs out of the pit (its swing starts with the leg stretched: the task
  // set's joint-limit bounds keep the knee off its stop).
  for (const char* graph : {"walk_qp_only.xml", "walk_impedance.xml"})
    for (double depth : {0.005, 0.01, 0.02, 0.03, 0.05}) {
      Walk w = run_graph(kRoot, kHost, std::string("configs/graphs/") + graph,
                         std::string("step_down_") + graph + std::to_string(depth),
                         "--set sim.scene=configs/scenes/step_down.xml --set sim.scene.ground_z=" + std::to_string(-depth),
                         false);
      ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
      EXPECT_THAT(w.summary, HasSubstr("\"success\": true")) << graph << " " << depth;
    }
}

TEST(Obstacle, LateFootSeeksTheGroundWhileThePlanWaits) {
  // walk_touchdown.xml: the planner reads the contact; a foot that passes its footstep without
  // contact seeks the pit floor (README "Step-down"), found within a few mm of its depth.
  for (double depth : {0.015, 0.035}) {
    Walk td = run_graph(kRoot, kHost, "configs/graphs/walk_touchdown.xml", "late_" + std::to_string(depth),
                        "--set sim.scene=configs/scenes/step_down.xml --set sim.scene.ground_z=" + std::to_string(-depth),
                        false);
    ASSERT_EQ(td.r.exit_code, 0) << td.r.err;
    EXPECT_THAT(td.summary, HasSubstr("\"success\": true")) << depth;
    EXPECT_EQ(summary_number(td.summary, "late_contacts"), 1) << depth;
    EXPECT_NEAR(summary_number(td.summary, "late_contact_deepest_m"), depth, 0.005) << depth;
    EXPECT_GT(summary_number(td.summary, "late_contact_longest_wait_s"), 0.0) << depth;
  }
  // On flat ground a foot late by its tracking lag touches before it is 5 mm down: nothing seeks.
  Walk flat = run_graph(kRoot, kHost, "configs/graphs/walk_touchdown.xml", "late_flat", "", false);
  ASSERT_EQ(flat.r.exit_code, 0) << flat.r.err;
  EXPECT_EQ(summary_number(flat.summary, "late_contacts"), 0);
}

TEST(Obstacle, LateContactHandlingLeavesOnTimeLandingsBitIdentical) {
  // Flat ground and the 5 cm box (an early contact): walk_touchdown.xml runs exactly as
  // walk_impedance.xml, the same simulated trajectory to the last bit.
  for (const std::string scene : {"", "--set sim.scene=configs/scenes/step_obstacle.xml --set sim.scene.obstacle.height=0.05"}) {
    Walk imp = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "ontime_imp" + std::to_string(scene.size()), scene, true);
    Walk td = run_graph(kRoot, kHost, "configs/graphs/walk_touchdown.xml", "ontime_td" + std::to_string(scene.size()), scene, true);
    ASSERT_EQ(imp.r.exit_code, 0) << imp.r.err;
    ASSERT_EQ(td.r.exit_code, 0) << td.r.err;
    EXPECT_THAT(td.summary, HasSubstr("\"success\": true")) << scene;
    EXPECT_EQ(read_file(imp.log / "sim.state.csv"), read_file(td.log / "sim.state.csv")) << scene;
  }
}

TEST(Obstacle, ImpedanceSoftensTheLanding) {
  // Same 2 cm box, both controllers succeed; the compensator lowers the peak contact force.
  Walk qp = obstacle("soft_qp", "walk_qp_only.xml", 0.02);
  Walk imp = obstacle("soft_imp", "walk_impedance.xml", 0.02);
  ASSERT_THAT(qp.summary, HasSubstr("\"success\": true"));
  ASSERT_THAT(imp.summary, HasSubstr("\"success\": true"));
  auto peak = [](const std::string& s) {
    auto p = s.find("\"peak_foot_force_z_n\": {\"left\": ");
    double left = std::strtod(s.c_str() + p + 31, nullptr);
    double right = std::strtod(s.c_str() + s.find("\"right\": ", p) + 9, nullptr);
    return std::max(left, right);
  };
  const double pq = peak(qp.summary), pi = peak(imp.summary);
  std::printf("peak F/T z on a 2 cm box: QP only %.0f N, with impedance %.0f N\n", pq, pi);
  EXPECT_LT(pi, 0.8 * pq);
}

// The contact wrench, not the sensor wrench: in the air the estimate is the ground's (zero) while
// the raw F/T reads the foot's weight and inertia (10-16 N); with a noisy, biased sensor no contact
// is seen before a real one.
TEST(ContactWrench, SwingFootReadsNoGroundForce) {
  Walk w = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "swing_wrench", "", true);
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  const SwingWrench sw = swing_contact_wrench(w.log.string());
  std::printf("swing: |F_z| <= %.3f N, |tau_x| <= %.4f, |tau_y| <= %.4f N m over %d ticks\n", sw.fz, sw.tx, sw.ty, sw.ticks);
  EXPECT_GT(sw.ticks, 3000);
  EXPECT_LE(sw.fz, 2.0);
  EXPECT_LE(sw.tx, 0.3);
  EXPECT_LE(sw.ty, 0.3);
  EXPECT_EQ(sw.false_contacts, 0);
}

TEST(ContactWrench, NoisyBiasedSensorSeesNoContactBeforeARealOne) {
  const std::string noise = "--set sim.ft_noise=2,0.2 --set sim.ft_bias=3,0.3 --set sim.seed=7";
  Walk w = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "noisy", noise, true);
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  EXPECT_THAT(w.summary, HasSubstr("\"success\": true"));
  EXPECT_EQ(swing_contact_wrench(w.log.string()).false_contacts, 0);
  // Deterministic per seed, and the seed matters.
  Walk again = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "noisy2", noise + " --duration 1.5", true);
  Walk other = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "noisy3",
                         "--set sim.ft_noise=2,0.2 --set sim.ft_bias=3,0.3 --set sim.seed=8 --duration 1.5", true);
  Columns a = read_csv((w.log / "sim.state.csv").string()), b = read_csv((again.log / "sim.state.csv").string()),
          c = read_csv((other.log / "sim.state.csv").string());
  ASSERT_EQ(b["right_fz"].size(), 1500u);
  EXPECT_TRUE(std::equal(b["right_fz"].begin(), b["right_fz"].end(), a["right_fz"].begin()));
  EXPECT_FALSE(std::equal(c["right_fz"].begin(), c["right_fz"].end(), a["right_fz"].begin()));
}

// Landing metrics in the summary: one object per touchdown, aggregates over them.
TEST(Landings, EveryTouchdownIsMeasured) {
  Walk w = obstacle("landings", "walk_impedance.xml", 0.04);
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  const size_t begin = w.summary.find("\"landings\": ["), end = w.summary.find(']', begin);
  ASSERT_NE(begin, std::string::npos);
  const std::string landings = w.summary.substr(begin, end - begin);
  size_t n = 0;
  for (size_t p = 0; (p = landings.find("{\"foot\": ", p)) != std::string::npos; ++p) ++n;
  EXPECT_EQ(n, 6u);  // six steps
  for (const char* key : {"\"planned_time_s\": ", "\"contact_time_s\": ", "\"peak_fz_over_weight\": ",
                          "\"contact_losses\": ", "\"slip_m\": "})
    EXPECT_THAT(w.summary, HasSubstr(key));
  // The right foot meets the 4 cm box before its planned touchdown (1 s + 0.7 + 0.56 s).
  EXPECT_THAT(w.summary, ::testing::ContainsRegex("\"foot\": \"right\", \"step\": 1, \"planned_time_s\": 2.26[01]?, "
                                                  "\"contact_time_s\": 2.1[0-9]+"));
  EXPECT_GT(summary_number(w.summary, "landing_peak_over_weight_max"), 0.5);
  EXPECT_GE(summary_number(w.summary, "landing_contact_losses_total"), 0);
  EXPECT_GT(summary_number(w.summary, "landing_slip_max_m"), 0);
}

// A foot that scuffs the ground right after lift-off has not landed: on the 0 cm box the right
// foot re-touched for 2 ms 13 ms after it lifted (MuJoCo, before the soles' friction had a time
// constant of its own). Taken as the touchdown, that landing read 0.004 x weight and one contact
// loss, and its real touchdown 0.58 s later went unmeasured. Nor is a contact the foot then flies on
// from for landings.graze_flight (0.1 s): on the tilted boxes the foot chattered on the box it left
// for 60-90 ms and that landing's peak was 0 (its touchdown unmeasured) with 3-14 losses.
TEST(Landings, AScuffAfterLiftOffIsNotATouchdown) {
  auto landings_of = [](const std::string& summary) {
    std::vector<std::pair<double, double>> l;  // (contact time - planned time, peak)
    const std::regex one("\"planned_time_s\": ([-0-9.e]+), \"contact_time_s\": ([-0-9.e]+), "
                         "\"peak_fz_over_weight\": ([-0-9.e]+), \"contact_losses\": ([0-9]+)");
    for (auto it = std::sregex_iterator(summary.begin(), summary.end(), one); it != std::sregex_iterator(); ++it)
      l.emplace_back(std::stod((*it)[2]) - std::stod((*it)[1]), std::stod((*it)[3]));
    return l;
  };
  Walk w = obstacle("scuff", "walk_impedance.xml", 0.0);
  ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
  const auto l = landings_of(w.summary);
  ASSERT_EQ(l.size(), 6u);
  for (const auto& [late, peak] : l) {
    EXPECT_LT(std::abs(late), 0.05);  // flat ground: every touchdown near its planned time
    EXPECT_GT(peak, 0.3);
  }
  EXPECT_EQ(summary_number(w.summary, "landing_contact_losses_total"), 0);
  // The monitor by hand (the scuff came and went with the contact model: MuJoCo's sole friction at
  // its own time constant no longer scuffs there): the right foot lifts at 0.5 s, scuffs the
  // ground on ticks 501–503 at 10 N, is in the air until its touchdown at 1.0 s (560 N).
  const std::string robot_file = kRoot + "/configs/robots/humanoid28.xml";
  const RobotDescription robot = load_robot_description(robot_file);
  const double weight = robot.total_mass * -robot.gravity.z();
  // The monitor over 1.3 s: the right foot in support until 0.5 s, then swinging with the ground
  // force swing_force(k) (0: in the air) until its touchdown at 1.0 s (560 N); the summary's JSON.
  auto monitor_json = [&](const char* airborne_min, const char* graze_flight, double (*swing_force)(int)) {
    ComponentHarness m("LandingMonitor", WBC_TEST_PLUGIN_DIR);
    EXPECT_EQ(m.set("robot", robot_file), "");
    EXPECT_EQ(m.set("airborne_min", airborne_min), "");
    EXPECT_EQ(m.set("graze_flight", graze_flight), "");
    RobotState state = standing_state(robot);
    Support sup;
    sup.valid = true;
    m.wire("state", &state);
    m.wire("support", &sup);
    m.component->configure();
    for (int k = 0; k < 1300; ++k) {
      const bool landed = k >= 1000;
      const double f = k < 500 ? 280.0 : landed ? (k < 1010 ? 560.0 : 280.0) : swing_force(k);
      sup.in_support = {true, k < 500 || landed};
      state.foot_contact = {true, f > 0};
      state.ground_wrench[1].force[2] = f;
      m.tick(static_cast<std::uint64_t>(k));
    }
    Summary sum;
    m.component->summarize(sum);
    return sum.to_json();
  };
  auto landings_in = [&](const std::string& js) {
    const auto at = js.find("\"landings\":");
    return landings_of(at == std::string::npos ? std::string() : js.substr(at));
  };
  auto scuff = [](int k) { return k >= 501 && k <= 503 ? 10.0 : 0.0; };
  const auto held = landings_in(monitor_json("0.02", "0.1", scuff)), flown = landings_in(monitor_json("0", "0.1", scuff)),
             any = landings_in(monitor_json("0", "10", scuff));
  // A foot that chatters on what it lifts off from (on and off for 60 ms, from 40 ms after lift-off,
  // past airborne_min) and then flies on to its touchdown: the chatter is no touchdown either.
  {
    const std::string js =
        monitor_json("0.02", "0.1", [](int k) { return k >= 540 && k < 600 && (k / 5) % 2 == 0 ? 30.0 : 0.0; });
    const auto l = landings_in(js);
    ASSERT_EQ(l.size(), 1u) << js;
    EXPECT_NEAR(l[0].first, 0.0, 1e-9) << js;  // the touchdown, on its planned tick
    EXPECT_NEAR(l[0].second, 560.0 / weight, 1e-9) << js;
    EXPECT_THAT(js, HasSubstr("\"contact_losses\": 0, \"slip_m\": 0, \"swing_contacts\": 1"));
    EXPECT_THAT(js, HasSubstr("\"landing_swing_contacts_total\": 1"));
    EXPECT_THAT(js, HasSubstr("\"landing_contact_losses_total\": 0"));
  }
  ASSERT_EQ(held.size(), 1u);
  EXPECT_NEAR(held[0].first, 0.0, 1e-9);  // the touchdown, on its planned tick
  EXPECT_NEAR(held[0].second, 560.0 / weight, 1e-9);
  ASSERT_EQ(flown.size(), 1u);  // without the airborne time, the flight after the scuff tells it
  EXPECT_NEAR(flown[0].first, 0.0, 1e-9);
  EXPECT_NEAR(flown[0].second, 560.0 / weight, 1e-9);
  ASSERT_EQ(any.size(), 1u);  // without either the scuff is taken as the touchdown
  EXPECT_NEAR(any[0].first, -0.499, 1e-9);
  EXPECT_NEAR(any[0].second, 10.0 / weight, 1e-9);
}

TEST(Walk, Deterministic) {
  Walk a = walk("det_a", "--set planner.steps=2");
  Walk b = walk("det_b", "--set planner.steps=2");
  ASSERT_EQ(a.r.exit_code, 0);
  const std::string sa = read_file(a.log / "sim.state.csv");
  EXPECT_GT(sa.size(), 100000u);
  EXPECT_TRUE(sa == read_file(b.log / "sim.state.csv"));
}

TEST(Walk, TwoThreadsSameTrajectoryBitForBit) {
  // --threads 2: MuJoCo's mj_step1 of the next tick on the second thread while the controller
  // computes. The paper's controller over the 4 cm box: every logged port equal to --threads 1's.
  const std::string box = "--set sim.scene=configs/scenes/step_obstacle.xml --set sim.scene.obstacle.height=0.04";
  Walk one = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "walk_threads1", box, true);
  Walk two = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "walk_threads2", box + " --threads 2", true);
  ASSERT_EQ(one.r.exit_code, 0) << one.r.err;
  ASSERT_EQ(two.r.exit_code, 0) << two.r.err;
  EXPECT_EQ(summary_number(one.summary, "threads"), 1);
  EXPECT_EQ(summary_number(two.summary, "threads"), 2);
  EXPECT_THAT(two.summary, HasSubstr("\"success\": true"));
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(one.log)) {
    if (f.path().extension() != ".csv") continue;
    ++files;
    EXPECT_TRUE(read_file(f.path()) == read_file(two.log / f.path().filename())) << f.path().filename();
  }
  EXPECT_GE(files, 8);
  EXPECT_GT(read_file(two.log / "sim.state.csv").size(), 1000000u);
}

// Preview gains by a plain Riccati iteration, independent of the doubling algorithm.
TEST(Planner, PreviewGainsMatchAnIndependentRiccatiSolution) {
  const double dt = 0.005, zc = 0.8, g = 9.81;
  PreviewGains k = compute_preview_gains(dt, zc, g, 1.6, 1.0, 1e-6);
  Eigen::Matrix3d A;
  A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  Eigen::Vector3d B(dt * dt * dt / 6, dt * dt / 2, dt);
  Eigen::RowVector3d C(1, 0, -zc / g);
  Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
  At(0, 0) = 1;
  At.block<1, 3>(0, 1) = C * A;
  At.block<3, 3>(1, 1) = A;
  Eigen::Vector4d Bt;
  Bt << C * B, B;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = 1;
  const double R = 1e-6;
  Eigen::Matrix4d P = Q;
  for (int it = 0; it < 200000; ++it) {
    const double s = R + Bt.dot(P * Bt);
    Eigen::Matrix4d Pn = At.transpose() * P * At - (At.transpose() * P * Bt) * (Bt.transpose() * P * At) / s + Q;
    if ((Pn - P).norm() < 1e-13 * Pn.norm()) {
      P = Pn;
      break;
    }
    P = Pn;
  }
  const double s = R + Bt.dot(P * Bt);
  Eigen::RowVector4d K = Bt.transpose() * P * At / s;
  EXPECT_NEAR(k.Gi, K(0), 1e-6 * std::fabs(K(0)));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(k.Gx(i), K(1 + i), 1e-6 * std::fabs(K(1 + i)));
  // Preview gains by their definition: the response of the closed loop to a unit future ZMP.
  Eigen::Matrix4d Ac = At - Bt * K;
  Eigen::Vector4d X = -Ac.transpose() * P * Eigen::Vector4d::UnitX();
  ASSERT_EQ(k.Gp.size(), 320u);
  EXPECT_NEAR(k.Gp[0], -K(0), 1e-6 * std::fabs(K(0)));
  for (int j = 1; j < 320; ++j) {
    const double ref = Bt.dot(X) / s;
    EXPECT_NEAR(k.Gp[j], ref, 1e-6 * std::fabs(k.Gp[1]) + 1e-9) << j;
    X = Ac.transpose() * X;
  }
  // They decay: the far future matters little.
  EXPECT_LT(std::fabs(k.Gp[319]), 0.01 * std::fabs(k.Gp[1]));
}

TEST(Planner, ALongStrideLowersTheCoMUntilEveryLiftOffIsWithinReach) {
  const double dt = 0.005, g = 9.81, standing = 0.87;
  auto gains = [&](double z) { return compute_preview_gains(dt, z, g, 1.6, 1.0, 1e-6); };
  auto reach_at = [&](const StraightWalk& w, double z) {
    const ZmpReference zmp{w.zmp, w.zmp.size(), Eigen::Vector2d(0, 0)};
    return std::hypot(longest_liftoff_distance(gains(z), zmp, w.lifts), z);
  };
  auto height = [&](const StraightWalk& w, double max_reach, double max_lowering) {
    return height_for_reach(standing, max_reach, max_lowering, gains, ZmpReference{w.zmp, w.zmp.size(), Eigen::Vector2d(0, 0)},
                            w.lifts);
  };
  // A straight walk from standing (liftoff_reach.hpp): the first lift-off is the left foot's,
  // from where it stood, with the ZMP on the right sole; the third lifts the left from its first footstep.
  const StraightWalk w0 = straight_walk(0.35, 0.18, 0.7, 0.14, 1.0, 8, 0.005);
  ASSERT_EQ(w0.lifts.size(), 8u);
  EXPECT_EQ(w0.lifts[0].tick, 200);
  EXPECT_EQ(w0.lifts[0].sole, Eigen::Vector2d(0, 0.09));
  EXPECT_EQ(w0.lifts[2].sole, Eigen::Vector2d(0.35, 0.09));
  EXPECT_EQ(w0.zmp[200], Eigen::Vector2d(0, -0.09));
  EXPECT_EQ(w0.zmp[400], Eigen::Vector2d(0.35, 0.09));  // step 1's single support, on the left footstep
  // The CoM leads the lifting foot by more than half a stride at lift-off (it is on its way to
  // the next support), and by more in faster steps.
  const StraightWalk w35 = straight_walk(0.35, 0.18, 0.7, 0.14, 1.0, 8, dt), w35fast = straight_walk(0.35, 0.18, 0.55, 0.14, 1.0, 8, dt);
  const ZmpReference z35{w35.zmp, w35.zmp.size(), Eigen::Vector2d(0, 0)};
  const double d35 = longest_liftoff_distance(gains(standing), z35, w35.lifts);
  EXPECT_GT(d35, std::hypot(0.175, 0.18));
  EXPECT_LT(d35, std::hypot(0.35, 0.18));
  EXPECT_GT(reach_at(w35fast, standing), reach_at(w35, standing));
  // Within reach: the standing height, exactly (the same gains, the same bits).
  const ReachHeight h35 = height(w35, reach_at(w35, standing) + 1e-6, 0.08);
  EXPECT_EQ(h35.z, standing);
  EXPECT_DOUBLE_EQ(h35.reach, reach_at(w35, standing));
  // Beyond it: lowered until the reach is the limit (to the fixed point's 1 mm), longer strides lower.
  double last = standing;
  for (double stride : {0.45, 0.5, 0.6}) {
    const StraightWalk w = straight_walk(stride, 0.18, 0.7, 0.14, 1.0, 8, dt);
    const ReachHeight h = height(w, 0.91, 0.2);
    EXPECT_GT(h.reach, 0.91) << stride;
    EXPECT_LT(h.z, last) << stride;
    EXPECT_LE(reach_at(w, h.z), 0.91 + 1e-3) << stride;
    EXPECT_GE(reach_at(w, h.z), 0.91 - 1e-3) << stride;  // no lower than it needs
    last = h.z;
  }
  // Never below standing − max_lowering.
  EXPECT_DOUBLE_EQ(height(straight_walk(0.6, 0.18, 0.7, 0.14, 1.0, 8, dt), 0.91, 0.02).z, standing - 0.02);
}

TEST(Planner, LipmZmpFollowsTheFootstepReference) {
  Walk w = walk("zmp", "");
  ASSERT_EQ(w.r.exit_code, 0);
  Columns ref = read_csv((w.log / "planner.com_ref.csv").string());
  const double zc = summary_number(w.summary, "lipm_com_height_m");
  double sq = 0, worst = 0;
  const size_t n = ref["time"].size();
  for (size_t i = 0; i < n; ++i) {
    const double ex = ref["com_x"][i] - zc / 9.81 * ref["acc_x"][i] - ref["zmp_x"][i];
    const double ey = ref["com_y"][i] - zc / 9.81 * ref["acc_y"][i] - ref["zmp_y"][i];
    sq += ex * ex + ey * ey;
    worst = std::max(worst, std::hypot(ex, ey));
  }
  std::printf("LIPM ZMP vs reference: RMS %.2f mm, max %.2f mm\n", 1e3 * std::sqrt(sq / n), 1e3 * worst);
  EXPECT_LT(std::sqrt(sq / n), 0.01);
  EXPECT_LT(worst, 0.05);  // the largest errors are where the reference jumps between feet
}

// A swing's largest mismatch between finite differences (step 1e-6 s) and its analytic velocity and
// acceleration, and its largest acceleration change across ±jump_h, sampled every millisecond.
struct SwingSmoothness {
  double velocity = 0, acceleration = 0, jump = 0;
};
SwingSmoothness swing_smoothness(const SwingTrajectory& s, double T, double jump_h) {
  const double h = 1e-6;
  SwingSmoothness c;
  for (double t = h; t <= T; t += 1e-3) {
    Eigen::Vector3d p, v, a, pm, vm, am, pp, vp, ap;
    s.eval(t - h, pm, vm, am);
    s.eval(t + h, pp, vp, ap);
    s.eval(t, p, v, a);
    c.velocity = std::max(c.velocity, ((pp - pm) / (2 * h) - v).norm());
    c.acceleration = std::max(c.acceleration, ((vp - vm) / (2 * h) - a).norm());
    s.eval(t - jump_h, pm, vm, am);
    s.eval(t + jump_h, pp, vp, ap);
    c.jump = std::max(c.jump, (ap - am).norm());
  }
  return c;
}

TEST(Planner, SwingTrajectoryIsC2) {
  SwingTrajectory s;
  const Eigen::Vector3d a(0.1, 0.09, 0.0), b(0.8, 0.09, 0.0);
  s.plan(a, b, 0.56, 0.06, -0.1);
  Eigen::Vector3d p, v, acc;
  s.eval(0, p, v, acc);
  EXPECT_LT((p - a).norm(), 1e-12);
  EXPECT_LT(v.norm(), 1e-12);
  EXPECT_LT(acc.norm(), 1e-12);
  s.eval(0.56, p, v, acc);
  EXPECT_LT((p - b).norm(), 1e-12);
  EXPECT_NEAR(v.z(), -0.1, 1e-12);
  EXPECT_NEAR(v.x(), 0, 1e-12);
  EXPECT_LT(acc.norm(), 1e-9);
  s.eval(0.28, p, v, acc);
  EXPECT_NEAR(p.z(), 0.06, 1e-12);
  // Continuity: finite differences match the analytic derivatives everywhere, across mid-swing.
  const SwingSmoothness c = swing_smoothness(s, 0.56, 1e-6);
  EXPECT_LT(c.velocity, 1e-5);
  EXPECT_LT(c.acceleration, 1e-3);
  EXPECT_LT(c.jump, 1e-3);  // no acceleration step, also at mid-swing
}

TEST(Planner, SwingApexPhaseMovesTheApexAndKeepsTheSwingC2) {
  // planner.apex_phase: the apex (zero vertical velocity, at lift above the higher end) at that
  // fraction of the swing; the descent over the rest; the ends as before.
  const double T = 0.56;
  const Eigen::Vector3d a(0.1, 0.09, 0.0), b(0.8, 0.09, 0.03);
  for (double phase : {0.3, 0.4, 0.6}) {
    SwingTrajectory s;
    s.plan(a, b, T, 0.12, -0.1, 0, 0.02, phase);
    Eigen::Vector3d p, v, acc;
    s.eval(phase * T, p, v, acc);
    EXPECT_NEAR(p.z(), 0.15, 1e-12) << phase;
    EXPECT_NEAR(v.z(), 0, 1e-12) << phase;
    double top = 0, t_top = 0;
    for (double t = 0; t <= T; t += 1e-4) {
      s.eval(t, p, v, acc);
      if (p.z() > top) top = p.z(), t_top = t;
    }
    EXPECT_NEAR(t_top, phase * T, 2e-4) << phase;
    EXPECT_NEAR(top, 0.15, 1e-9) << phase;
    s.eval(T, p, v, acc);
    EXPECT_LT((p - b).norm(), 1e-12) << phase;
    EXPECT_NEAR(v.z(), -0.1, 1e-12) << phase;
    // x, y reach the footstep while the sole is still landing_height (0.02) above it.
    for (double t = 0; t <= T; t += 1e-4) {
      s.eval(t, p, v, acc);
      if (p.z() < b.z() + 0.02 - 1e-6 && t > phase * T) EXPECT_NEAR(p.x(), b.x(), 1e-9) << phase << " " << t;
    }
    const SwingSmoothness c = swing_smoothness(s, T, 1e-9);  // the shorter quintics' jerk is larger
    EXPECT_LT(c.velocity, 1e-5) << phase;
    EXPECT_LT(c.acceleration, 1e-3) << phase;
    EXPECT_LT(c.jump, 1e-3) << phase;
    Eigen::Vector3d pm, vm, am, pp, vp, ap;  // no step at the apex, where the two quintics meet
    s.eval(phase * T - 1e-9, pm, vm, am);
    s.eval(phase * T + 1e-9, pp, vp, ap);
    EXPECT_LT((pp - pm).norm() + (vp - vm).norm() + (ap - am).norm(), 1e-5) << phase;
  }
  // Out of its range the parameter is refused before anything runs.
  RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_qp_only.xml --quiet --set planner.apex_phase=0.9");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("apex_phase"));
}

TEST(Planner, HeelStrikePitchIsC2AndFlatAtBothEnds) {
  SwingTrajectory s;
  const double T = 0.56, heel = 4.0 * M_PI / 180;
  s.plan(Eigen::Vector3d(0.1, 0.09, 0), Eigen::Vector3d(0.8, 0.09, 0), T, 0.12, -0.1, heel);
  double th, w, a;
  s.eval_pitch(0, th, w, a);
  EXPECT_EQ(th, 0);
  s.eval_pitch(0.3 * T, th, w, a);  // flat until 40 % of the swing
  EXPECT_EQ(th, 0);
  s.eval_pitch(0.75 * T, th, w, a);  // toe up by heel_pitch at 75 %
  EXPECT_NEAR(th, heel, 1e-12);
  EXPECT_NEAR(w, 0, 1e-12);
  s.eval_pitch(T, th, w, a);  // flat again at the planned touchdown
  EXPECT_NEAR(th, 0, 1e-12);
  EXPECT_NEAR(w, 0, 1e-12);
  EXPECT_NEAR(a, 0, 1e-9);
  const double h = 1e-6;
  double worst_w = 0, worst_a = 0, max_th = 0;
  for (double t = h; t <= T; t += 1e-3) {
    double tm, wm, am, tp, wp, ap;
    s.eval_pitch(t - h, tm, wm, am);
    s.eval_pitch(t + h, tp, wp, ap);
    s.eval_pitch(t, th, w, a);
    worst_w = std::max(worst_w, std::fabs((tp - tm) / (2 * h) - w));
    worst_a = std::max(worst_a, std::fabs((wp - wm) / (2 * h) - a));
    max_th = std::max(max_th, th);
  }
  EXPECT_LT(worst_w, 1e-6);
  EXPECT_LT(worst_a, 1e-3);
  EXPECT_NEAR(max_th, heel, 1e-9);  // never more than heel_pitch
  // No heel pitch: flat all the way.
  s.plan(Eigen::Vector3d(0.1, 0.09, 0), Eigen::Vector3d(0.8, 0.09, 0), T, 0.12, -0.1, 0);
  s.eval_pitch(0.75 * T, th, w, a);
  EXPECT_EQ(th, 0);
}

TEST(Planner, AShorterSwingTurnsItsToeUpInProportionToItsSpeed) {
  const double heel = 4.0 * M_PI / 180, ref = 0.56;
  // The swing it is given for (to rounding: the default step's 0.7 − 0.14 s) and longer ones: heel_pitch itself.
  EXPECT_EQ(SwingTrajectory::heel_pitch_for(heel, ref, 0.56), heel);
  EXPECT_EQ(SwingTrajectory::heel_pitch_for(heel, ref, 0.7 - 0.14), heel);
  EXPECT_EQ(SwingTrajectory::heel_pitch_for(heel, ref, 0.8), heel);
  // Shorter: faster down by ref / T, toe up by as much more.
  EXPECT_DOUBLE_EQ(SwingTrajectory::heel_pitch_for(heel, ref, 0.46), heel * 0.56 / 0.46);
  EXPECT_DOUBLE_EQ(SwingTrajectory::heel_pitch_for(heel, ref, 0.28), 2 * heel);
  // Off (0): heel_pitch at any duration.
  EXPECT_EQ(SwingTrajectory::heel_pitch_for(heel, 0, 0.28), heel);
  // In the trajectory: the 0.46 s swing reaches it at 75 % and is flat at both ends.
  SwingTrajectory s;
  const double T = 0.46, pitch = SwingTrajectory::heel_pitch_for(heel, ref, T);
  s.plan(Eigen::Vector3d(0.1, 0.09, 0), Eigen::Vector3d(0.8, 0.09, 0), T, 0.12, -0.1, pitch);
  double th, w, a;
  s.eval_pitch(0.75 * T, th, w, a);
  EXPECT_NEAR(th, heel * ref / T, 1e-12);
  s.eval_pitch(T, th, w, a);
  EXPECT_NEAR(th, 0, 1e-12);
}

// tools/uneven_course.py and the Monte Carlo of tools/sweep.py over its courses.
TEST(Planner, PreviewWeightsBeyondTheirWorkingRangeAreRefused) {
  // 1e300 gave NaN gains, a NaN CoM reference from the first tick and a QP failing every tick,
  // reported as an ordinary fall (issue #14). The ranges are where the Riccati solution is finite.
  for (const char* set : {"planner.qe=1e300", "planner.r=1e300"}) {
    RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_qp_only.xml --quiet --set " + set);
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_THAT(r.err, HasSubstr("is out of range [")) << set;
  }
  for (const char* set : {"--set planner.qe=1e12 --set planner.r=1e-15", "--set planner.qe=1e-12 --set planner.r=1e12"}) {
    Walk w = walk(std::string("weights") + set[18], std::string(set) + " --duration 0.2");
    ASSERT_EQ(w.r.exit_code, 0) << w.r.err;
    EXPECT_THAT(w.summary, HasSubstr("\"failures\": 0,")) << set;
  }
}

TEST(Planner, GroundSeekContinuesFromTheMeasuredFootAndStopsAtTheFloor) {
  SwingTrajectory s;
  const double T = 0.56, heel = 4.0 * M_PI / 180, vd = 0.3;
  s.plan(Eigen::Vector3d(0.1, -0.09, 0), Eigen::Vector3d(0.8, -0.09, 0), T, 0.12, -0.1, heel);
  const double z0 = -0.006, v0 = -0.14, floor_z = -0.08;
  Eigen::Vector3d p, v, a, pm, vm, am, pp, vp, ap;
  s.eval_seek(0, z0, v0, vd, floor_z, p, v, a);
  EXPECT_EQ(p.z(), z0);  // from where the foot is, as fast as it goes
  EXPECT_EQ(v.z(), v0);
  EXPECT_EQ(a.z(), 0);
  EXPECT_NEAR(p.x(), 0.8, 1e-12);  // over the footstep
  EXPECT_NEAR(v.x(), 0, 1e-12);
  const double h = 1e-6;
  double worst_v = 0, worst_a = 0;
  for (double tau = h; tau < 0.2; tau += 1e-3) {
    s.eval_seek(tau - h, z0, v0, vd, floor_z, pm, vm, am);
    s.eval_seek(tau + h, z0, v0, vd, floor_z, pp, vp, ap);
    s.eval_seek(tau, z0, v0, vd, floor_z, p, v, a);
    worst_v = std::max(worst_v, std::fabs((pp.z() - pm.z()) / (2 * h) - v.z()));
    worst_a = std::max(worst_a, std::fabs((vp.z() - vm.z()) / (2 * h) - a.z()));
  }
  EXPECT_LT(worst_v, 1e-6);  // C1 ...
  EXPECT_LT(worst_a, 1e-3);  // ... and C2 before the floor
  s.eval_seek(SwingTrajectory::kSeekBlend + 0.01, z0, v0, vd, floor_z, p, v, a);
  EXPECT_NEAR(v.z(), -vd, 1e-12);  // then at the descent speed
  s.eval_seek(1.0, z0, v0, vd, floor_z, p, v, a);
  EXPECT_EQ(p.z(), floor_z);  // no deeper than max_extension
  EXPECT_EQ(v.z(), 0);
  // Toe up again by heel_pitch over the blend, heel first.
  double th, w, al;
  s.eval_seek_pitch(0, th, w, al);
  EXPECT_EQ(th, 0);
  s.eval_seek_pitch(SwingTrajectory::kSeekBlend, th, w, al);
  EXPECT_NEAR(th, heel, 1e-12);
  EXPECT_NEAR(w, 0, 1e-12);
}

TEST(Planner, ALandingHeightBringsTheFootOverItsFootstepBeforeItComesDown) {
  // planner.landing_height: x, y arrive while the sole is still that high above the footstep;
  // from there it comes down vertically, still C2.
  SwingTrajectory s;
  const double T = 0.56, land = 0.03, hd = 1e-6;
  const Eigen::Vector3d a(0.1, 0.09, 0.02), b(0.8, -0.05, 0.0);
  s.plan(a, b, T, 0.12, -0.1, 0, land);
  Eigen::Vector3d p, v, acc, pm, vm, am, pp, vp, ap;
  double over_at = -1, worst_v = 0, worst_a = 0;
  for (double t = hd; t <= T - hd; t += 1e-3) {
    s.eval(t, p, v, acc);
    s.eval(t - hd, pm, vm, am);
    s.eval(t + hd, pp, vp, ap);
    worst_v = std::max(worst_v, ((pp - pm) / (2 * hd) - v).norm());
    worst_a = std::max(worst_a, ((vp - vm) / (2 * hd) - acc).norm());
    if (t > T / 2 && p.z() <= b.z() + land) {
      if (over_at < 0) over_at = t;
      EXPECT_LT((p.head<2>() - b.head<2>()).norm(), 1e-9) << t;
      EXPECT_LT(v.head<2>().norm(), 1e-9) << t;
    }
  }
  EXPECT_GT(over_at, T / 2);
  EXPECT_LT(over_at, T - 0.02);
  EXPECT_LT(worst_v, 1e-5);
  EXPECT_LT(worst_a, 1e-3);
  s.eval(T, p, v, acc);
  EXPECT_LT((p - b).norm(), 1e-12);
  EXPECT_NEAR(v.z(), -0.1, 1e-12);
  // Without it (the default) x, y move until the touchdown; with one above the apex they still
  // take at least half the swing.
  s.plan(a, b, T, 0.12, -0.1);
  s.eval(T - 0.02, p, v, acc);
  EXPECT_GT(v.head<2>().norm(), 1e-3);
  s.plan(a, b, T, 0.12, -0.1, 0, 1.0);
  s.eval(0.5 * T - 0.01, p, v, acc);
  EXPECT_GT(v.head<2>().norm(), 1e-3);
  s.eval(0.5 * T + 0.01, p, v, acc);
  EXPECT_LT(v.head<2>().norm(), 1e-9);
}

TEST(Planner, AFootSteppingUpRisesBeforeItMovesAcross) {
  // Lift-off 4 cm below the footstep (out of a pit): x and y wait until the sole is
  // kStepClearance above the footstep's height.
  SwingTrajectory s;
  const double T = 0.56;
  s.plan(Eigen::Vector3d(0.7, -0.09, -0.04), Eigen::Vector3d(1.4, -0.09, 0), T, 0.12, -0.1);
  Eigen::Vector3d p, v, a;
  double first_move = -1;
  for (double t = 0; t <= T; t += 1e-3) {
    s.eval(t, p, v, a);
    if (first_move < 0 && p.x() > 0.7 + 1e-9) first_move = t;
    if (t < T / 2 && p.x() > 0.7 + 1e-9) EXPECT_GT(p.z(), SwingTrajectory::kStepClearance - 1e-3) << t;
  }
  EXPECT_GT(first_move, 0.05);
  s.eval(T, p, v, a);
  EXPECT_NEAR(p.x(), 1.4, 1e-9);  // still at the footstep on time
  EXPECT_NEAR(v.x(), 0, 1e-9);
  // From level ground, or less than kStepUp below, x starts at once (the lift leads it enough).
  for (double z0 : {0.0, -0.01}) {
    s.plan(Eigen::Vector3d(0.7, -0.09, z0), Eigen::Vector3d(1.4, -0.09, 0), T, 0.12, -0.1);
    s.eval(0.01, p, v, a);
    EXPECT_GT(p.x(), 0.7) << z0;
  }
}

TEST(Courses, SeededGeneratorAndMonteCarloSweep) {
  auto dir = temp_dir("courses");
  const std::string gen = "/usr/bin/python3 " + kRoot + "/tools/uneven_course.py";
  ASSERT_EQ(run_command(gen + " --seed 7 -o " + (dir / "a.xml").string()).exit_code, 0);
  ASSERT_EQ(run_command(gen + " --seed 7 -o " + (dir / "b.xml").string()).exit_code, 0);
  ASSERT_EQ(run_command(gen + " --seed 8 -o " + (dir / "c.xml").string()).exit_code, 0);
  const std::string a = read_file(dir / "a.xml");
  EXPECT_EQ(a, read_file(dir / "b.xml"));  // the same seed, the same course
  EXPECT_NE(a, read_file(dir / "c.xml"));
  int boxes = 0;
  for (size_t p = 0; (p = a.find("<box ", p)) != std::string::npos; ++p) {
    ++boxes;
    const double h = std::strtod(a.c_str() + a.find("height=\"", p) + 8, nullptr);
    EXPECT_GE(h, 0.01);
    EXPECT_LE(h, 0.05);
    for (const char* tilt : {"tilt_x_deg=\"", "tilt_y_deg=\""})
      EXPECT_LE(std::fabs(std::strtod(a.c_str() + a.find(tilt, p) + 12, nullptr)), 15.0);
  }
  EXPECT_EQ(boxes, 10);
  // The host reads it as a scene.
  RunResult walk = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_impedance.xml --quiet --duration 0.5 " +
                               "--set sim.scene=" + (dir / "a.xml").string());
  EXPECT_EQ(walk.exit_code, 0) << walk.err;
  EXPECT_EQ(run_command(gen + " --seed 7 --min-height 0.05 --max-height 0.01").exit_code, 1);
  // Monte Carlo: 3 courses x 2 controllers, one row per run, a report per controller.
  RunResult mc = run_command("cd " + kRoot + " && /usr/bin/python3 tools/sweep.py --courses 3 --course-steps 8 "
                             "--controllers qp_only,impedance --out " + (dir / "mc").string());
  ASSERT_EQ(mc.exit_code, 0) << mc.err;
  const std::string csv = read_file(dir / "mc" / "monte_carlo.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // a header and six runs
  for (const char* seed : {"\n1,", "\n2,", "\n3,"}) EXPECT_THAT(csv, HasSubstr(seed));
  const std::string md = read_file(dir / "mc" / "monte_carlo.md");
  EXPECT_THAT(md, HasSubstr("| impedance | mujoco | "));
  EXPECT_THAT(md, HasSubstr("| qp_only | mujoco | "));
  EXPECT_TRUE(std::filesystem::exists(dir / "mc" / "monte_carlo.png"));
}

}  // namespace

TEST(Planner, AStepCountsWhenItsFootHoldsTheGroundNotOnOneTick) {
  // The planner alone, fed a standing state. Step 2 (left) is due at the end of the double
  // support after it, t = 1.0 + 0.7 × 3 − 0.001 s (tick 3099). A foot that loses its contact
  // for a few ticks of the last 20 ms, the due tick among them (rocking on a tilted box's edge),
  // still holds the ground: the step counts. So does one that lands late, in contact on the due
  // tick. One that is off for most of them and on the due tick does not.
  const std::string robot_file = kRoot + "/configs/robots/humanoid28.xml";
  const RobotDescription robot = load_robot_description(robot_file);
  auto completed = [&](const std::vector<int>& off_ticks) {
    ComponentHarness planner("LipmPlanner", WBC_TEST_PLUGIN_DIR);
    EXPECT_EQ(assign_param(*planner.io.find_param("robot"), "robot", robot_file), "");
    RobotState state = standing_state(robot);
    planner.wire("state", &state);
    planner.component->configure();
    planner.component->start();  // the plan is made from the first state
    for (int k = 0; k < 6000; ++k) {
      state.step = static_cast<std::uint64_t>(k);
      state.foot_contact = {true, true};
      for (int off : off_ticks)
        if (k == off) state.foot_contact[0] = false;
      planner.tick(static_cast<std::uint64_t>(k));
    }
    Summary sum;
    planner.component->summarize(sum);
    const std::string* v = sum.raw("steps_completed");
    return v ? std::stoi(*v) : -1;
  };
  EXPECT_EQ(completed({}), 6);
  EXPECT_EQ(completed({3099}), 6);                    // off on the due tick alone
  EXPECT_EQ(completed({3092, 3095, 3097, 3099}), 6);  // rocking: 4 of the last 20 ticks off
  std::vector<int> mostly_off;
  for (int k = 3085; k <= 3099; ++k) mostly_off.push_back(k);
  EXPECT_EQ(completed(mostly_off), 5);  // off for 15 of the last 20 ticks and at the end: not held
  std::vector<int> late;
  for (int k = 3060; k <= 3096; ++k) late.push_back(k);
  EXPECT_EQ(completed(late), 6);  // down 3 ms before the end (a late landing): held
  EXPECT_EQ(completed({3079, 3080, 3081}), 6);  // before the window: not judged
}
