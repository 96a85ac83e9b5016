// The Simulator component with the MuJoCo backend, in process with the real plugins: standing on
// joint PD, F/T forces against the weight, torque limits, rejected commands, pushes, falls,
// determinism; bad robot and scene files through the real host.
#include "executor/executor.hpp"
#include "friction_reference.hpp"
#include "mujoco_world.hpp"
#include "support/test_util.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"

using namespace wbc;
using namespace wbc::test;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

const std::string kPlugins = WBC_TEST_PLUGIN_DIR;
const std::string kConfigs = WBC_TEST_CONFIG_DIR;
const std::string kFixtures = WBC_TEST_FIXTURE_DIR;
const std::string kHost = WBC_TEST_HOST;

struct SimRun {
  TypeRegistry reg;
  std::unique_ptr<PluginLoader> loader;
  std::unique_ptr<Graph> graph;
  std::unique_ptr<Executor> exec;
  // Builds a graph file with --set style overrides, with the real plugins and the test types.
  explicit SimRun(const std::string& file, const std::vector<std::string>& sets = {}) {
    register_test_types(reg);
    loader = std::make_unique<PluginLoader>(reg);
    loader->load_dir(kPlugins, true);
    GraphSpec spec = load_graph_file(file);
    for (const auto& s : sets) apply_override(spec, s);
    graph = std::make_unique<Graph>(build_graph(spec, reg));
    configure_graph(*graph);
    exec = std::make_unique<Executor>(*graph, ExecutorOptions{});
    exec->start();
  }
  ~SimRun() {
    if (exec) exec->stop();
  }
  const RobotState& state() {
    return *static_cast<const RobotState*>(graph->find("sim")->io.find_port("state")->output_value);
  }
  std::string summary_json() {
    Summary s;
    graph->find("sim")->component->summarize(s);
    return s.to_json();
  }
};

std::string write_graph(const std::string& name, const std::string& body) {
  auto dir = temp_dir("simgraph_" + name);
  write_file(dir / "g.xml", "<graph rate=\"1000\">\n" + body + "</graph>\n");
  return (dir / "g.xml").string();
}

TEST(MujocoSim, PdHoldFootForcesSumToWeightAboveSensors) {
  SimRun r(kConfigs + "/graphs/pd_hold.xml");
  RobotDescription robot = load_robot_description(kConfigs + "/robots/humanoid28.xml");
  const double weight_above = robot.mass_above_ft_sensors() * 9.81;
  r.exec->run(1000);  // 1 s of settling
  ASSERT_EQ(r.exec->stop_reason(), nullptr);
  // Mean over the next 100 ms, and each sample.
  double sum = 0;
  for (int k = 0; k < 100; ++k) {
    r.exec->step();
    const RobotState& s = r.state();
    const double fz = s.foot_wrench[0].force[2] + s.foot_wrench[1].force[2];
    EXPECT_NEAR(fz, weight_above, 0.02 * weight_above) << "t=" << s.time;
    EXPECT_TRUE(s.foot_contact[0] && s.foot_contact[1]);
    sum += fz;
  }
  EXPECT_NEAR(sum / 100, weight_above, 0.02 * weight_above);
  // Symmetric robot, symmetric stance: the feet share the load.
  const RobotState& s = r.state();
  EXPECT_NEAR(s.foot_wrench[0].force[2], s.foot_wrench[1].force[2], 0.01 * weight_above);
  EXPECT_EQ(s.step, 1099u);  // ticks 0 ... 1099
  EXPECT_EQ(s.time, 1.099);
  EXPECT_THAT(r.summary_json(), HasSubstr("\"fell\": false"));
}

