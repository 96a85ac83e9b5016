// Walking a footstep plan (planner.footsteps): turning, a square, side steps, backwards, a curve,
// through the paper's controller unchanged, in MuJoCo (steering_tests) and Bullet
// (steering_bullet_tests). Issue #16.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "support/test_util.hpp"
#include "support/walk_log.hpp"

namespace wbc::test {
namespace {

using ::testing::HasSubstr;

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;
#ifdef WBC_TEST_BULLET
const std::string kBackend = "bullet";
#define STEERING SteeringBullet
#else
const std::string kBackend = "mujoco";
#define STEERING Steering
#endif

GraphRun walk_plan(const std::string& plan, bool log = false, const std::string& extra = "") {
  return run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "steer_" + plan + "_" + kBackend,
                   "--set sim.backend=" + kBackend + " --set planner.footsteps=configs/footsteps/" + plan + ".xml " + extra,
                   log);
}

double wrap_deg(double a) { return std::remainder(a, 360.0); }

// The ideal path of the feet's mid-point: one footstep of T s at a sampled command (vx, vy in the
// heading's frame, w the yaw rate), along the mean heading of the step.
struct MidPath {
  double x = 0.03, y = 0, th = 0;
  void step(double vx, double vy, double w, double T) {
    const double mid = th + 0.5 * w * T;
    x += std::cos(mid) * vx * T - std::sin(mid) * vy * T;
    y += std::sin(mid) * vx * T + std::cos(mid) * vy * T;
    th += w * T;
  }
};

// Every touchdown within 2 cm and 3° of its footstep (the target), all steps landed.
void expect_on_plan(const GraphRun& g, const std::string& plan) {
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << plan;
  EXPECT_EQ(summary_number(g.summary, "steps_completed"), summary_number(g.summary, "steps_planned")) << plan;
  EXPECT_EQ(summary_number(g.summary, "steps"), summary_number(g.summary, "steps_planned")) << plan;  // footstep_error's
  EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02) << plan;
  EXPECT_LE(summary_number(g.summary, "yaw_max_deg"), 3.0) << plan;
  EXPECT_LE(summary_number(g.summary, "landing_contact_losses_total"), 0) << plan;
  // The legs never pass through each other (the simulators would let them): turning, the toes
  // come within 3.7 cm; straight, the feet keep 6 cm.
  EXPECT_GT(summary_number(g.summary, "leg_clearance_min_m"), 0.02) << plan;
  std::printf("%s %s: footstep error max %.1f mm %.2f°, base %.3f %.3f (planned %.3f %.3f), yaw %.1f° (planned %.1f°)\n",
              kBackend.c_str(), plan.c_str(), 1000 * summary_number(g.summary, "position_max_m"),
              summary_number(g.summary, "yaw_max_deg"), summary_number(g.summary, "base_final_pos", 0),
              summary_number(g.summary, "base_final_pos", 1), summary_number(g.summary, "planned_final_base_pos", 0),
              summary_number(g.summary, "planned_final_base_pos", 1), summary_number(g.summary, "base_final_yaw_deg"),
              summary_number(g.summary, "planned_final_heading_deg"));
}

TEST(STEERING, TurnsInPlaceNinetyDegrees) {
  GraphRun g = walk_plan("turn90", true);
  expect_on_plan(g, "turn90");
  EXPECT_NEAR(summary_number(g.summary, "planned_final_heading_deg"), 90, 1e-9);
  EXPECT_NEAR(summary_number(g.summary, "base_final_yaw_deg"), 90, 3.0);
  // The pelvis follows the planner's heading all along (com_ref's heading, from the start's).
  const Columns s = read_csv((g.log / "sim.state.csv").string()), c = read_csv((g.log / "planner.com_ref.csv").string());
  ASSERT_EQ(s.at("time").size(), c.at("time").size());
  auto yaw = [&](size_t i) {
    const double w = s.at("base_qw")[i], x = s.at("base_qx")[i], y = s.at("base_qy")[i], z = s.at("base_qz")[i];
    return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  };
  double worst = 0, turned = 0;
  for (size_t i = 0; i < s.at("time").size(); ++i) {
    worst = std::max(worst, std::fabs(std::remainder(yaw(i) - yaw(0) - c.at("heading")[i], 2 * M_PI)));
    turned = std::max(turned, c.at("heading")[i]);
  }
  EXPECT_NEAR(turned, M_PI / 2, 1e-12);
  EXPECT_LT(worst * 180 / M_PI, 1.0);
  std::printf("%s turn90: pelvis heading error max %.3f°\n", kBackend.c_str(), worst * 180 / M_PI);
}

TEST(STEERING, WalksAOneMetreSquareBackToItsStart) {
  GraphRun g = walk_plan("square");
  expect_on_plan(g, "square");
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(summary_number(g.summary, "base_final_pos", i), summary_number(g.summary, "planned_final_base_pos", i),
                0.05) << i;
  EXPECT_NEAR(summary_number(g.summary, "planned_final_heading_deg"), 360, 1e-9);
  EXPECT_NEAR(wrap_deg(summary_number(g.summary, "base_final_yaw_deg") - 360), 0, 5.0);
}

