// wbc_render on real logs of the real host: videos ffprobe confirms, frames that show the robot, a
// still against a reference image, both backends, two logs side by side, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_util.hpp"

namespace {

using namespace wbc::test;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;
const std::string kRender = WBC_TEST_RENDER;

// A 1.2 s walk over the 4 cm box, logged, per backend (made once).
const fs::path& walk_log(const std::string& backend) {
  static std::map<std::string, fs::path> logs;
  auto it = logs.find(backend);
  if (it != logs.end()) return it->second;
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "render_" + backend,
                         "--set sim.backend=" + backend + " --set sim.scene=configs/scenes/step_obstacle.xml --duration 1.2",
                         true);
  EXPECT_EQ(g.r.exit_code, 0) << g.r.err;
  return logs[backend] = g.log;
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  double lum(int x, int y) const {
    const unsigned char* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
  }
};

// Decoded with ffmpeg (what wrote it), its size from ffprobe.
Image read_png(const fs::path& png) {
  Image im;
  RunResult p = run_command("ffprobe -v error -show_entries stream=width,height -of csv=p=0 " + png.string());
  EXPECT_EQ(p.exit_code, 0) << p.err;
  std::sscanf(p.out.c_str(), "%d,%d", &im.width, &im.height);
  const fs::path raw = temp_dir("render_raw") / "image.rgb";  // never beside the image (a fixture)
  RunResult d = run_command("ffmpeg -v error -y -i " + png.string() + " -f rawvideo -pix_fmt rgb24 " + raw.string());
  EXPECT_EQ(d.exit_code, 0) << d.err;
  const std::string bytes = read_file(raw);
  im.rgb.assign(bytes.begin(), bytes.end());
  EXPECT_EQ(im.rgb.size(), static_cast<size_t>(im.width) * im.height * 3);
  return im;
}

// Fraction of the pixels of columns [x0, x1) brighter than the background (the robot is light
// grey; sky, ground and overlays' text boxes are darker).
double bright_fraction(const Image& im, int x0, int x1, int y0, int y1) {
  int n = 0, bright = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++n) bright += im.lum(x, y) > 110;
  return n ? static_cast<double>(bright) / n : 0;
}

RunResult render(const std::string& args) { return run_command(kRender + " " + args); }

TEST(Render, AVideoHasTheFramesSizeAndDurationAsked) {
  const fs::path dir = temp_dir("render_video");
  const fs::path mp4 = dir / "walk.mp4";
  RunResult r = render(walk_log("mujoco").string() + " -o " + mp4.string() + " --from 0.1 --to 1.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  RunResult p = run_command("ffprobe -v error -count_frames -show_entries stream=codec_name,width,height,nb_read_frames,avg_frame_rate "
                            "-of csv=p=0 " + mp4.string());
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_THAT(p.out, HasSubstr("h264,640,480,30/1,31"));  // 1 s at 30 frames per simulated second, both ends
  RunResult d = run_command("ffprobe -v error -show_entries format=duration -of csv=p=0 " + mp4.string());
  EXPECT_NEAR(std::atof(d.out.c_str()), 31.0 / 30, 0.01);
  // Slow motion: a quarter of the time per video second, four times the frames.
  RunResult s = render(walk_log("mujoco").string() + " -o " + mp4.string() + " --from 0.5 --to 0.7 --speed 0.25 --size 320x240");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  p = run_command("ffprobe -v error -count_frames -show_entries stream=width,height,nb_read_frames -of csv=p=0 " + mp4.string());
  EXPECT_THAT(p.out, HasSubstr("320,240,25"));
  // Slow motion within a window only: 0.1-0.5 s and 0.7-1.1 s at 30 frames per second (12 + 13),
  // 0.5-0.7 s at four times that (24).
  s = render(walk_log("mujoco").string() + " -o " + mp4.string() + " --from 0.1 --to 1.1 --slow 0.5:0.7");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  p = run_command("ffprobe -v error -count_frames -show_entries stream=nb_read_frames -of csv=p=0 " + mp4.string());
  EXPECT_EQ(std::atoi(p.out.c_str()), 49);
  EXPECT_FALSE(fs::exists(mp4.string() + ".partial"));
}