TEST(MujocoSim, TorquesAreClampedToTheLimits) {
  std::string g = write_graph("clamp",
      "  <component name=\"sim\" type=\"Simulator\"/>\n"
      "  <component name=\"cmd\" type=\"ConstantTorque\"><param name=\"torque\" value=\"1e4\"/></component>\n"
      "  <connect from=\"sim.state\" to=\"cmd.state\"/>\n"
      "  <connect from=\"cmd.command\" to=\"sim.command\" delay=\"1\"/>\n");
  SimRun r(g);
  r.exec->run(3);
  RobotDescription robot = load_robot_description(kConfigs + "/robots/humanoid28.xml");
  for (int j = 0; j < r.state().nj; ++j) EXPECT_EQ(r.state().tau[j], robot.joints[j].effort_limit);
  EXPECT_EQ(robot.joints[robot.joint_id("left_knee")].effort_limit, 300.0);
  EXPECT_EQ(robot.joints[robot.joint_id("left_ankle_roll")].effort_limit, 150.0);
  EXPECT_EQ(robot.joints[robot.joint_id("trunk_yaw")].effort_limit, 200.0);
  EXPECT_EQ(robot.joints[robot.joint_id("right_elbow")].effort_limit, 60.0);
}

TEST(MujocoSim, MalformedCommandsAreRejected) {
  for (const char* bad : {"<param name=\"nan\" value=\"true\"/>", "<param name=\"joints\" value=\"21\"/>"}) {
    std::string g = write_graph("reject",
        "  <component name=\"sim\" type=\"Simulator\"/>\n"
        "  <component name=\"cmd\" type=\"ConstantTorque\"><param name=\"torque\" value=\"5\"/>" +
            std::string(bad) + "</component>\n"
        "  <connect from=\"sim.state\" to=\"cmd.state\"/>\n"
        "  <connect from=\"cmd.command\" to=\"sim.command\" delay=\"1\"/>\n");
    SimRun r(g);
    r.exec->run(11);
    for (int j = 0; j < r.state().nj; ++j) EXPECT_EQ(r.state().tau[j], 0.0) << bad;
    EXPECT_THAT(r.summary_json(), HasSubstr("\"rejected_commands\": 10")) << bad;
  }
}

TEST(MujocoSim, WithoutTorquesTheRobotFalls) {
  std::string g = write_graph("fall", "  <component name=\"sim\" type=\"Simulator\"/>\n");
  SimRun r(g);
  r.exec->run(5000);
  ASSERT_NE(r.exec->stop_reason(), nullptr);
  EXPECT_STREQ(r.exec->stop_reason(), "fell");
  EXPECT_LT(r.exec->sim_time(), 3.0);
  std::string s = r.summary_json();
  EXPECT_THAT(s, HasSubstr("\"fell\": true"));
  EXPECT_THAT(s, Not(HasSubstr("\"fall_time_s\": null")));
}

TEST(MujocoSim, AFallOnABodyOtherThanAFootSaysWhichBody) {
  // Standing with a bar against the shins (tests/fixtures/scenes/shin_bar.xml): the fall is that
  // contact, and the summary names the body, in both backends.
  for (const char* backend : {"mujoco", "bullet"}) {
    SimRun r(kConfigs + "/graphs/pd_hold.xml",
             {std::string("sim.backend=") + backend, "sim.scene=" + kFixtures + "/scenes/shin_bar.xml"});
    r.exec->run(100);
    const std::string s = r.summary_json();
    EXPECT_THAT(s, HasSubstr("\"fall_cause\": \"a body other than a foot touches the ground\"")) << backend;
    EXPECT_THAT(s, ::testing::ContainsRegex("\"fall_body\": \"(left|right)_shank\"")) << backend << s;
  }
  // A fall of another cause names none.
  SimRun r(write_graph("fall_nobody", "  <component name=\"sim\" type=\"Simulator\"/>\n"));
  r.exec->run(5000);
  EXPECT_THAT(r.summary_json(), HasSubstr("\"fall_cause\": \"pelvis too low\""));
  EXPECT_THAT(r.summary_json(), Not(HasSubstr("fall_body")));
}