TEST(STEERING, SideStepsBackwardsAndACurve) {
  for (const char* plan : {"side_steps", "backwards", "curve"}) {
    GraphRun g = walk_plan(plan);
    expect_on_plan(g, plan);
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(summary_number(g.summary, "base_final_pos", i), summary_number(g.summary, "planned_final_base_pos", i),
                  0.05) << plan << " " << i;
    EXPECT_NEAR(wrap_deg(summary_number(g.summary, "base_final_yaw_deg") -
                         summary_number(g.summary, "planned_final_heading_deg")), 0, 5.0) << plan;
  }
}

TEST(STEERING, StepsOfTheirOwnTimingLandWhenPlanned) {
  // tests/fixtures/footsteps/mixed_timing.xml: 0.7, 0.9, 0.9, 0.6, 0.6, 0.7 s steps (double
  // support 0.14, 0.2, 0.2, 0.12, 0.12, 0.14 s) after the 1 s initial double support: each
  // touchdown planned at its step's start plus its single support.
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "mixed_timing_" + kBackend,
                         "--set sim.backend=" + kBackend + " --set planner.footsteps=tests/fixtures/footsteps/mixed_timing.xml",
                         false);
  expect_on_plan(g, "mixed_timing");
  const double step[] = {0.7, 0.9, 0.9, 0.6, 0.6, 0.7}, ds[] = {0.14, 0.2, 0.2, 0.12, 0.12, 0.14};
  double start = 1.0;
  size_t p = 0;
  for (int k = 0; k < 6; ++k) {
    p = g.summary.find("\"planned_time_s\": ", p);
    ASSERT_NE(p, std::string::npos) << k;
    const double planned = std::strtod(g.summary.c_str() + p + 18, nullptr);
    const double contact = std::strtod(g.summary.c_str() + g.summary.find("\"contact_time_s\": ", p) + 18, nullptr);
    EXPECT_NEAR(planned, start + step[k] - ds[k], 1.5e-3) << k;
    EXPECT_NEAR(contact, planned, 0.03) << k;
    start += step[k];
    ++p;
  }
  EXPECT_NEAR(summary_number(g.summary, "sim_time_s"), start + 2.0, 2e-3);  // then settle_time
}

TEST(STEERING, AWiderGait) {
  // The cases: stride 0.45 m at 0.7 s, 0.5 s steps with 0.1 s double support, 0.2 m
  // backwards (the straight line); side steps of 0.15 m and a walking turn of 20° per step
  // (plans). At 0.45 m the trailing leg lifts off nearly straight; without the swing-knee task
  // (tasks.swing_knee_bend, swing_knee.hpp) its knee straightens fully in the swing, the foot
  // drags (28–120 mm of slip at the landings, contact losses) and lands 2.1–2.3 cm off; with it
  // the foot rises and every footstep is within 2 cm. A lower CoM (planner.com_height 0.83) puts
  // them within 1.1 mm; the planner's own lowering for reach (planner.max_com_reach, 1.7 cm here)
  // bends the trailing knee enough that the foot rises without the task, so that case has it off.
  struct Case {
    const char* args;
    bool on_plan;
  };
  for (const Case& c : {Case{"--set planner.stride=0.45", true}, Case{"--set planner.stride=0.45 --set tasks.swing_knee_bend=0 --set planner.max_com_reach=0", false},
                        Case{"--set planner.stride=0.45 --set planner.com_height=0.83", true},
                        Case{"--set planner.step_time=0.5 --set planner.double_support_time=0.1", true},
                        Case{"--set planner.stride=-0.2 --set planner.steps=8", true}}) {
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "gait_" + kBackend,
                           "--set sim.backend=" + kBackend + " " + c.args, false);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    if (c.on_plan) {
      EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << c.args;
      for (int i = 0; i < 2; ++i)
        EXPECT_NEAR(summary_number(g.summary, "base_final_pos", i), summary_number(g.summary, "planned_final_base_pos", i),
                    0.05) << c.args << " " << i;
      EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02) << c.args;
      EXPECT_LE(summary_number(g.summary, "yaw_max_deg"), 3.0) << c.args;
      EXPECT_LE(summary_number(g.summary, "landing_slip_max_m"), 0.01) << c.args;  // no foot dragged
    } else {
      // The dragging foot: in MuJoCo (the soles' friction at its own time constant) the drag
      // trips the robot at the third step; Bullet walks on, off the plan.
      EXPECT_GT(summary_number(g.summary, "landing_slip_max_m"), 0.02) << c.args;
      EXPECT_FALSE(g.summary.find("\"success\": true") != std::string::npos &&
                   summary_number(g.summary, "position_max_m") <= 0.02) << c.args;
    }
    std::printf("%s %s: footstep error max %.1f mm %.2f°, slip max %.1f mm, swing-knee ticks %.0f\n", kBackend.c_str(), c.args,
                1000 * summary_number(g.summary, "position_max_m"), summary_number(g.summary, "yaw_max_deg"),
                1000 * summary_number(g.summary, "landing_slip_max_m"), summary_number(g.summary, "swing_knee_ticks"));
  }
  // A walking turn: the feet's mid-point advances 0.15 m per step along a heading that turns 20°
  // per step, 9 steps (180°), then the other foot closes beside the last.
  const auto dir = temp_dir("turn20_plan_" + kBackend);
  std::string xml = "<footsteps>\n";
  double x = 0.03, y = 0, th = 0;
  for (int k = 0; k <= 10; ++k) {
    if (k > 0 && k < 10) {
      th += 20 * M_PI / 180;
      x += 0.15 * std::cos(th);
      y += 0.15 * std::sin(th);
    }
    const bool left = k % 2 == 0;
    const double s = left ? 0.09 : -0.09;
    char line[160];
    std::snprintf(line, sizeof line, "  <step foot=\"%s\" x=\"%.4f\" y=\"%.4f\" yaw_deg=\"%.1f\"/>\n", left ? "left" : "right",
                  x - s * std::sin(th), y + s * std::cos(th), th * 180 / M_PI);
    xml += line;
  }
  xml += "</footsteps>\n";
  write_file(dir / "turn20.xml", xml);
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "turn20_" + kBackend,
                         "--set sim.backend=" + kBackend + " --set planner.footsteps=" + (dir / "turn20.xml").string(), false);
  expect_on_plan(g, "turn20");
  EXPECT_NEAR(wrap_deg(summary_number(g.summary, "base_final_yaw_deg") - 180), 0, 5.0);
}