TEST(Render, AStillShowsTheRobotInTheMiddle) {
  const fs::path png = temp_dir("render_still") / "still.png";
  RunResult r = render(walk_log("mujoco").string() + " --still t=0.5 -o " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image im = read_png(png);
  ASSERT_EQ(im.width, 640);
  ASSERT_EQ(im.height, 480);
  // The camera follows the pelvis: the robot fills the middle columns, the sides are background.
  const double middle = bright_fraction(im, 280, 360, 40, 400), side = bright_fraction(im, 0, 120, 40, 400);
  std::printf("bright pixels: middle %.3f, side %.3f\n", middle, side);
  EXPECT_GT(middle, 0.05);
  EXPECT_LT(side, 0.01);
}

TEST(Render, OverlaysShowThePlansFootprints) {
  // The plan's left footprints are translucent blue on the grey ground; without overlays the frame
  // has no blue at all.
  auto blue_pixels = [](const Image& im) {
    int n = 0;
    for (size_t i = 0; i + 2 < im.rgb.size(); i += 3) n += im.rgb[i + 2] > im.rgb[i] + 30 && im.rgb[i + 2] > im.rgb[i + 1] + 20;
    return n;
  };
  const fs::path dir = temp_dir("render_footprints");
  ASSERT_EQ(render(walk_log("mujoco").string() + " --still t=0 --view three-quarter -o " + (dir / "a.png").string()).exit_code, 0);
  ASSERT_EQ(render(walk_log("mujoco").string() + " --still t=0 --view three-quarter --no-overlays -o " +
                   (dir / "b.png").string()).exit_code, 0);
  const int with = blue_pixels(read_png(dir / "a.png")), without = blue_pixels(read_png(dir / "b.png"));
  std::printf("blue pixels: %d with overlays, %d without\n", with, without);
  EXPECT_GT(with, 300);
  EXPECT_EQ(without, 0);
}

TEST(Render, AStillOfAFixedStateMatchesTheReference) {
  // t = 0 is the standing keyframe, whatever the controller: a fixed state. The reference was
  // rendered by this program (tests/fixtures/render/stand_320x240.png); llvmpipe renders the
  // same image to within rounding.
  const fs::path png = temp_dir("render_ref") / "stand.png";
  RunResult r = render(walk_log("mujoco").string() + " --still t=0 --size 320x240 --view three-quarter -o " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image a = read_png(png), b = read_png(kRoot + "/tests/fixtures/render/stand_320x240.png");
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  double sum = 0;
  size_t far = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const int d = std::abs(int(a.rgb[i]) - int(b.rgb[i]));
    sum += d;
    far += d > 40;
  }
  const double mean = sum / a.rgb.size();
  std::printf("mean absolute difference %.3f, %zu values off by more than 40\n", mean, far);
  EXPECT_LT(mean, 1.0);
  EXPECT_LT(far, a.rgb.size() / 200);
}

TEST(Render, ABulletLogAndTwoLogsSideBySide) {
  const fs::path dir = temp_dir("render_bullet");
  RunResult r = render(walk_log("bullet").string() + " --still t=1.0 -o " + (dir / "bullet.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image b = read_png(dir / "bullet.png");
  EXPECT_GT(bright_fraction(b, 280, 360, 40, 400), 0.05);
  r = render(walk_log("mujoco").string() + " --compare " + walk_log("bullet").string() + " --still t=1.0 -o " +
             (dir / "both.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image both = read_png(dir / "both.png");
  ASSERT_EQ(both.width, 1280);
  EXPECT_GT(bright_fraction(both, 280, 360, 40, 400), 0.05);        // MuJoCo on the left
  EXPECT_GT(bright_fraction(both, 640 + 280, 640 + 360, 40, 400), 0.05);  // Bullet on the right
  EXPECT_LT(bright_fraction(both, 640 - 60, 640 + 60, 40, 400), 0.01);   // background between them
}

TEST(Render, BadInputIsOneLineAndNoFile) {
  const fs::path dir = temp_dir("render_bad");
  const fs::path good = walk_log("mujoco");
  auto one_line = [](const RunResult& r) { return std::count(r.err.begin(), r.err.end(), '\n') == 1; };
  // A log with a column missing.
  fs::copy(good, dir / "cut");
  {
    std::string csv = read_file(dir / "cut/sim.state.csv");
    const auto at = csv.find(",q7,");
    ASSERT_NE(at, std::string::npos);
    csv.replace(at, 4, ",qx,");
    std::ofstream(dir / "cut/sim.state.csv") << csv;
  }
  RunResult r = render((dir / "cut").string() + " -o " + (dir / "a.mp4").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("sim.state.csv: no column 'q7'"));
  EXPECT_TRUE(one_line(r)) << r.err;
  // A log of another robot (more joints than the robot the summary names).
  fs::copy(good, dir / "other");
  {
    std::string csv = read_file(dir / "other/sim.state.csv");
    std::istringstream in(csv);
    std::string line, out;
    for (bool header = true; std::getline(in, line); header = false) out += line + (header ? ",q22\n" : ",0\n");
    std::ofstream(dir / "other/sim.state.csv") << out;
  }
  r = render((dir / "other").string() + " -o " + (dir / "b.mp4").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a log of another robot"));
  // A log without a simulator (a distributed controller's): no world in its summary.
  fs::create_directories(dir / "ctrl");
  std::ofstream(dir / "ctrl/summary.json") << "{\"graph\": \"x.xml\"}\n";
  r = render((dir / "ctrl").string() + " -o " + (dir / "c.mp4").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a simulator's log"));
  // Logs a failed write left unfinished (.partial).
  fs::copy(good, dir / "partial");
  fs::rename(dir / "partial/sim.state.csv", dir / "partial/sim.state.csv.partial");
  r = render((dir / "partial").string() + " -o " + (dir / "h.mp4").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("only its .partial is there"));
  // No log directory; options out of range.
  r = render((dir / "none").string() + " -o " + (dir / "d.mp4").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is not a directory"));
  r = render(good.string() + " -o " + (dir / "e.mp4").string() + " --size 641x480");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--size"));
  r = render(good.string() + " --still t=99 -o " + (dir / "f.png").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the log ends at"));
  // No OpenGL (no EGL vendor): one line, exit 1.
  r = run_command("__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json " + kRender + " " + good.string() +
                  " --still t=0.1 -o " + (dir / "g.png").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no OpenGL"));
  EXPECT_TRUE(one_line(r)) << r.err;
  for (const char* f : {"a.mp4", "b.mp4", "c.mp4", "d.mp4", "e.mp4", "f.png", "g.png", "h.mp4"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

TEST(Viewer, ShowsTheRunLiveUnderXvfb) {
  // wbc_host --viewer in a virtual X server: screenshots of the screen from 2 s into a 5 s
  // real-time run, every 0.5 s (under the full suite's load the window can take longer than 2 s to
  // come up: one screenshot at 2 s came out black once), show the robot in the window; the run
  // ends as usual, its summary counts the frames.
  const fs::path dir = temp_dir("viewer_xvfb");
  const fs::path summary = dir / "s.json";
  RunResult r = run_command("cd " + kRoot + " && xvfb-run -a -s '-screen 0 1024x768x24' sh -c '" + kHost +
                            " configs/graphs/walk_impedance.xml --viewer --quiet --duration 5 --summary " + summary.string() +
                            " & sleep 2; for i in 1 2 3 4; do ffmpeg -v error -f x11grab -video_size 1024x768 -i \"$DISPLAY\" "
                            "-frames:v 1 -y " + (dir / "shot").string() + "$i.png; sleep 0.5; done; wait'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = read_file(summary);
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": null"));  // the duration ended it
  EXPECT_GT(summary_number(s, "viewer_frames"), 50);      // ~28 a second
  EXPECT_NEAR(summary_number(s, "realtime_factor"), 1.0, 0.05);  // paced to real time by default
  // The screenshot in which the robot's part of the window is brightest (an early one may show no
  // window yet); every check below is on that one.
  Image im;
  double best = -1;
  for (int i = 1; i <= 4; ++i) {
    const fs::path shot = dir / ("shot" + std::to_string(i) + ".png");
    ASSERT_TRUE(fs::exists(shot)) << shot;
    Image one = read_png(shot);
    const double b = bright_fraction(one, 440, 520, 150, 600);
    if (b > best) best = b, im = std::move(one);
  }
  ASSERT_EQ(im.width, 1024);
  EXPECT_GT(bright_fraction(im, 440, 520, 150, 600), 0.05);  // the robot, in the middle of the window
  EXPECT_LT(bright_fraction(im, 0, 120, 200, 600), 0.01);
  int blue = 0;  // the plan's left footprints (wbc_host wires the planner's footsteps to the viewer)
  for (size_t i = 0; i + 2 < im.rgb.size(); i += 3) blue += im.rgb[i + 2] > im.rgb[i] + 30 && im.rgb[i + 2] > im.rgb[i + 1] + 20;
  EXPECT_GT(blue, 300);
}

TEST(Viewer, FootprintsOfFootstepsMadeOnlineFollowThePlan) {
  // walk_command.xml makes its footsteps at each step start (the tour: 18 footsteps): the window
  // takes them each time they change, not only those of the start (none: it stands until the
  // first command).
  const fs::path summary = temp_dir("viewer_online") / "s.json";
  RunResult r = run_command("cd " + kRoot + " && xvfb-run -a " + kHost +
                            " configs/graphs/walk_command.xml --viewer --set viewer.pace=0 --quiet --summary " + summary.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = read_file(summary);
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_GE(summary_number(s, "viewer_footstep_updates"), 15);
  r = run_command("cd " + kRoot + " && xvfb-run -a " + kHost +
                  " configs/graphs/walk_impedance.xml --viewer --set viewer.pace=0 --quiet --duration 2 --summary " + summary.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(summary_number(read_file(summary), "viewer_footstep_updates"), 1);  // a fixed plan: once
}

TEST(Viewer, APauseInADistributedRunHoldsItsControllerToo) {
  // dist_sim.xml with the window, dist_controller.xml with a 300 ms dds.timeout_ms; 1.5 s after
  // the window opens, space pauses it for 1.2 s, space again resumes it. The simulator process tells its
  // controller that the run is held (it then waits without a timeout): the walk ends as planned,
  // on the trajectory of the in-process run, and the pacing does not race to catch up the pause.
  const fs::path dir = temp_dir("viewer_pause");
  GraphRun in = run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", "viewer_pause_inproc",
                          "--set planner.steps=2", true);
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  const std::string sim = kHost + " configs/graphs/dist_sim.xml --viewer --quiet --set dds.domain=92 --log " +
                          (dir / "log").string() + " --summary " + (dir / "sim.json").string() + " 2> " +
                          (dir / "sim.txt").string();
  const std::string ctrl = kHost + " configs/graphs/dist_controller.xml --quiet --set dds.domain=92 --set dds.timeout_ms=300 " +
                           "--set planner.steps=2 --summary " + (dir / "ctrl.json").string() + " 2> " +
                           (dir / "ctrl.txt").string();
  RunResult r = run_command("cd " + kRoot + " && xvfb-run -a sh -c '" + sim + " & S=$!; " + ctrl +
                            " & C=$!; W=$(xdotool search --sync --onlyvisible --name \"wbc_host --viewer\" | head -1); "
                            "sleep 1.5; xdotool windowfocus --sync $W key space; sleep 1.2; xdotool key space; "
                            "wait $S; s=$?; wait $C; c=$?; echo \"rc $s $c\"'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("rc 0 0")) << read_file(dir / "sim.txt") << read_file(dir / "ctrl.txt");
  const std::string ss = read_file(dir / "sim.json"), cs = read_file(dir / "ctrl.json");
  EXPECT_EQ(summary_number(ss, "viewer_pauses"), 1);
  EXPECT_THAT(ss, HasSubstr("\"holds\": 1"));
  EXPECT_THAT(cs, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_THAT(read_file(dir / "sim.txt"), HasSubstr("[dds] held at t="));
  EXPECT_TRUE(read_file(in.log / "sim.state.csv") == read_file(dir / "log" / "sim.state.csv"));
  // 4.4 s of walk at real time and the 1.2 s pause (catching up, it took 4.5 s).
  EXPECT_GT(summary_number(ss, "wall_time_s"), 5.4);
}

TEST(Viewer, ADistributedSimulatorProcessShowsItToo) {
  // dist_sim.xml alone (no controller joins): its window shows the simulator while the DDS link
  // waits, until the join gives up.
  const fs::path summary = temp_dir("viewer_dist") / "s.json";
  RunResult r = run_command("cd " + kRoot + " && xvfb-run -a " + kHost +
                            " configs/graphs/dist_sim.xml --viewer --quiet --set dds.wait_s=1.5 --set dds.domain=91 --summary " +
                            summary.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no controller answered"));
  EXPECT_GT(summary_number(read_file(summary), "viewer_frames"), 10);
}

TEST(Viewer, WithoutADisplayIsOneLineAndNothingRuns) {
  RunResult r = run_command("cd " + kRoot + " && env -u DISPLAY " + kHost + " configs/graphs/walk_impedance.xml --viewer --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("--viewer: no display"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A graph without a simulator (a distributed controller's) has nothing to show.
  r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/dist_controller.xml --viewer --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--viewer: the graph has no Simulator"));
}

}  // namespace