TEST(MujocoSim, PushMovesThePelvis) {
  auto x_velocity_after_push = [](const std::vector<std::string>& sets) {
    SimRun r(kConfigs + "/graphs/pd_hold.xml", sets);
    r.exec->run(601);  // the push acts over [0.5, 0.6) s
    return r.state().base_linvel[0];
  };
  const double still = x_velocity_after_push({});
  const double pushed = x_velocity_after_push({"sim.push.force=200,0,0", "sim.push.start=0.5",
                                               "sim.push.duration=0.1"});
  // 200 N for 0.1 s on 57 kg: 0.35 m/s of CoM velocity if the feet did not resist; the pelvis,
  // above the CoM, moves faster.
  EXPECT_GT(pushed - still, 0.2);
  EXPECT_LT(pushed - still, 1.0);
}

TEST(MujocoSim, Deterministic) {
  std::vector<double> first;
  for (int run = 0; run < 2; ++run) {
    SimRun r(kConfigs + "/graphs/pd_hold.xml", {"sim.scene=configs/scenes/step_obstacle.xml"});
    std::vector<double> trace;
    for (int k = 0; k < 500; ++k) {
      r.exec->step();
      const RobotState& s = r.state();
      trace.insert(trace.end(), s.q.begin(), s.q.begin() + s.nj);
      trace.push_back(s.foot_wrench[0].force[2]);
      trace.push_back(s.base_pos[2]);
    }
    if (run == 0) first = trace;
    else EXPECT_TRUE(trace == first) << "bitwise different trajectories";
  }
}

// A distributed simulator prepares the command-independent half of its next step while it waits
// (Simulator::prepare_next_update, MuJoCo's mj_step1): the trajectory is the same, bit for bit.
TEST(MujocoSim, PreparedStepsGiveTheSameTrajectory) {
  std::vector<double> traces[2];
  for (int run = 0; run < 2; ++run) {
    SimRun r(kConfigs + "/graphs/pd_hold.xml", {"sim.scene=configs/scenes/step_obstacle.xml", "sim.push.force=0,60,0",
                                                "sim.push.start=0.1", "sim.push.duration=0.1"});
    Component& sim = *r.graph->find("sim")->component;
    for (int k = 0; k < 400; ++k) {
      r.exec->step();
      if (run == 1 && k % 3 != 2) sim.prepare_next_update();  // not every tick: both ways mix
      if (run == 1 && k % 7 == 0) sim.prepare_next_update();  // twice is once
      const RobotState& s = r.state();
      traces[run].insert(traces[run].end(), s.q.begin(), s.q.begin() + s.nj);
      traces[run].insert(traces[run].end(), s.qd.begin(), s.qd.begin() + s.nj);
      for (int f = 0; f < 2; ++f) {
        traces[run].insert(traces[run].end(), s.foot_wrench[f].force.begin(), s.foot_wrench[f].force.end());
        traces[run].push_back(s.foot_contact[f]);
      }
      traces[run].push_back(s.base_pos[1]);
    }
  }
  ASSERT_EQ(traces[0].size(), traces[1].size());
  EXPECT_TRUE(traces[0] == traces[1]) << "prepared steps changed the trajectory";
}

TEST(SceneFile, BoxGeometryAndOverrides) {
  Scene s = load_scene(kConfigs + "/scenes/step_obstacle.xml");
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(set_box_attribute(s, "obstacle.height", "0.05"), "");
  EXPECT_EQ(set_box_attribute(s, "obstacle.tilt_x_deg", "20"), "");
  BoxSolid b = box_solid(s.boxes[0]);
  // The top face centre stays at (x, y, height); its normal is tilted 20° about x.
  Eigen::Vector3d top = b.centre + b.rotation * Eigen::Vector3d(0, 0, b.half_size.z());
  EXPECT_NEAR(top.z(), 0.05, 1e-12);
  EXPECT_NEAR(top.x(), s.boxes[0].x, 1e-12);
  EXPECT_NEAR(std::acos(b.rotation(2, 2)) * 180 / M_PI, 20.0, 1e-9);
  EXPECT_NEAR(b.rotation(1, 2), -std::sin(20 * M_PI / 180), 1e-12);  // top normal leans to -y
  EXPECT_THAT(set_box_attribute(s, "wall.height", "1"), HasSubstr("has no box 'wall' (boxes: obstacle)"));
  EXPECT_THAT(set_box_attribute(s, "obstacle.colour", "1"), HasSubstr("box 'obstacle' has no attribute 'colour'"));
  EXPECT_THAT(set_box_attribute(s, "obstacle.size_x", "-0.1"), HasSubstr("out of range"));
}