TEST(STEERING, LongStridesKeepTheTrailingLegsReach) {
  // At the standing CoM height a long stride straightens the trailing knee in double support:
  // 12 steps of 0.45 m drift (the later footsteps land short and late: 27 mm in Bullet), 0.5 m
  // strides fall. The reach regulator (plugins/reach_regulator, `reach`) lowers the CoM while a
  // double-support knee is within reach.knee_min of straight. A walk that starts with long, fast
  // steps (0.45 m in 0.6 s) needs the lowering within its first steps (reach.lower_rate 0.3
  // m/s: 20–24 mm off).
  // Contact losses of the 12 × 0.45 m walk: none in Bullet; in MuJoCo a light touchdown 15–25 ms
  // after the planned one can lift off the ground once for 2 ms (1–4 such in this walk for every
  // lower_rate of 0.6–1.5 m/s; the 0 of 0.3 was not a margin).
  const int losses_045 = kBackend == "bullet" ? 0 : 1;
  struct Case {
    const char* args;
    bool regulated;
    bool within_2cm;     // footstep error ≤ 2 cm, landing peaks ≤ 2 × weight
    int max_losses;      // contact losses over the walk at most (-1: not checked)
  };
  for (const Case& c : {Case{"--set planner.stride=0.45 --set planner.steps=12", true, true, losses_045},
                        Case{"--set planner.stride=0.45 --set planner.step_time=0.6 --set planner.steps=12", true, true, -1},
                        Case{"--set planner.stride=0.5 --set planner.steps=12", true, false, -1},
                        Case{"--set planner.stride=0.5 --set planner.steps=12 --set reach.max_lowering=0", false, false, -1}}) {
    // The regulator alone: the planner's own lowering for reach (next test) off.
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "reach_" + kBackend,
                           "--set sim.backend=" + kBackend + " --set planner.max_com_reach=0 " + c.args, false);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    const double lowered = summary_number(g.summary, "lowering_max_m");
    std::printf("%s %s: success %d, footstep error max %.1f mm, CoM lowered by up to %.1f mm in %.0f ticks\n", kBackend.c_str(),
                c.args, g.summary.find("\"success\": true") != std::string::npos, 1000 * summary_number(g.summary, "position_max_m"),
                1000 * lowered, summary_number(g.summary, "engaged_ticks"));
    if (!c.regulated) {
      EXPECT_THAT(g.summary, HasSubstr("\"fell\": true")) << c.args;  // what the regulator is for
      EXPECT_EQ(lowered, 0.0);
      continue;
    }
    EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << c.args;
    EXPECT_GT(summary_number(g.summary, "engaged_ticks"), 0) << c.args;
    EXPECT_GT(lowered, 0.005) << c.args;
    EXPECT_LE(lowered, 0.06) << c.args;  // reach.max_lowering
    if (c.within_2cm) {
      EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02) << c.args;
      EXPECT_LE(summary_number(g.summary, "landing_peak_over_weight_max"), 2.0) << c.args;
    }
    if (c.max_losses >= 0) EXPECT_LE(summary_number(g.summary, "landing_contact_losses_total"), c.max_losses) << c.args;
  }
}

TEST(STEERING, LongStridesLowerThePlannedCoM) {
  // The planner lowers its CoM height (planner.max_com_reach, liftoff_reach.hpp) until the CoM at
  // every planned lift-off is within 0.91 m of the sole it lifts: long strides walk on their plan
  // with the height chosen in advance, the reach regulator left with nothing to do; the shipped
  // gaits plan at most 0.909 m and keep the standing height, bit for bit.
  struct Case {
    const char* args;
    bool lowered;
  };
  for (const Case& c : {Case{"", false}, Case{"--set planner.step_time=0.5 --set planner.double_support_time=0.1", false},
                        Case{"--set planner.stride=0.5", true}, Case{"--set planner.stride=0.55 --set planner.step_time=0.65", true},
                        Case{"--set planner.stride=0.6 --set planner.step_time=0.8", true}}) {
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "planned_reach_" + kBackend,
                           "--set sim.backend=" + kBackend + " --set planner.steps=12 " + c.args, false);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    const double reach = summary_number(g.summary, "liftoff_reach_m"), zc = summary_number(g.summary, "lipm_com_height_m");
    const bool lowered = g.summary.find("\"com_lowered_m\"") != std::string::npos;
    std::printf("%s %s: success %d, lift-off reach %.4f m at the standing height, LIPM height %.4f m, footstep error max %.1f mm, "
                "regulator %.1f mm\n",
                kBackend.c_str(), c.args, g.summary.find("\"success\": true") != std::string::npos, reach, zc,
                1000 * summary_number(g.summary, "position_max_m"), 1000 * summary_number(g.summary, "lowering_max_m"));
    EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << c.args;
    EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02) << c.args;
    EXPECT_LE(summary_number(g.summary, "landing_peak_over_weight_max"), 2.0) << c.args;
    EXPECT_EQ(lowered, c.lowered) << c.args;
    if (!c.lowered) {
      EXPECT_LE(reach, 0.91) << c.args;
      EXPECT_NEAR(zc, 0.8695, 5e-4) << c.args;  // the standing CoM's
      continue;
    }
    EXPECT_GT(reach, 0.91) << c.args;
    const double drop = summary_number(g.summary, "com_lowered_m");
    EXPECT_GT(drop, 0.01) << c.args;
    EXPECT_LE(drop, 0.08 + 1e-12) << c.args;  // planner.max_com_lowering
    EXPECT_LE(summary_number(g.summary, "lowering_max_m"), 0.01) << c.args;  // the plan anticipated it
  }
  // Without either lowering the 0.5 m stride falls (previous test).
  // Online the footsteps are not known in advance: the fastest walk the limits allow chooses the
  // height. walk_command.xml at 0.7 m/s (0.49 m steps): within 2 cm lowered, ~3 cm off without.
  const auto dir = temp_dir("fast_commands_" + kBackend);
  write_file(dir / "fast.xml", "<commands>\n  <walk t=\"0\" vx=\"0.7\"/>\n  <stop t=\"9\"/>\n</commands>\n");
  for (const char* reach : {"0.91", "0"}) {
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", std::string("fast_commands_") + reach + kBackend,
                           "--set sim.backend=" + kBackend + " --set commands.file=" + (dir / "fast.xml").string() +
                               " --set planner.max_speed=0.7 --set planner.max_com_reach=" + reach,
                           false);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    std::printf("%s 0.7 m/s commands, max_com_reach %s: footstep error max %.1f mm over %.0f steps\n", kBackend.c_str(), reach,
                1000 * summary_number(g.summary, "position_max_m"), summary_number(g.summary, "steps"));
    EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << reach;
    EXPECT_GE(summary_number(g.summary, "steps"), 12) << reach;
    if (std::string(reach) == "0") {
      EXPECT_GT(summary_number(g.summary, "position_max_m"), 0.02);  // what the lowering is for
    } else {
      EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02);
      EXPECT_GT(summary_number(g.summary, "com_lowered_m"), 0.01);
    }
  }
  // The shipped tour (at most 0.35 m/s) keeps the standing height.
  GraphRun tour = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "tour_reach_" + kBackend, "--set sim.backend=" + kBackend, false);
  ASSERT_EQ(tour.r.exit_code, 0) << tour.r.err;
  EXPECT_EQ(tour.summary.find("\"com_lowered_m\""), std::string::npos);
  EXPECT_LE(summary_number(tour.summary, "liftoff_reach_m"), 0.91);
}