// A sole contact's dynamics are the robot file's: MuJoCo would average the sole's solref with the
// world geom's default (20 ms) unless the world geoms give way (solmix 0).
TEST(MujocoWorld, SoleContactsHaveTheRobotFilesSolref) {
  RobotDescription robot = load_robot_description(kConfigs + "/robots/humanoid28.xml");
  Scene scene = load_scene(kConfigs + "/scenes/step_obstacle.xml");
  mjModel* m = load_mujoco_world(robot, scene, 0.0005, 1.0);
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "stand"));
  d->qpos[2] -= 0.002;  // soles 2 mm into the ground: all eight corners in contact
  mj_forward(m, d);
  const int sole = mj_name2id(m, mjOBJ_GEOM, "right_sole_bl");
  ASSERT_GE(sole, 0);
  ASSERT_NEAR(m->geom_solref[2 * sole], 0.0125, 1e-15);  // the robot file's
  int soles = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int g = m->geom_bodyid[c.geom1] == 0 ? c.geom2 : c.geom1;
    if (m->geom_bodyid[g] == 0) continue;
    ++soles;
    EXPECT_EQ(c.solref[0], m->geom_solref[2 * g]) << mj_id2name(m, mjOBJ_GEOM, g);
    EXPECT_EQ(c.solref[1], m->geom_solref[2 * g + 1]);
    for (int k = 0; k < mjNIMP; ++k) EXPECT_EQ(c.solimp[k], m->geom_solimp[mjNIMP * g + k]);
  }
  EXPECT_EQ(soles, 8);
  mj_deleteData(d);
  mj_deleteModel(m);
}

// A 10 kg box on four sphere corners (the soles' contact: solref 12.5 ms, elliptic cones) landing
// at 0.7 m/s down and 0.1 m/s forward: how far it creeps forward while its friction, well inside
// the cone, stops it, stepped as the backend steps (mj_step1, the friction reference, mj_step2).
std::string sliding_box_xml(const std::string& option, const std::string& custom) {
  return "<mujoco>\n  <option timestep=\"0.0005\" " + option + "/>\n" + custom +
         "  <worldbody>\n    <geom type=\"plane\" size=\"5 5 0.1\" solmix=\"0\"/>\n    <body pos=\"0 0 0.0205\">\n"
         "      <freejoint/>\n      <geom type=\"box\" size=\"0.1 0.05 0.01\" mass=\"10\" contype=\"0\" conaffinity=\"0\"/>\n"
         "      <geom type=\"sphere\" size=\"0.01\" pos=\"-0.1 0.05 -0.01\" solref=\"0.0125 1\" mass=\"0.001\"/>\n"
         "      <geom type=\"sphere\" size=\"0.01\" pos=\"-0.1 -0.05 -0.01\" solref=\"0.0125 1\" mass=\"0.001\"/>\n"
         "      <geom type=\"sphere\" size=\"0.01\" pos=\"0.1 0.05 -0.01\" solref=\"0.0125 1\" mass=\"0.001\"/>\n"
         "      <geom type=\"sphere\" size=\"0.01\" pos=\"0.1 -0.05 -0.01\" solref=\"0.0125 1\" mass=\"0.001\"/>\n"
         "    </body>\n  </worldbody>\n</mujoco>\n";
}
struct Creep {
  double x = 0, vx_10ms = 0;
};
Creep box_creep(const std::string& xml_path, double friction_timeconst) {
  char err[1000] = {0};
  mjModel* m = mj_loadXML(xml_path.c_str(), nullptr, err, sizeof err);
  EXPECT_NE(m, nullptr) << err;
  if (!m) return {};
  mjData* d = mj_makeData(m);
  d->qvel[0] = 0.1;
  d->qvel[2] = -0.7;
  Creep c;
  for (int i = 0; i < 100; ++i) {  // 50 ms
    mj_step1(m, d);
    if (friction_timeconst > 0) apply_friction_time_constant(m, d, friction_timeconst);
    mj_step2(m, d);
    if (i == 19) c.vx_10ms = d->qvel[0];
  }
  c.x = d->qpos[0];
  mj_deleteData(d);
  mj_deleteModel(m);
  return c;
}