TEST(STEERING, TallerStairsWithTheSwingFootFreeToPitch) {
  // 16 cm rises (tests/fixtures: the shipped stairs' layout): the trailing foot, lifted 32 cm in one
  // swing, meets its ankle's −1.0 rad limit in the air while its task holds it flat, and lags its
  // height reference (MuJoCo: 4 contact losses; Bullet: its toe hits the next riser and it falls).
  // With the swing task's orientation rows weighted 30 instead of 300 the foot pitches instead.
  const std::string stairs = " --set sim.scene=tests/fixtures/scenes/stairs_16cm.xml"
                             " --set planner.footsteps=tests/fixtures/footsteps/stairs_16cm.xml";
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "stairs16_" + kBackend,
                         "--set sim.backend=" + kBackend + stairs + " --set tasks.w_swing_rot=30", false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_EQ(summary_number(g.summary, "steps_completed"), 11);
  EXPECT_EQ(summary_number(g.summary, "landing_contact_losses_total"), 0);
  GraphRun flat = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "stairs16_default_" + kBackend,
                            "--set sim.backend=" + kBackend + stairs, false);
  ASSERT_EQ(flat.r.exit_code, 0) << flat.r.err;
  std::printf("%s 16 cm stairs: w_swing_rot 30: %g losses; default: success %s, %g losses\n", kBackend.c_str(),
              summary_number(g.summary, "landing_contact_losses_total"),
              flat.summary.find("\"success\": true") != std::string::npos ? "yes" : "no",
              summary_number(flat.summary, "landing_contact_losses_total"));
}

TEST(STEERING, StairsUpAndDownWithAndWithoutTheCompensator) {
  // configs/scenes/stairs.xml (4 x 12 cm up, a landing, 4 down), known: the plan carries the
  // treads' heights, the CoM keeps its height above them.
  for (const char* graph : {"walk_impedance", "walk_qp_only"}) {
    GraphRun g = run_graph(kRoot, kHost, std::string("configs/graphs/") + graph + ".xml", std::string("stairs_") + graph + kBackend,
                           "--set sim.backend=" + kBackend +
                               " --set sim.scene=configs/scenes/stairs.xml --set planner.footsteps=configs/footsteps/stairs.xml",
                           true);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << graph;
    EXPECT_EQ(summary_number(g.summary, "steps_completed"), 11) << graph;
    EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02) << graph;
    EXPECT_LE(summary_number(g.summary, "landing_peak_over_weight_max"), 2.0) << graph;
    // Every tread's landing is in the summary's landings.
    size_t landings = 0;
    for (size_t p = g.summary.find("\"contact_time_s\": "); p != std::string::npos; p = g.summary.find("\"contact_time_s\": ", p + 1))
      ++landings;
    EXPECT_EQ(landings, 11u) << graph;
    // The CoM reference climbs the 48 cm with the treads and comes down again (from where the
    // standing soles are: 17 µm into the ground, the contact's give, below the plan's z = 0).
    const Columns c = read_csv((g.log / "planner.com_ref.csv").string());
    const auto& z = c.at("com_z");
    const double top = *std::max_element(z.begin(), z.end());
    EXPECT_NEAR(top - z.front(), 0.48, 1e-4) << graph;
    EXPECT_NEAR(z.back() - z.front(), 0.0, 1e-4) << graph;
    std::printf("%s %s stairs: footstep error max %.1f mm, peak %.2f x weight, %g contact losses, slip %.1f mm\n",
                kBackend.c_str(), graph, 1000 * summary_number(g.summary, "position_max_m"),
                summary_number(g.summary, "landing_peak_over_weight_max"),
                summary_number(g.summary, "landing_contact_losses_total"), 1000 * summary_number(g.summary, "landing_slip_max_m"));
  }
}

TEST(STEERING, WalksAVelocityCommandTimeline) {
  // configs/graphs/walk_command.xml: footsteps made online from configs/commands/tour.xml
  // (forward 0.25 m/s, a walking turn of 20°/s at 0.15 m/s, side steps of 0.1 m/s, stop). The
  // planner samples the command at each footstep: footstep 0 takes the command at t = 0,
  // footstep j > 0 the one at the start of step j − 1 (t = 1 + 0.7 (j − 1) s); the ideal path is
  // those samples integrated, step by step, until the first that says stop.
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "command_" + kBackend,
                         "--set sim.backend=" + kBackend, false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_EQ(summary_number(g.summary, "steps_completed"), summary_number(g.summary, "steps_planned"));
  EXPECT_EQ(summary_number(g.summary, "walk_commands_limited"), 0);
  EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02);
  EXPECT_LE(summary_number(g.summary, "yaw_max_deg"), 3.0);
  struct Cmd {
    double t, vx, vy, w;
    bool walk;
  };
  const Cmd tour[] = {{0, 0.25, 0, 0, true}, {4, 0.15, 0, 20 * M_PI / 180, true}, {8, 0, 0.1, 0, true}, {11, 0, 0, 0, false}};
  auto at = [&](double t) {
    Cmd c = tour[0];
    for (const Cmd& e : tour)
      if (e.t <= t + 1e-9) c = e;
    return c;
  };
  const double T = 0.7;
  MidPath path;
  int steps = 0;
  for (int j = 0;; ++j) {
    const Cmd c = at(j == 0 ? 0.0 : 1.0 + T * (j - 1));
    if (!c.walk) break;
    path.step(c.vx, c.vy, c.w, T);
    ++steps;
  }
  const double x = path.x, y = path.y, th = path.th;
  EXPECT_NEAR(summary_number(g.summary, "planned_final_heading_deg"), th * 180 / M_PI, 1e-6);
  EXPECT_NEAR(wrap_deg(summary_number(g.summary, "base_final_yaw_deg") - th * 180 / M_PI), 0, 5.0);
  // The pelvis stands 1.6 cm behind the CoM, which ends over the feet's mid-point.
  EXPECT_NEAR(summary_number(g.summary, "base_final_pos", 0), x, 0.05);
  EXPECT_NEAR(summary_number(g.summary, "base_final_pos", 1), y, 0.05);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(summary_number(g.summary, "base_final_pos", i), summary_number(g.summary, "planned_final_base_pos", i), 0.05);
  std::printf("%s commands: %d walking steps, ideal end (%.3f, %.3f) %.1f°; base (%.3f, %.3f) %.1f°\n", kBackend.c_str(),
              steps, x, y, th * 180 / M_PI, summary_number(g.summary, "base_final_pos", 0),
              summary_number(g.summary, "base_final_pos", 1), summary_number(g.summary, "base_final_yaw_deg"));
}

TEST(STEERING, WalksAgainAfterAStop) {
  // tests/fixtures/commands/restart.xml: forward at 0.2 m/s, stop at 2.5 s, stand, walk again at
  // 7 s (0.15 m/s turning 15°/s to the left), stop at 10.5 s (the last stop ends the run). The
  // second walk's first footstep takes the command at 7 s; the robot stands a preview horizon
  // (1.6 s) longer, shifts its weight over a double support (0.14 s) and lifts its foot at
  // 8.74 s; its footstep j > 0 takes the command at 8.74 + 0.7 (j − 1) s. The ideal path goes on
  // from where the first walk closed.
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "restart_" + kBackend,
                         "--set sim.backend=" + kBackend + " --set commands.file=tests/fixtures/commands/restart.xml", true);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_THAT(g.summary, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_EQ(summary_number(g.summary, "walk_restarts"), 1);
  EXPECT_EQ(summary_number(g.summary, "steps_completed"), summary_number(g.summary, "steps_planned"));
  EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02);
  EXPECT_LE(summary_number(g.summary, "yaw_max_deg"), 3.0);
  EXPECT_EQ(summary_number(g.summary, "landing_contact_losses_total"), 0);
  const double T = 0.7;
  MidPath path;
  auto walk = [&](const std::vector<double>& samples, double vx, double w, double stop_at) {
    for (double t : samples) {
      if (t >= stop_at) break;
      path.step(vx, 0, w, T);
    }
  };
  std::vector<double> first{0.0}, second{7.0};
  for (int j = 1; j < 20; ++j) {
    first.push_back(1.0 + T * (j - 1));
    second.push_back(8.74 + T * (j - 1));
  }
  walk(first, 0.2, 0, 2.5);
  walk(second, 0.15, 15 * M_PI / 180, 10.5);
  const double x = path.x, y = path.y, th = path.th;
  EXPECT_NEAR(summary_number(g.summary, "planned_final_heading_deg"), th * 180 / M_PI, 1e-6);
  EXPECT_NEAR(wrap_deg(summary_number(g.summary, "base_final_yaw_deg") - th * 180 / M_PI), 0, 5.0);
  EXPECT_NEAR(summary_number(g.summary, "base_final_pos", 0), x, 0.05);
  EXPECT_NEAR(summary_number(g.summary, "base_final_pos", 1), y, 0.05);
  // Standing between the walks: both feet in support; at the restart the CoM at rest over the
  // feet (the ZMP reference).
  const Columns sup = read_csv((g.log / "planner.support.csv").string());
  const Columns st = read_csv((g.log / "tasks.status.csv").string());
  const Columns ref = read_csv((g.log / "planner.com_ref.csv").string());
  const std::vector<double>& time = sup.at("time");
  size_t i5 = 0, i7 = 0;
  while (time[i5] < 5.0) ++i5;
  while (time[i7] < 7.0) ++i7;
  for (size_t i = i5; i < i7; ++i) ASSERT_EQ(sup.at("left_support")[i] + sup.at("right_support")[i], 2) << time[i];
  for (const char* c : {"x", "y"}) {
    EXPECT_LT(std::fabs(st.at(std::string("com_") + c)[i7] - ref.at(std::string("zmp_") + c)[i7 - 1]), 0.002) << c;
    EXPECT_LT(std::fabs(st.at(std::string("com_v") + c)[i7]), 0.002) << c;
  }
  // The second walk's first single support.
  size_t lift = i7;
  while (lift < time.size() && sup.at("left_support")[lift] + sup.at("right_support")[lift] == 2) ++lift;
  ASSERT_LT(lift, time.size());
  EXPECT_NEAR(time[lift], 8.74, 0.002);
  // The CoM reference starts smoothly: the preview sees the weight shift a horizon ahead. (With
  // the shift inside the horizon its acceleration steps by 0.3-10 m/s² in a tick; with the
  // first walk's pre-roll its position steps by 11 mm, and in Bullet the far foot lifts.)
  double jump = 0, pos_jump = 0;
  for (size_t i = i7 - 100; i < lift + 500; ++i)
    for (const char* a : {"x", "y"}) {
      const std::vector<double>& acc = ref.at(std::string("acc_") + a);
      const std::vector<double>& pos = ref.at(std::string("com_") + a);
      jump = std::max(jump, std::fabs(acc[i + 1] - acc[i]));
      pos_jump = std::max(pos_jump, std::fabs(pos[i + 1] - pos[i]));
    }
  EXPECT_LT(jump, 0.05);
  EXPECT_LT(pos_jump, 0.0005);
  std::printf("%s restart: ideal end (%.3f, %.3f) %.1f°; base (%.3f, %.3f) %.1f°; CoM acceleration step %.3f m/s²\n",
              kBackend.c_str(), x, y, th * 180 / M_PI, summary_number(g.summary, "base_final_pos", 0),
              summary_number(g.summary, "base_final_pos", 1), summary_number(g.summary, "base_final_yaw_deg"), jump);
}