TEST(MujocoWorld, AFrictionTimeConstantOfItsOwnStopsTheCreepSooner) {
  const auto dir = temp_dir("friction_reference");
  const std::string elliptic = "integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\"";
  write_file(dir / "box.xml", sliding_box_xml(elliptic, ""));
  const Creep plain = box_creep((dir / "box.xml").string(), 0);
  const Creep same = box_creep((dir / "box.xml").string(), 0.0125);  // the contacts' own: a scale of exactly 1
  const Creep half = box_creep((dir / "box.xml").string(), 0.00625);
  std::printf("creep: %.3f mm (friction at the contact's 12.5 ms), %.3f mm at 6.25 ms; vx after 10 ms %.4f / %.4f m/s\n",
              1000 * plain.x, 1000 * half.x, plain.vx_10ms, half.vx_10ms);
  EXPECT_EQ(same.x, plain.x);
  EXPECT_GT(plain.x, 0.0004);  // the soft contact's tangential give: ~τ·v
  EXPECT_LT(half.x, 0.6 * plain.x);
  EXPECT_GT(half.x, 0.3 * plain.x);  // still a time constant, not a lock
  EXPECT_LT(std::fabs(half.vx_10ms), 0.5 * std::fabs(plain.vx_10ms));
  // The declaration: none is 0; a time constant not above 0, pyramidal cones or RK4 are refused,
  // naming the robot file.
  char err[1000] = {0};
  auto declared = [&](const std::string& option, const std::string& data) {
    write_file(dir / "decl.xml", sliding_box_xml(option, data.empty() ? "" : "  <custom><numeric name=\"solreffriction\" data=\"" + data + "\"/></custom>\n"));
    mjModel* m = mj_loadXML((dir / "decl.xml").string().c_str(), nullptr, err, sizeof err);
    EXPECT_NE(m, nullptr) << err;
    std::string what;
    try {
      what = std::to_string(friction_time_constant(m, "ROBOT.xml"));
    } catch (const ConfigError& e) {
      what = e.what();
    }
    mj_deleteModel(m);
    return what;
  };
  EXPECT_EQ(declared(elliptic, ""), "0.000000");
  EXPECT_EQ(declared(elliptic, "0.004 1"), "0.004000");
  EXPECT_THAT(declared(elliptic, "0 1"), HasSubstr("robot file 'ROBOT.xml': numeric 'solreffriction' needs a time constant above 0"));
  EXPECT_THAT(declared("integrator=\"Euler\" cone=\"pyramidal\"", "0.004 1"), HasSubstr("needs cone=\"elliptic\""));
  EXPECT_THAT(declared("integrator=\"RK4\" cone=\"elliptic\"", "0.004 1"), HasSubstr("needs the Euler integrator"));
  std::filesystem::remove_all(dir);
}

TEST(SceneFile, GroundBelowZeroMakesAPit) {
  Scene s = load_scene(kConfigs + "/scenes/step_down.xml");
  EXPECT_DOUBLE_EQ(s.ground_z, -0.02);
  ASSERT_EQ(s.boxes.size(), 4u);
  EXPECT_EQ(set_box_attribute(s, "ground_z", "-0.1"), "");
  EXPECT_DOUBLE_EQ(s.ground_z, -0.1);
  for (const auto& box : s.boxes) {
    // Platforms keep their tops at 0 and reach down past the lowered ground.
    BoxSolid b = box_solid(box, s.ground_z);
    EXPECT_NEAR(b.centre.z() + b.half_size.z(), 0.0, 1e-12) << box.name;
    EXPECT_LT(b.centre.z() - b.half_size.z(), s.ground_z - 0.1) << box.name;
  }
  EXPECT_THAT(set_box_attribute(s, "ground_z", "0.1"), HasSubstr("scene ground_z = 0.1 is out of range"));
  EXPECT_THAT(set_box_attribute(s, "ground_z", "deep"), HasSubstr("scene ground_z expects a number"));
  EXPECT_THAT(set_box_attribute(s, "height", "1"), HasSubstr("expects scene.BOX.ATTRIBUTE or scene.ground_z"));
}