#ifndef WBC_TEST_BULLET
TEST(STEERING, APlanThatBreaksARuleIsRefusedBeforeAnythingRuns) {
  const auto dir = temp_dir("bad_plan");
  const std::string plan = (dir / "plan.xml").string();
  write_file(plan, "<footsteps>\n  <step foot=\"left\" x=\"0.33\" y=\"0.09\"/>\n  <step foot=\"right\" x=\"0.33\" y=\"0.2\"/>\n</footsteps>\n");
  const auto summary = dir / "s.json";
  RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_impedance.xml --quiet --summary " +
                            summary.string() + " --log " + (dir / "log").string() + " --set planner.footsteps=" + plan);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set planner.footsteps=" + plan + ": parameter 'planner.footsteps': " + plan +
                       ":3: step 2 (right): the feet cross: the right foot lands 11 cm to the left of the left foot\n");
  EXPECT_FALSE(std::filesystem::exists(summary));
  EXPECT_FALSE(std::filesystem::exists(dir / "log"));
  r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_impedance.xml --quiet --set planner.footsteps=nope.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("footstep file 'nope.xml' not found (looked in"));
}

TEST(STEERING, CommandLimitsAreEnforcedAndBadTimelinesRefused) {
  // 1 m/s asked: the planner walks at planner.max_speed, reached within planner.max_acceleration.
  const auto dir = temp_dir("fast_commands");
  write_file(dir / "fast.xml", "<commands>\n  <walk t=\"0\" vx=\"1.0\"/>\n  <stop t=\"3\"/>\n</commands>\n");
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "fast_command",
                         "--set commands.file=" + (dir / "fast.xml").string() +
                             " --set planner.max_speed=0.3 --set planner.max_acceleration=0.25",
                         false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_GE(summary_number(g.summary, "walk_commands_limited"), 3);
  // Samples at t = 0, 1, 1.7, 2.4 (stop at 3): 0.175, 0.3, 0.3, 0.3 m/s within 0.25 m/s² x 0.7 s
  // steps, then 0.125 and 0 (the stop, braked), each for 0.7 s.
  const double advance = 0.7 * (0.175 + 0.3 + 0.3 + 0.3 + 0.125);
  EXPECT_NEAR(summary_number(g.summary, "base_final_pos", 0), 0.03 + advance, 0.05);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"<commands>\n  <walk t=\"2\" vx=\"0.1\"/>\n  <walk t=\"1\"/>\n</commands>\n",
            ":3: <walk> t = 1 s is not after the entry before (2 s)"},
           {"<commands>\n  <walk t=\"0\" speed=\"0.1\"/>\n</commands>\n",
            ":2: <walk> has no attribute 'speed' (attributes: t, vx, vy, yaw_rate_deg)"},
           {"<commands>\n  <run t=\"0\"/>\n</commands>\n", ":2: unknown element <run> (allowed: walk, stop)"},
           {"<commands>\n  <walk vx=\"0.1\"/>\n</commands>\n", ":2: <walk> needs attribute 't'"},
           {"<commands>\n  <stop t=\"0\" end=\"yes\"/>\n</commands>\n", ":2: <stop> end must be true or false, got 'yes'"},
           {"<commands>\n  <walk t=\"0\" end=\"true\"/>\n</commands>\n",
            ":2: <walk> has no attribute 'end' (attributes: t, vx, vy, yaw_rate_deg)"}}) {
    write_file(dir / "bad.xml", text);
    RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_command.xml --quiet --set commands.file=" +
                              (dir / "bad.xml").string());
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_THAT(r.err, HasSubstr((dir / "bad.xml").string() + message)) << r.err;
  }
  RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/walk_command.xml --quiet --set planner.footsteps=configs/footsteps/turn90.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a footstep file and a connected walk_command exclude each other"));
}

TEST(STEERING, AStopThatDoesNotEndTheRunStandsOnAndAWalkWithoutRoomIsRefused) {
  // <stop end="false"/> as the last entry: the robot closes its feet and stands; the run ends at
  // --duration. An earlier stop with end="true" ends the run there (what follows is not played).
  // A walk after a stop with no room left in the plan is refused.
  const auto dir = temp_dir("stand_on_files");
  write_file(dir / "stand.xml", "<commands>\n  <walk t=\"0\" vx=\"0.2\"/>\n  <stop t=\"1.5\" end=\"false\"/>\n</commands>\n");
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "stand_on",
                         "--set commands.file=" + (dir / "stand.xml").string() + " --duration 9", false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_THAT(g.summary, HasSubstr("\"stop_reason\": null"));  // the duration, not the plan
  EXPECT_NEAR(summary_number(g.summary, "sim_time_s"), 9.0, 1e-9);
  EXPECT_EQ(summary_number(g.summary, "steps_completed"), summary_number(g.summary, "steps_planned"));
  write_file(dir / "end.xml",
             "<commands>\n  <walk t=\"0\" vx=\"0.2\"/>\n  <stop t=\"1.5\" end=\"true\"/>\n  <walk t=\"20\" vx=\"0.2\"/>\n</commands>\n");
  g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "end_early", "--set commands.file=" + (dir / "end.xml").string(), false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_LT(summary_number(g.summary, "sim_time_s"), 8.0);
  EXPECT_EQ(summary_number(g.summary, "walk_restarts"), 0);
  // No room for another walk (planner.max_steps 10: the first took 5, a walk needs the preview's
  // 5 and 2 to close): refused once, the robot stands on and the run ends at the last stop.
  g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "no_room",
                "--set commands.file=tests/fixtures/commands/restart.xml --set planner.max_steps=10", false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_EQ(summary_number(g.summary, "walk_restarts"), 0);
  EXPECT_EQ(summary_number(g.summary, "walk_restarts_refused"), 1);
  EXPECT_EQ(summary_number(g.summary, "steps_completed"), 5);
}

TEST(STEERING, AWalkStartsFromStandingWhenItsFirstCommandComes) {
  // tests/fixtures/commands/delayed_start.xml: standing until t = 2 s, then 0.2 m/s until the stop
  // at 5 s. The plan starts at the first walk (its initial double support from then): footstep 0
  // takes the command at 2 s, footstep j the one at 2 + 1 + 0.7 (j − 1) s.
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "delayed_command",
                         "--set commands.file=tests/fixtures/commands/delayed_start.xml", true);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  int walking = 0;
  for (int j = 0;; ++j) {
    const double t = j == 0 ? 2.0 : 3.0 + 0.7 * (j - 1);
    if (t >= 5.0) break;
    ++walking;
  }
  EXPECT_NEAR(summary_number(g.summary, "base_final_pos", 0), 0.03 - 0.016 + walking * 0.2 * 0.7, 0.05);
  // Before 2 s the planner asks nothing (the task set holds the standing robot).
  const Columns sup = read_csv((g.log / "planner.support.csv").string());
  for (size_t i = 0; i < sup.at("time").size() && sup.at("time")[i] < 2.0; ++i)
    ASSERT_EQ(sup.at("left_support")[i] + sup.at("right_support")[i], 2) << sup.at("time")[i];
  const Columns st = read_csv((g.log / "sim.state.csv").string());
  EXPECT_LT(std::fabs(st.at("base_x")[1990] - st.at("base_x")[0]), 0.005);  // stood still
}

TEST(STEERING, TheFootOnTheSideOfTheFirstMotionStepsFirst) {
  // tests/fixtures/commands/right.xml: side steps to the right, then a turn to the right: the right
  // foot leads (planner.first_foot is left). The turn is sampled at 5 footsteps (t = 3.1 ... 5.9 s):
  // 5 x 0.7 s x −20°/s.
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_command.xml", "right_command",
                         "--set commands.file=tests/fixtures/commands/right.xml", false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_THAT(g.summary, HasSubstr("\"planned_footsteps\": [{\"foot\": \"right\""));
  EXPECT_NEAR(summary_number(g.summary, "planned_final_heading_deg"), -70, 1e-6);
  EXPECT_NEAR(summary_number(g.summary, "base_final_yaw_deg"), -70, 3.0);
  EXPECT_LT(summary_number(g.summary, "base_final_pos", 1), -0.2);  // went right
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(summary_number(g.summary, "base_final_pos", i), summary_number(g.summary, "planned_final_base_pos", i), 0.05);
}

TEST(STEERING, WithoutAPlanFileTheStraightWalkKeepsItsHeading) {
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "steer_straight", "", true);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_EQ(summary_number(g.summary, "planned_final_heading_deg"), 0);
  EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.02);
  const Columns c = read_csv((g.log / "planner.com_ref.csv").string());
  for (const char* k : {"heading", "heading_rate", "heading_acc"})
    EXPECT_EQ(*std::max_element(c.at(k).begin(), c.at(k).end()), 0) << k;
}
#endif

}  // namespace
}  // namespace wbc::test