// Bad robot and scene files, through the real host: exit 2, one line naming file:line.
RunResult host_run(const std::string& args) {
  return run_command("cd " + kConfigs + "/.. && " + kHost + " configs/graphs/pd_hold.xml --quiet --duration 0.01 " + args);
}

TEST(MujocoSimHost, SceneErrors) {
  RunResult r = host_run("--set sim.scene=" + kFixtures + "/scenes/negative_size.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set sim.scene=" + kFixtures + "/scenes/negative_size.xml: parameter 'sim.scene': " +
                       kFixtures + "/scenes/negative_size.xml:3: box 'obstacle' size_x = -0.3 is out of range "
                       "[0.0010, 100.00] (sizes must be positive)\n");
  r = host_run("--set sim.scene=" + kFixtures + "/scenes/unknown_attribute.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown_attribute.xml:2: box 'obstacle' has no attribute 'colour'"));
  r = host_run("--set sim.scene=configs/scenes/step_obstacle.xml --set sim.scene.obstacle.heigth=0.05");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set sim.scene.obstacle.heigth=0.05: parameter 'sim.scene.obstacle.heigth': box "
                   "'obstacle' has no attribute 'heigth' (attributes: x, y, height, size_x, size_y, "
                   "tilt_x_deg, tilt_y_deg)\n");
  r = host_run("--set sim.scene.obstacle.height=0.05");  // flat.xml has no boxes
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("has no box 'obstacle' (boxes: none)"));
  r = host_run("--set sim.scene=configs/scenes/nope.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scene file 'configs/scenes/nope.xml' not found"));
  // No root element (it crashed the host) and malformed XML: one line, file:line, in words.
  r = host_run("--set sim.scene=" + kFixtures + "/scenes/no_root.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "--set sim.scene=" + kFixtures + "/scenes/no_root.xml: parameter 'sim.scene': " + kFixtures +
                       "/scenes/no_root.xml:1: no root element (expected <scene>)\n");
  r = host_run("--set sim.scene=" + kFixtures + "/scenes/malformed.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("/scenes/malformed.xml:2: malformed XML: parsing element"));
  EXPECT_EQ(r.err.find("XML_ERROR"), std::string::npos) << r.err;
}

TEST(MujocoSimHost, RobotsWithImpossibleInertiaAreRefused) {
  // The shipped robot with one value made impossible: MuJoCo reads a NaN as 0 with a warning,
  // takes an infinite mass; the description refuses both (finite, non-negative masses, positive
  // inertia with a mass, the triangle inequality).
  const std::string robot = read_file(kConfigs + "/robots/humanoid28.xml");
  const std::string pelvis = R"(<geom name="pelvis" type="box" size="0.06 0.12 0.06" mass="8"/>)";
  ASSERT_NE(robot.find(pelvis), std::string::npos);
  auto dir = temp_dir("robot_inertia");
  struct Case {
    std::string replacement, message;
  };
  for (const Case& c : {Case{R"(<geom name="pelvis" type="box" size="0.06 0.12 0.06" mass="nan"/>)", "contains a NaN"},
                        Case{R"(<geom name="pelvis" type="box" size="0.06 0.12 0.06" mass="inf"/>)",
                             "body 'pelvis': mass inf (must be finite and >= 0)"}}) {
    std::string text = robot;
    text.replace(text.find(pelvis), pelvis.size(), c.replacement);
    const auto file = dir / "robot.xml";
    write_file(file, text);
    RunResult r = host_run("--set sim.robot=" + file.string());
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("robot file '" + file.string() + "': " + c.message));
  }
  std::filesystem::remove_all(dir);
}

TEST(MujocoSimHost, RobotErrors) {
  RunResult r = host_run("--set sim.robot=" + kFixtures + "/robots/does_not_compile.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(r.err, HasSubstr("does_not_compile.xml:5: MuJoCo: "));
  r = host_run("--set sim.robot=" + kFixtures + "/robots/no_ft_sensor.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing F/T sensor: site 'left_ft' needs a <force> and a <torque> sensor"));
  r = host_run("--set sim.robot=" + kFixtures + "/robots/no_foot.xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing foot body 'right_foot'"));
  // A truncated file: the line where the XML ends, in words (MuJoCo says "XML parse error 15:").
  auto dir = temp_dir("robot_truncated");
  const std::string robot = read_file(kConfigs + "/robots/humanoid28.xml");
  write_file(dir / "cut.xml", robot.substr(0, robot.size() / 2));
  r = host_run("--set sim.robot=" + (dir / "cut.xml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr((dir / "cut.xml").string() + ":"));
  EXPECT_THAT(r.err, HasSubstr(": malformed XML: "));
  EXPECT_EQ(r.err.find("parse error 15"), std::string::npos) << r.err;
  // A friction time constant the backend cannot apply.
  std::string bad = robot;
  const std::string declared = "data=\"0.00625 1\"";
  const size_t at = bad.find(declared);
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, declared.size(), "data=\"-1 1\"");
  write_file(dir / "bad_friction.xml", bad);
  r = host_run("--set sim.robot=" + (dir / "bad_friction.xml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bad_friction.xml': numeric 'solreffriction' needs a time constant above 0"));
  std::filesystem::remove_all(dir);
}

TEST(MujocoSimHost, SummaryKeys) {
  auto dir = temp_dir("sim_summary");
  RunResult r = run_command("cd " + kConfigs + "/.. && " + kHost + " configs/graphs/pd_hold.xml --quiet --duration 0.5 --summary " +
                            (dir / "s.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string s = read_file(dir / "s.json");
  for (const char* key : {"\"backend\": \"mujoco\"", "\"fell\": false", "\"fall_time_s\": null",
                          "\"max_base_tilt_deg\": ", "\"robot_weight_n\": 559.1", "\"peak_foot_force_z_n\": {\"left\": ",
                          "\"base_final_pos\": [", "\"realtime_factor\": ", "\"control_tick_us\": {\"median\": "})
    EXPECT_THAT(s, HasSubstr(key));
  // The simulator is the plant: the controller's tick time excludes it.
  double tick = 0, control = 0;
  ASSERT_EQ(std::sscanf(s.substr(s.find("\"tick_us\"")).c_str(), "\"tick_us\": {\"median\": %lf", &tick), 1);
  ASSERT_EQ(std::sscanf(s.substr(s.find("\"control_tick_us\"")).c_str(), "\"control_tick_us\": {\"median\": %lf", &control), 1);
  EXPECT_GT(tick, 10 * control);
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST(MujocoSimHost, AnInstabilityEndsTheRunNamingTheTime) {
  // A 10²⁰ N push: MuJoCo's acceleration blows up and it would reset the state to the model's
  // and go on from the initial pose (exit 0, a "fall"). The run ends instead, exit 1, with the
  // time and the cause; nothing is written into the working directory (MUJOCO_LOG.TXT).
  auto dir = temp_dir("mujoco_unstable");
  RunResult r = run_command("cd " + dir.string() + " && " + kHost + " " + kConfigs +
                            "/graphs/pd_hold.xml --quiet --duration 0.5 --set sim.stop_on_fall=false "
                            "--set sim.push.force=1e20,0,0 --set sim.push.start=0.2 --set sim.push.duration=0.01 "
                            "--summary s.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("MuJoCo: the simulation became unstable at t = 0.2"));
  EXPECT_THAT(r.err, HasSubstr("s (acceleration not finite or huge at DOF "));
  EXPECT_THAT(read_file(dir / "s.json"), HasSubstr("\"error\": \"component 'sim' (Simulator) failed in update"));
  EXPECT_FALSE(std::filesystem::exists(dir / "MUJOCO_LOG.TXT"));
  std::filesystem::remove_all(dir);
}
