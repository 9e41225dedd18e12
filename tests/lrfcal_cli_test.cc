// The command line as a user meets it: exit codes, the one-line errors, the
// report. Runs the built binary.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

struct CommandRun {
  int exit_code = -1;
  std::string out;
  std::string err;
  double seconds = 0.0;  // wall time
  long max_rss_kb = 0;   // peak resident memory of the command
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string TempDir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/lrfcal_cli_test_XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  return dir;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Runs lrfcal with 'args' (split by the shell), timing it and measuring its
// peak memory (the shell's rusage includes the lrfcal it waited for).
CommandRun RunBinary(const std::string& binary, const std::string& args) {
  const std::string out = TempDir() + "/stdout", err = TempDir() + "/stderr";
  const std::string command = binary + " " + args + " >" + out + " 2>" + err;
  CommandRun run;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  struct rusage usage = {};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid) return run;
  run.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  run.max_rss_kb = usage.ru_maxrss;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

CommandRun Lrfcal(const std::string& args) {
  return RunBinary(LRFCAL_BINARY, args);
}

int Lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

const char* kRoom =
    "x1,y1,x2,y2\n0,0,12,0\n12,0,12,8\n12,8,9,8\n9,8,9,9\n9,9,7,9\n7,9,7,8\n"
    "7,8,0,8\n0,8,0,0\n3,5,5,6.5\n";

TEST(LrfcalCli, SimulateThenCalibrateRecoversThePose) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/scans.csv";
  const std::string report = TempDir() + "/report.json";
  CommandRun sim = Lrfcal("simulate --map=" + map +
                          " --pose=4,3,30 --sweeps=10 --out=" + scans);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  CommandRun cal =
      Lrfcal("calibrate --map=" + map + " --scans=" + scans +
             " --x=4.5 --y=2.6 --theta_deg=24 --truth=4,3,30 --out=" + report);
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  EXPECT_NE(cal.out.find("scenario A"), std::string::npos) << cal.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  // 10 sweeps at sigma 50 mm in a 12 x 8 m room: a few mm.
  EXPECT_NEAR(j["pose"]["x"].get<double>(), 4.0, 0.01);
  EXPECT_NEAR(j["pose"]["y"].get<double>(), 3.0, 0.01);
  EXPECT_NEAR(j["pose"]["theta_deg"].get<double>(), 30.0, 0.1);
  EXPECT_EQ(j["scenario"], "A");
  EXPECT_TRUE(j["converged"].get<bool>());
  for (const char* key :
       {"method", "e_pp_mm", "runtime_s", "iterations", "beams"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

// 10 sweeps of sim180 at 'pose' on 'map' into 'out'.
::testing::AssertionResult Simulated(const std::string& map,
                                     const std::string& pose, int seed,
                                     const std::string& out) {
  const CommandRun sim =
      Lrfcal("simulate --map=" + map + " --pose=" + pose +
             " --sweeps=10 --seed=" + std::to_string(seed) + " --out=" + out);
  if (sim.exit_code == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << sim.err;
}

// lrfcal check: an unmoved sensor has not moved, a moved one has, and a
// report of another map, another model or without a covariance is bad
// input named by its mismatch. It exits 0 whatever it answers.
TEST(LrfcalCli, CheckTellsAMovedSensorFromAnUnmovedOne) {
  const std::string map = WriteTemp("check_room.csv", kRoom);
  const std::string dir = TempDir();
  ASSERT_TRUE(Simulated(map, "4,3,30", 1, dir + "/check_earlier.csv"));
  ASSERT_TRUE(Simulated(map, "4,3,30", 2, dir + "/check_same.csv"));
  ASSERT_TRUE(Simulated(map, "4.03,3,30", 3, dir + "/check_moved.csv"));
  const std::string earlier = dir + "/check_earlier.json";
  const CommandRun cal =
      Lrfcal("calibrate --map=" + map + " --scans=" + dir +
             "/check_earlier.csv --x=4 --y=3 --theta_deg=30 --out=" + earlier);
  ASSERT_EQ(cal.exit_code, 0) << cal.err;

  const std::string report = dir + "/check.json";
  const CommandRun same =
      Lrfcal("check --map=" + map + " --scans=" + dir +
             "/check_same.csv --calibration=" + earlier + " --out=" + report);
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("moved: no"), std::string::npos) << same.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  EXPECT_EQ(j["moved"], "no");
  EXPECT_GT(j["p_value"].get<double>(), 0.01);
  for (const char* key : {"x_mm", "y_mm", "theta_deg", "std"}) {
    EXPECT_TRUE(j["shift"].contains(key)) << key;
  }
  EXPECT_TRUE(j.contains("changed_fraction"));
  EXPECT_EQ(j["fresh"]["status"], "ok");

  const CommandRun moved =
      Lrfcal("check --map=" + map + " --scans=" + dir +
             "/check_moved.csv --calibration=" + earlier + " --out=" + report);
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  const nlohmann::json m = nlohmann::json::parse(ReadAll(report));
  EXPECT_EQ(m["moved"], "yes") << m["reason"];
  EXPECT_NEAR(m["shift"]["x_mm"].get<double>(), 30.0, 5.0);

  // Another map: the same walls, one moved by a centimetre.
  std::string other_walls = kRoom;
  other_walls.replace(other_walls.find("3,5,5,6.5"), 9, "3,5,5,6.51");
  const std::string other = WriteTemp("check_other.csv", other_walls);
  const CommandRun wrong_map =
      Lrfcal("check --map=" + other + " --scans=" + dir +
             "/check_same.csv --calibration=" + earlier);
  EXPECT_EQ(wrong_map.exit_code, 2);
  EXPECT_EQ(Lines(wrong_map.err), 1) << wrong_map.err;
  EXPECT_NE(wrong_map.err.find("whose bytes differ"), std::string::npos)
      << wrong_map.err;
  const CommandRun wrong_model =
      Lrfcal("check --map=" + map + " --scans=" + dir +
             "/check_same.csv --sensor=urg04lx --calibration=" + earlier);
  EXPECT_EQ(wrong_model.exit_code, 2);
  EXPECT_NE(wrong_model.err.find("was calibrated with sensor model 'sim180'"),
            std::string::npos)
      << wrong_model.err;
  nlohmann::json no_covariance = nlohmann::json::parse(ReadAll(earlier));
  no_covariance["covariance"] = nullptr;
  const std::string bare =
      WriteTemp("check_no_covariance.json", no_covariance.dump());
  const CommandRun without = Lrfcal("check --map=" + map + " --scans=" + dir +
                                    "/check_same.csv --calibration=" + bare);
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_EQ(Lines(without.err), 1) << without.err;
  EXPECT_NE(without.err.find("has no covariance"), std::string::npos)
      << without.err;
  // A report damaged by hand is refused in one line, never a crash.
  for (const char* damaged :
       {"{\"pose\": 1, \"inputs\": 3}", "[1, 2]",
        "{\"pose\": {\"x\": \"a\"}, "
        "\"inputs\": {\"sensor\": \"sim180\"}, \"status\": 5}"}) {
    const std::string path = WriteTemp("check_damaged.json", damaged);
    const CommandRun run = Lrfcal("check --map=" + map + " --scans=" + dir +
                                  "/check_same.csv --calibration=" + path);
    EXPECT_EQ(run.exit_code, 2) << damaged << ": " << run.err;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
  }
}

// network --check: each sensor's fresh scans (the config's) against its
// entry of the earlier network report; one bumped, one not.
TEST(LrfcalCli, NetworkCheckFindsTheBumpedSensor) {
  const std::string dir = TempDir() + "/netcheck";
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  const std::string map = dir + "/room.csv";
  std::ofstream(map) << kRoom;
  const std::string config = dir + "/network.yaml";
  std::ofstream(config) << "map: room.csv\nsensors:\n"
                           "  - name: still\n    scans: still.csv\n"
                           "    model: sim180\n"
                           "    guess: {x: 4, y: 3, theta_deg: 30}\n"
                           "  - name: bumped\n    scans: bumped.csv\n"
                           "    model: sim180\n"
                           "    guess: {x: 8, y: 5, theta_deg: 200}\n";
  ASSERT_TRUE(Simulated(map, "4,3,30", 1, dir + "/still.csv"));
  ASSERT_TRUE(Simulated(map, "8,5,200", 2, dir + "/bumped.csv"));
  const CommandRun first =
      Lrfcal("network --config=" + config + " --out=" + dir + "/earlier.json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  // Fresh sweeps: the same pose, and one bumped by 30 mm and 0.5 deg.
  ASSERT_TRUE(Simulated(map, "4,3,30", 3, dir + "/still.csv"));
  ASSERT_TRUE(Simulated(map, "8.03,5,200.5", 4, dir + "/bumped.csv"));
  const CommandRun check =
      Lrfcal("network --config=" + config + " --check=" + dir +
             "/earlier.json --out=" + dir + "/check.json");
  ASSERT_EQ(check.exit_code, 0) << check.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/check.json"));
  ASSERT_EQ(j["sensors"].size(), 2u);
  EXPECT_EQ(j["sensors"][0]["name"], "still");
  EXPECT_EQ(j["sensors"][0]["moved"], "no") << j["sensors"][0]["reason"];
  EXPECT_EQ(j["sensors"][1]["moved"], "yes") << j["sensors"][1]["reason"];
  EXPECT_NEAR(j["sensors"][1]["shift"]["x_mm"].get<double>(), 30.0, 5.0);
  // The check's output may not overwrite the report it reads.
  const CommandRun same =
      Lrfcal("network --config=" + config + " --check=" + dir +
             "/earlier.json --out=" + dir + "/earlier.json");
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_EQ(Lines(same.err), 1) << same.err;
}

// lrfcal audit: a wall drawn 50 mm from where it stands is the one suspect,
// named by its line in the map file, with its offset; the true map has
// none; a network report is audited sensor by sensor; a report of another
// map, and --network with --scans, are bad input in one line.
TEST(LrfcalCli, AuditFindsTheWallDrawnInTheWrongPlace) {
  const std::string dir = TempDir() + "/audit";
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  const std::string map = dir + "/room.csv";
  std::ofstream(map) << kRoom;
  // Line 3 of the file is the right wall (12,0)-(12,8); drawn at x = 12.05.
  std::string shifted_walls = kRoom;
  shifted_walls.replace(shifted_walls.find("0,0,12,0\n12,0,12,8\n12,8,9,8"), 26,
                        "0,0,12.05,0\n12.05,0,12.05,8\n12.05,8,9,8");
  const std::string shifted = dir + "/shifted.csv";
  std::ofstream(shifted) << shifted_walls;
  ASSERT_TRUE(Simulated(map, "4,3,30", 1, dir + "/a.csv"));
  ASSERT_TRUE(Simulated(map, "8,5,20", 2, dir + "/b.csv"));
  auto calibrate = [&](const std::string& on, const std::string& name,
                       const std::string& guess) {
    return Lrfcal("calibrate --map=" + on + " --scans=" + dir + "/" + name +
                  ".csv " + guess + " --out=" + dir + "/" + name + ".json")
        .exit_code;
  };
  ASSERT_LE(calibrate(map, "a", "--x=4 --y=3 --theta_deg=30"), 1);
  const std::string report = dir + "/audit.json";
  const CommandRun clean =
      Lrfcal("audit --map=" + map + " --scans=" + dir +
             "/a.csv --calibration=" + dir + "/a.json --out=" + report);
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  for (const char* key : {"walls", "phantom_walls", "missing_walls"}) {
    EXPECT_TRUE(j[key].is_array()) << key;
  }
  int suspects = 0;
  for (const nlohmann::json& w : j["walls"])
    suspects += w["suspect"].get<bool>();
  EXPECT_EQ(suspects, 0) << clean.out;

  ASSERT_LE(calibrate(shifted, "b", "--x=8 --y=5 --theta_deg=20"), 1);
  const CommandRun audit =
      Lrfcal("audit --map=" + shifted + " --scans=" + dir +
             "/b.csv --calibration=" + dir + "/b.json --out=" + report +
             " --plot=" + dir + "/audit.png");
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  j = nlohmann::json::parse(ReadAll(report));
  std::vector<nlohmann::json> found;
  for (const nlohmann::json& w : j["walls"]) {
    if (w["suspect"].get<bool>()) found.push_back(w);
  }
  ASSERT_GE(found.size(), 1u) << audit.out;
  EXPECT_EQ(found[0]["index"], 3) << found[0].dump();
  // Its normal is -x: the wall stands 50 mm along it. 10 sweeps of sim180
  // on some 60 beams: an offset std of about 3 mm.
  EXPECT_NEAR(found[0]["offset_m"].get<double>(), 0.05,
              4.0 * found[0]["offset_std_m"].get<double>());
  EXPECT_TRUE(std::ifstream(dir + "/audit.png").good());

  const CommandRun other = Lrfcal("audit --map=" + map + " --scans=" + dir +
                                  "/b.csv --calibration=" + dir + "/b.json");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(Lines(other.err), 1) << other.err;
  EXPECT_NE(other.err.find("whose bytes differ"), std::string::npos)
      << other.err;
  const CommandRun both =
      Lrfcal("audit --network=" + report + " --scans=" + dir + "/b.csv");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(Lines(both.err), 1) << both.err;

  const std::string config = dir + "/network.yaml";
  std::ofstream(config) << "map: shifted.csv\nsensors:\n"
                           "  - name: a\n    scans: a.csv\n"
                           "    model: sim180\n"
                           "    guess: {x: 4, y: 3, theta_deg: 30}\n"
                           "  - name: b\n    scans: b.csv\n"
                           "    model: sim180\n"
                           "    guess: {x: 8, y: 5, theta_deg: 20}\n";
  ASSERT_EQ(
      Lrfcal("network --config=" + config + " --out=" + dir + "/network.json")
          .exit_code,
      0);
  const CommandRun network =
      Lrfcal("audit --network=" + dir + "/network.json --out=" + report);
  ASSERT_EQ(network.exit_code, 0) << network.err;
  j = nlohmann::json::parse(ReadAll(report));
  EXPECT_EQ(j["sensors"].size(), 2u) << network.out;
  bool right_wall = false;
  for (const nlohmann::json& w : j["walls"]) {
    right_wall |= w["suspect"].get<bool>() && w["index"] == 3;
  }
  EXPECT_TRUE(right_wall) << network.out;
}

// --estimate=range_bias fits the sensor's range bias with the pose; an
// unbiased sensor's is near zero, within its std. Another word is bad input.
TEST(LrfcalCli, EstimateRangeBiasReportsTheBiasWithItsStd) {
  const std::string map = WriteTemp("bias_room.csv", kRoom);
  const std::string scans = TempDir() + "/bias_scans.csv";
  const std::string report = TempDir() + "/bias_report.json";
  ASSERT_EQ(Lrfcal("simulate --map=" + map +
                   " --pose=4,3,30 --sweeps=20 --out=" + scans)
                .exit_code,
            0);
  const CommandRun cal = Lrfcal("calibrate --map=" + map + " --scans=" + scans +
                                " --x=4 --y=3 --theta_deg=30 "
                                "--estimate=range_bias --out=" +
                                report);
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  ASSERT_TRUE(j.contains("range_model")) << j.dump();
  const nlohmann::json& m = j["range_model"];
  EXPECT_FALSE(m["degenerate"].get<bool>());
  EXPECT_NEAR(m["bias_mm"].get<double>(), 0.0,
              4.0 * m["bias_std_mm"].get<double>());
  EXPECT_TRUE(m.contains("bias_crlb_mm"));
  const CommandRun bad =
      Lrfcal("calibrate --map=" + map + " --scans=" + scans +
             " --x=4 --y=3 --theta_deg=30 --estimate=offset");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--estimate"), std::string::npos) << bad.err;
}

TEST(LrfcalCli, MalformedMapLineIsOneErrorLineAndExit2) {
  const std::string map =
      WriteTemp("bad.csv", "x1,y1,x2,y2\n0,0,1,0\n0,0,one,1\n");
  const std::string scans =
      WriteTemp("s.csv", "scan,angle_deg,range_m\n0,0,1\n");
  CommandRun run = Lrfcal("calibrate --map=" + map + " --scans=" + scans +
                          " --x=0 --y=0 --theta_deg=0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("bad.csv:3:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("'one' is not a number"), std::string::npos)
      << run.err;
}

TEST(LrfcalCli, MissingFileAndIncompleteGuessExit2) {
  const std::string map = WriteTemp("room.csv", kRoom);
  CommandRun missing = Lrfcal(
      "calibrate --map=/nonexistent/map.csv --scans=x --x=0 --y=0 "
      "--theta_deg=0");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/map.csv"), std::string::npos);
  CommandRun partial =
      Lrfcal("calibrate --map=" + map + " --scans=x --x=1 --method=sweep");
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.err.find("'sweep' needs x and y"), std::string::npos)
      << partial.err;
}

TEST(LrfcalCli, BadFlagsExit2) {
  EXPECT_EQ(Lrfcal("calibrate --no_such_flag=1").exit_code, 2);
  EXPECT_EQ(Lrfcal("frobnicate").exit_code, 2);
  CommandRun pose = Lrfcal("simulate --map=m --pose=1,2 --out=o");
  EXPECT_EQ(pose.exit_code, 2);
  EXPECT_NE(pose.err.find("--pose"), std::string::npos) << pose.err;
  // A flag of another command is a mistake, not silently ignored.
  EXPECT_EQ(
      Lrfcal("simulate --map=m --pose=1,2,3 --out=o --loss=huber").exit_code,
      2);
}

TEST(LrfcalCli, AnAmbiguousPoseExits1SayingWhy) {
  // A plain rectangle looks the same from a pose and its point mirror:
  // scenario D finds both, and the pose is not one to use as it is.
  const std::string map =
      WriteTemp("rectangle.csv", "0,0,10,0\n10,0,10,6\n10,6,0,6\n0,6,0,0\n");
  const std::string scans = TempDir() + "/rectangle_scans.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + map + " --pose=3,2,30 --out=" + scans)
                .exit_code,
            0);
  const std::string report = TempDir() + "/rectangle.json";
  const CommandRun run = Lrfcal("calibrate --map=" + map + " --scans=" + scans +
                                " --out=" + report);
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("ambiguous"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("status ambiguous"), std::string::npos) << run.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  EXPECT_EQ(j["status"], "ambiguous");
  EXPECT_FALSE(j["usable"].get<bool>());
  EXPECT_GE(j["candidates"].size(), 2u);
}

TEST(LrfcalCli, AFitThatFailsExits1WithTheReasonAndNoWallsInReachExits2) {
  const std::string room = WriteTemp("room.csv", kRoom);
  const std::string far = WriteTemp("far.csv", "500,500,501,500\n");
  const std::string scans = TempDir() + "/room_scans.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + room + " --pose=4,3,30 --out=" + scans)
                .exit_code,
            0);
  // The guess 3 m in front of the wall, facing away from it: a wall is in
  // view, the beams miss it. A failed fit, exit 1, the scans not blamed.
  CommandRun run = Lrfcal("calibrate --map=" + far + " --scans=" + scans +
                          " --x=500.5 --y=503 --theta_deg=90");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("near a wall"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(scans), std::string::npos) << run.err;
  // One wall and no guess: no search finds a place to start from. Exit 1.
  run = Lrfcal("calibrate --map=" + far + " --scans=" + scans);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("no pose found"), std::string::npos) << run.err;
  // Two walls 400 m apart, the guess between them: no wall is within the
  // sensor's reach. The map is unusable here, exit 2 naming it.
  const std::string apart = WriteTemp("apart.csv", "0,0,1,0\n400,0,401,0\n");
  run = Lrfcal("calibrate --map=" + apart + " --scans=" + scans +
               " --x=200 --y=0 --theta_deg=90");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(apart + ": no mapped wall within"), std::string::npos)
      << run.err;
}

TEST(LrfcalCli, AGuessThatIsNoNumberIsBadInputNamedByItsFlag) {
  const std::string room = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/guess_scans.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + room + " --pose=4,3,30 --out=" + scans)
                .exit_code,
            0);
  for (const std::string theta : {"inf", "nan", "1e308", "-1e308"}) {
    const CommandRun run =
        Lrfcal("calibrate --map=" + room + " --scans=" + scans +
               " --x=4 --y=3 --theta_deg=" + theta);
    EXPECT_EQ(run.exit_code, 2) << theta << ": " << run.err;
    EXPECT_NE(run.err.find("--theta_deg"), std::string::npos) << run.err;
  }
  const CommandRun run =
      Lrfcal("calibrate --map=" + room + " --scans=" + scans +
             " --x=nan --y=3 --theta_deg=30");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--x"), std::string::npos) << run.err;
}

TEST(LrfcalCli, MirroredFlagFindsAnUpsideDownSensor) {
  const std::string room = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/upright_scans.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + room +
                   " --pose=4,3,30 --sweeps=5 --out=" + scans)
                .exit_code,
            0);
  // Upside down: each sweep's ranges in the reverse order of its angles.
  std::ifstream in(scans);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> scan_ids, angles, ranges;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string id, angle, range;
    std::getline(fields, id, ',');
    std::getline(fields, angle, ',');
    std::getline(fields, range, ',');
    scan_ids.push_back(id);
    angles.push_back(angle);
    ranges.push_back(range);
  }
  std::string mirrored = header + "\n";
  for (size_t begin = 0; begin < scan_ids.size();) {
    size_t end = begin;
    while (end < scan_ids.size() && scan_ids[end] == scan_ids[begin]) ++end;
    for (size_t i = begin; i < end; ++i) {
      mirrored += scan_ids[i] + "," + angles[i] + "," +
                  ranges[end - 1 - (i - begin)] + "\n";
    }
    begin = end;
  }
  const std::string upside_down = WriteTemp("upside_down.csv", mirrored);
  CommandRun run =
      Lrfcal("calibrate --map=" + room + " --scans=" + upside_down +
             " --x=4 --y=3 --theta_deg=30 --truth=4,3,30");
  EXPECT_EQ(run.exit_code, 1) << run.out;
  EXPECT_NE(run.out.find("Use --mirrored"), std::string::npos) << run.out;
  const std::string report = TempDir() + "/mirrored.json";
  run = Lrfcal("calibrate --map=" + room + " --scans=" + upside_down +
               " --x=4 --y=3 --theta_deg=30 --mirrored --out=" + report);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  EXPECT_TRUE(j["settings"]["mirrored"].get<bool>());
  EXPECT_NEAR(j["pose"]["x"].get<double>(), 4.0, 0.05) << j["pose"];
  EXPECT_NEAR(j["pose"]["y"].get<double>(), 3.0, 0.05) << j["pose"];
}

TEST(LrfcalCli, FeaturesListsSegmentsAndCorners) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/feature_scans.csv";
  const std::string out = TempDir() + "/features.json";
  ASSERT_EQ(
      Lrfcal("simulate --map=" + map + " --pose=8.3,2.7,140 --out=" + scans)
          .exit_code,
      0);
  CommandRun run = Lrfcal("features --scans=" + scans + " --out=" + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("segment"), std::string::npos) << run.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  // From (8.3, 2.7) facing 140 deg the sensor sees the north and west walls,
  // the notch and the diagonal wall: several segments, and corners.
  EXPECT_GE(j["segments"].size(), 3u);
  EXPECT_GE(j["vertices"].size(), 1u);
  EXPECT_EQ(Lrfcal("features --scans=" + scans + " --preset=bogus").exit_code,
            2);
  // And the vertex method finds the pose from no guess at all.
  CommandRun cal = Lrfcal("calibrate --map=" + map + " --scans=" + scans +
                          " --method=vertex --truth=8.3,2.7,140");
  EXPECT_EQ(cal.exit_code, 0) << cal.err;
  EXPECT_NE(cal.out.find("scenario D, vertex"), std::string::npos) << cal.out;
}

TEST(LrfcalCli, CrlbSaysWhatAPlacementAllows) {
  const std::string room = WriteTemp("room.csv", kRoom);
  CommandRun run =
      Lrfcal("crlb --map=" + room + " --pose=8.3,2.7,140 --sweeps=100");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("100 sweeps"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("DEGENERATE"), std::string::npos) << run.out;
  const std::string corridor =
      WriteTemp("corridor.csv", "-1000,-1,1000,-1\n-1000,1,1000,1\n");
  CommandRun degenerate = Lrfcal("crlb --map=" + corridor + " --pose=0,0,0");
  ASSERT_EQ(degenerate.exit_code, 0) << degenerate.err;
  EXPECT_NE(degenerate.out.find("x unobservable"), std::string::npos)
      << degenerate.out;
  EXPECT_NE(degenerate.out.find("DEGENERATE"), std::string::npos)
      << degenerate.out;
  EXPECT_EQ(Lrfcal("crlb --map=" + corridor + " --pose=5000,5000,0").exit_code,
            2);
}

TEST(LrfcalCli, PlotWritesTheFileAndABadExtensionExits2) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/plot_scans.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + map + " --pose=4,3,30 --out=" + scans)
                .exit_code,
            0);
  const std::string calibrate = "calibrate --map=" + map + " --scans=" + scans +
                                " --x=4.5 --y=2.6 --theta_deg=24";
  const std::string png = TempDir() + "/plot.png";
  CommandRun run = Lrfcal(calibrate + " --plot=" + png);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("plot      " + png), std::string::npos) << run.out;
  EXPECT_EQ(ReadAll(png).rfind("\x89PNG\r\n", 0), 0u);
  const std::string svg = TempDir() + "/plot.svg";
  ASSERT_EQ(Lrfcal(calibrate + " --plot=" + svg).exit_code, 0);
  EXPECT_NE(ReadAll(svg).find("<path"), std::string::npos);

  // A bad extension is found before the calibration runs: no report either.
  const std::string report = TempDir() + "/plot_report.json";
  CommandRun bad = Lrfcal(calibrate + " --out=" + report +
                          " --plot=" + TempDir() + "/p.jpg");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("p.jpg"), std::string::npos) << bad.err;
  EXPECT_TRUE(ReadAll(report).empty());
  CommandRun nowhere = Lrfcal(calibrate + " --plot=/nonexistent/plot.pdf");
  EXPECT_EQ(nowhere.exit_code, 2);
  EXPECT_EQ(Lines(nowhere.err), 1) << nowhere.err;
  EXPECT_NE(nowhere.err.find("/nonexistent/plot.pdf"), std::string::npos)
      << nowhere.err;
  // Only calibrate plots.
  EXPECT_EQ(Lrfcal("simulate --map=" + map + " --pose=4,3,30 --out=" + scans +
                   " --plot=" + png)
                .exit_code,
            2);
}

// The studies are a tool of the clone's, apart from the product: lrfcal
// itself has no experiment command (issue 17).
TEST(LrfcalCli, TheStudiesAreNotACommandOfTheProduct) {
  const CommandRun run = Lrfcal("experiment --name=list");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown command 'experiment'"), std::string::npos)
      << run.err;
}

TEST(LrfcalStudy, WritesItsTablesAndAnUnknownNameExits2) {
  auto study = [](const std::string& args) {
    return RunBinary(LRFCAL_STUDY_BINARY, args);
  };
  const CommandRun list = study("--name=list");
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.out.find("table1"), std::string::npos) << list.out;

  const CommandRun unknown = study("--name=table9");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(Lines(unknown.err), 1) << unknown.err;
  EXPECT_NE(unknown.err.find("--name"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("table1"), std::string::npos) << unknown.err;

  const CommandRun run = study("--name=table1 --trials=1 --out=" + TempDir());
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(ReadAll(TempDir() + "/table1.md").find("**lrfcal**"),
            std::string::npos);
  EXPECT_NE(ReadAll(TempDir() + "/table1.csv").find("map,scenario,trial"),
            std::string::npos);
  EXPECT_EQ(study("--name=table1 --out=/no/such/dir").exit_code, 2);
  EXPECT_EQ(study("--name=table1 stray").exit_code, 2);
  const CommandRun bad_flag = study("--name=table1 --bogus=1");
  EXPECT_EQ(bad_flag.exit_code, 2);
  EXPECT_EQ(Lines(bad_flag.err), 1) << bad_flag.err;
  EXPECT_NE(bad_flag.err.find("--bogus"), std::string::npos) << bad_flag.err;
  EXPECT_EQ(study("--name=table1 --trials=many").exit_code, 2);
}

TEST(LrfcalCli, SkippedWallsAreWarnedOfAndTheRunGoesOn) {
  const std::string map = WriteTemp(
      "skips.csv",
      "0,0,10,0\n10,0,10,0\n0,0,10,0\n10,0,10,8\n10,8,0,8\n0,8,0,0\n");
  const CommandRun run = Lrfcal("crlb --map=" + map + " --pose=5,4,0");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("skips.csv:2: zero-length wall skipped"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("skips.csv:3: duplicate wall skipped"),
            std::string::npos)
      << run.err;
}

TEST(LrfcalCli, HelpListsTheCommandsFlags) {
  CommandRun top = Lrfcal("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("calibrate"), std::string::npos);
  EXPECT_NE(top.out.find("simulate"), std::string::npos);
  CommandRun calibrate = Lrfcal("calibrate --help");
  EXPECT_EQ(calibrate.exit_code, 0);
  for (const char* flag :
       {"--map", "--scans", "--theta_deg", "--loss", "--out"}) {
    EXPECT_NE(calibrate.out.find(flag), std::string::npos) << flag;
  }
}

// Each command's help lists its own flags and no other's (issue 17); a flag
// another command owns is bad input naming it, and the sweep count that
// simulate and crlb once took as --scans says where it went.
TEST(LrfcalCli, ACommandOwnsItsFlags) {
  const CommandRun simulate = Lrfcal("simulate --help");
  EXPECT_EQ(simulate.exit_code, 0);
  EXPECT_NE(simulate.out.find("--sweeps"), std::string::npos);
  EXPECT_NE(simulate.out.find("--seed"), std::string::npos);
  for (const char* other : {"--loss", "--config", "--scans", "--preset"}) {
    EXPECT_EQ(simulate.out.find(std::string(other) + " "), std::string::npos)
        << other;
  }
  const CommandRun calibrate = Lrfcal("calibrate --help");
  for (const char* other : {"--sweeps", "--seed", "--config", "--resume"}) {
    EXPECT_EQ(calibrate.out.find(std::string(other) + " "), std::string::npos)
        << other;
  }

  const CommandRun foreign =
      Lrfcal("crlb --map=m.csv --pose=1,2,3 --loss=none");
  EXPECT_EQ(foreign.exit_code, 2);
  EXPECT_EQ(Lines(foreign.err), 1) << foreign.err;
  EXPECT_NE(foreign.err.find("--loss is not a flag of 'crlb'"),
            std::string::npos)
      << foreign.err;
  const CommandRun old_count =
      Lrfcal("simulate --map=m.csv --pose=1,2,3 --scans=3 --out=s.csv");
  EXPECT_EQ(old_count.exit_code, 2);
  EXPECT_NE(old_count.err.find("the number of sweeps is --sweeps"),
            std::string::npos)
      << old_count.err;
}

// The same room as a DXF drawing (LINEs in millimetres) and a sensor model
// from a YAML file, end to end.
TEST(LrfcalCli, ReadsDxfMapsAndYamlSensorModels) {
  std::string dxf =
      "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n4\n0\nENDSEC\n"
      "0\nSECTION\n2\nENTITIES\n";
  std::istringstream walls(kRoom);
  std::string line;
  std::getline(walls, line);  // header
  while (std::getline(walls, line)) {
    double v[4];
    char comma;
    std::istringstream(line) >> v[0] >> comma >> v[1] >> comma >> v[2] >>
        comma >> v[3];
    dxf += "0\nLINE\n8\nWALLS\n10\n" + std::to_string(v[0] * 1e3) + "\n20\n" +
           std::to_string(v[1] * 1e3) + "\n11\n" + std::to_string(v[2] * 1e3) +
           "\n21\n" + std::to_string(v[3] * 1e3) + "\n";
  }
  dxf += "0\nENDSEC\n0\nEOF\n";
  const std::string map = WriteTemp("room.dxf", dxf);
  const std::string sensor = WriteTemp(
      "lms.yaml",
      "fov_deg: 190\nstd_m: 0.02\nmax_range_m: 30\nmin_range_m: 0.05\n"
      "linear_resolution_m: 0.001\nangular_resolution_deg: 0.5\n");
  const std::string scans = TempDir() + "/lms_scans.csv";
  CommandRun sim = Lrfcal("simulate --map=" + map + " --sensor=" + sensor +
                          " --pose=4,3,30 --sweeps=5 --out=" + scans);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.out.find("381 beams of lms"), std::string::npos) << sim.out;
  CommandRun cal = Lrfcal("calibrate --map=" + map + " --sensor=" + sensor +
                          " --scans=" + scans +
                          " --x=4.5 --y=2.6 --theta_deg=24 --truth=4,3,30");
  EXPECT_EQ(cal.exit_code, 0) << cal.err;

  // A bad sensor model file: exit 2, one line naming the file and line.
  const std::string bad = WriteTemp("bad.yaml", "fov_deg: 190\nstd_m: -1\n");
  CommandRun run =
      Lrfcal("crlb --map=" + map + " --sensor=" + bad + " --pose=4,3,30");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(bad + ":2: std_m: must be in (0, 10]"),
            std::string::npos)
      << run.err;
}

// A drawing in millimetres whose $INSUNITS says metres (a CAD template's
// default): the span warning names --map_units, which then reads it right;
// --dxf_layers selects layers; both are bad input when wrong.
TEST(LrfcalCli, MapUnitsOverridesInsunitsAndDxfLayersSelects) {
  std::string dxf =
      "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n6\n0\nENDSEC\n"
      "0\nSECTION\n2\nENTITIES\n";
  for (const char* wall : {"0 0 12000 0", "12000 0 12000 8000",
                           "12000 8000 0 8000", "0 8000 0 0"}) {
    double v[4];
    std::istringstream(wall) >> v[0] >> v[1] >> v[2] >> v[3];
    dxf += "0\nLINE\n8\nWalls\n10\n" + std::to_string(v[0]) + "\n20\n" +
           std::to_string(v[1]) + "\n11\n" + std::to_string(v[2]) + "\n21\n" +
           std::to_string(v[3]) + "\n";
  }
  dxf += "0\nENDSEC\n0\nEOF\n";
  const std::string map = WriteTemp("mm_as_m.dxf", dxf);
  const std::string out = TempDir() + "/mm_scans.csv";
  CommandRun run = Lrfcal("simulate --map=" + map +
                          " --pose=4000,3000,30 --sweeps=1 --out=" + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("the walls span 1.2e+04 m by 8e+03 m"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("It would span (in): mm 12 m, cm 120 m, in 305 m, ft "
                         "3.66e+03 m. Set them with --map_units"),
            std::string::npos)
      << run.err;

  run = Lrfcal("simulate --map=" + map +
               " --map_units=mm --dxf_layers=WALLS --pose=4,3,30 --sweeps=1 "
               "--out=" +
               out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "lrfcal: warning: " + map +
                         ": the units given (mm) override $INSUNITS 6 (m)\n");

  for (const std::string& bad :
       {std::string("--map_units=yd"), std::string("--dxf_layers=DOORS"),
        std::string("--dxf_layers=,")}) {
    run = Lrfcal("simulate --map=" + map + " " + bad +
                 " --pose=4,3,30 --sweeps=1 --out=" + out);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
  }
  run = Lrfcal("simulate --map=" + WriteTemp("room.csv", kRoom) +
               " --map_units=mm --pose=4,3,30 --sweeps=1 --out=" + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--map_units: applies to a .dxf map only"),
            std::string::npos)
      << run.err;
}

// A network of two sensors and a dead one: the run completes (exit 0), the
// dead sensor's status says it failed and why, and every sensor is in the
// report and has a plot. A config that cannot be used exits 2.
TEST(LrfcalCli, NetworkReportsEverySensorAndExits0WithAFailedOne) {
  const std::string dir = TempDir() + "/network";
  ASSERT_EQ(std::system(("mkdir -p " + dir + "/scans").c_str()), 0);
  WriteTemp("network/room.csv", kRoom);
  ASSERT_EQ(Lrfcal("simulate --map=" + dir + "/room.csv --pose=4,3,30 " +
                   "--sweeps=2 --out=" + dir + "/scans/a.csv")
                .exit_code,
            0);
  ASSERT_EQ(Lrfcal("simulate --map=" + dir + "/room.csv --pose=8.3,2.7,140 " +
                   "--sweeps=2 --seed=2 --out=" + dir + "/scans/b.csv")
                .exit_code,
            0);
  WriteTemp("network/scans/dead.csv",
            "scan,angle_deg,range_m\n0,-90,nan\n0,0,nan\n0,90,0\n");
  const std::string config =
      WriteTemp("network/net.yaml",
                "map: room.csv\n"
                "sensors:\n"
                "  - name: a\n    scans: scans/a.csv\n    model: sim180\n"
                "    guess: {x: 4.5, y: 2.6, theta_deg: 24}\n"
                "  - name: dead\n    scans: scans/dead.csv\n    model: sim180\n"
                "    guess: {x: 6, y: 4}\n"
                "  - name: b\n    scans: scans/b.csv\n    model: sim180\n"
                "    guess: {x: 8, y: 3}\n");
  const std::string report = dir + "/report.json";
  const std::string plots = dir + "/plots";
  CommandRun run = Lrfcal("network --config=" + config + " --out=" + report +
                          " --plot_dir=" + plots + " --threads=2");
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  EXPECT_NE(run.out.find("2 ok, 0 ambiguous, 0 degenerate, 1 failed"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("dead failed: " + dir +
                         "/scans/dead.csv: no valid returns in any sweep"),
            std::string::npos)
      << run.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  ASSERT_EQ(j["sensors"].size(), 3u);
  EXPECT_EQ(j["summary"]["failed"], 1);
  const std::vector<std::string> names = {"a", "dead", "b"};
  for (size_t i = 0; i < names.size(); ++i) {
    const nlohmann::json& s = j["sensors"][i];
    EXPECT_EQ(s["name"], names[i]);
    for (const char* key :
         {"status", "pose", "std", "e_pp_mm", "scenario", "method", "reason"}) {
      EXPECT_TRUE(s.contains(key)) << names[i] << ": " << key;
    }
    EXPECT_EQ(ReadAll(plots + "/" + names[i] + ".png").rfind("\x89PNG", 0), 0u)
        << names[i];
  }
  EXPECT_EQ(ReadAll(plots + "/network.png").rfind("\x89PNG", 0), 0u);
  const nlohmann::json& a = j["sensors"][0];
  EXPECT_EQ(a["status"], "ok");
  EXPECT_EQ(a["scenario"], "A");
  EXPECT_NEAR(a["pose"]["x"].get<double>(), 4.0, 0.02);
  EXPECT_NEAR(a["pose"]["theta_deg"].get<double>(), 30.0, 0.2);
  // The calibrate report's detail, too.
  EXPECT_TRUE(a.contains("candidates") && a.contains("crlb")) << a.dump();
  const nlohmann::json& dead = j["sensors"][1];
  EXPECT_EQ(dead["status"], "failed");
  EXPECT_NE(dead["reason"].get<std::string>().find("no valid returns"),
            std::string::npos);
  EXPECT_TRUE(dead["pose"].is_null());
  EXPECT_EQ(dead["scenario"], "B");
  EXPECT_EQ(j["sensors"][2]["status"], "ok");
  EXPECT_EQ(j["sensors"][2]["scenario"], "B");
  EXPECT_NEAR(j["sensors"][2]["pose"]["y"].get<double>(), 2.7, 0.02);

  // gflags reads --plot-dir as --plot_dir; one thread, the same poses.
  const std::string report1 = dir + "/report1.json";
  CommandRun serial =
      Lrfcal("network --config=" + config + " --out=" + report1 +
             " --plot-dir=" + dir + "/plots1" + " --threads=1");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  EXPECT_EQ(ReadAll(dir + "/plots1/network.png").rfind("\x89PNG", 0), 0u);
  const nlohmann::json j1 = nlohmann::json::parse(ReadAll(report1));
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(j1["sensors"][i]["pose"], j["sensors"][i]["pose"]) << names[i];
  }

  // The config itself unusable: exit 2, one line naming file and line.
  const std::string broken =
      WriteTemp("network/broken.yaml",
                "map: room.csv\nsensors:\n  - name: a\n    scans: scans/a.csv\n"
                "    model: sim180\n    guess: {x: four}\n");
  CommandRun bad =
      Lrfcal("network --config=" + broken + " --out=" + dir + "/broken.json");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find(broken + ":6: x 'four' is not a number"),
            std::string::npos)
      << bad.err;
  EXPECT_TRUE(ReadAll(dir + "/broken.json").empty());
  // No map, nothing can run: exit 2 too.
  const std::string no_map = WriteTemp(
      "network/no_map.yaml",
      "map: missing.csv\nsensors:\n  - name: a\n    scans: scans/a.csv\n"
      "    model: sim180\n");
  CommandRun map = Lrfcal("network --config=" + no_map);
  EXPECT_EQ(map.exit_code, 2);
  EXPECT_NE(map.err.find(dir + "/missing.csv"), std::string::npos) << map.err;
  EXPECT_EQ(Lrfcal("network").exit_code, 2);  // --config is required
  EXPECT_EQ(Lrfcal("network --config=" + config + " --x=1").exit_code, 2);
}

// 'report' without the clock's keys.
nlohmann::json WithoutTimings(nlohmann::json report) {
  if (report.is_object()) {
    report.erase("timings_s");
    report.erase("runtime_s");
    for (auto& [key, value] : report.items()) value = WithoutTimings(value);
  } else if (report.is_array()) {
    for (nlohmann::json& value : report) value = WithoutTimings(value);
  }
  return report;
}

TEST(LrfcalCli, NetworkStoppedBySigintKeepsWhatFinishedAndResumes) {
  const std::string dir = TempDir() + "/sigint";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  WriteTemp("sigint/room.csv", kRoom);
  // Four sensors with no guess (scenario D: the searches run, a fraction
  // of a second each), one at a time.
  const char* poses[] = {"4,3,30", "8.3,2.7,140", "10.5,6.5,-120", "2,6,-45"};
  std::string yaml = "map: room.csv\nsensors:\n";
  for (int i = 0; i < 4; ++i) {
    const std::string name = "s" + std::to_string(i);
    ASSERT_EQ(Lrfcal("simulate --map=" + dir + "/room.csv --pose=" + poses[i] +
                     " --sweeps=2 --seed=" + std::to_string(i + 1) +
                     " --out=" + dir + "/" + name + ".csv")
                  .exit_code,
              0);
    yaml += "  - name: " + name + "\n    scans: " + name +
            ".csv\n    model: sim180\n";
  }
  const std::string config = WriteTemp("sigint/net.yaml", yaml);
  const std::string whole = dir + "/whole.json";
  ASSERT_EQ(
      Lrfcal("network --config=" + config + " --out=" + whole + " --threads=1")
          .exit_code,
      0);

  // Ctrl-C once the first sensor's entry is in the progress file.
  const std::string report = dir + "/report.json";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (freopen("/dev/null", "w", stdout) == nullptr ||
        freopen("/dev/null", "w", stderr) == nullptr) {
      _exit(127);
    }
    const std::string config_flag = "--config=" + config;
    const std::string out_flag = "--out=" + report;
    execl(LRFCAL_BINARY, LRFCAL_BINARY, "network", config_flag.c_str(),
          out_flag.c_str(), "--threads=1", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Lines(ReadAll(report + ".partial")) < 2 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const nlohmann::json stopped = nlohmann::json::parse(ReadAll(report));
  EXPECT_EQ(stopped["interrupted"], true);
  EXPECT_NE(stopped["sensors"][0]["status"], "not_run");
  // The one running when the signal came finishes; the others do not start.
  EXPECT_EQ(stopped["sensors"][3]["status"], "not_run");
  EXPECT_EQ(stopped["sensors"][3]["reason"], "interrupted");
  EXPECT_GE(stopped["summary"]["not_run"].get<int>(), 1);
  // The report holds all the progress file did.
  EXPECT_TRUE(ReadAll(report + ".partial").empty());

  CommandRun resumed = Lrfcal("network --config=" + config +
                              " --out=" + report + " --threads=1 --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("sensors kept"), std::string::npos) << resumed.err;
  nlohmann::json a = WithoutTimings(nlohmann::json::parse(ReadAll(report)));
  nlohmann::json b = WithoutTimings(nlohmann::json::parse(ReadAll(whole)));
  EXPECT_EQ(a.dump(2), b.dump(2));

  // Another network's report is refused.
  const std::string other =
      WriteTemp("sigint/other.yaml", yaml +
                                         "  - name: extra\n    scans: "
                                         "s0.csv\n    model: sim180\n");
  CommandRun refused =
      Lrfcal("network --config=" + other + " --out=" + report + " --resume");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("is the report of config"), std::string::npos)
      << refused.err;
  EXPECT_EQ(Lrfcal("network --config=" + config + " --resume").exit_code, 2);
}

// Bad input, class by class and reader by reader, through the commands
// that read it: exit 2 and one stderr line naming the file, the line (or
// entity) and the problem (README, exit codes).
struct BadInput {
  BadInput(const char* name, const char* command, const char* file,
           std::string text, std::vector<std::string> expected,
           bool missing = false, const char* other_file = nullptr,
           std::string other_text = "")
      : name(name),
        command(command),
        file(file),
        text(std::move(text)),
        expected(std::move(expected)),
        missing(missing),
        other_file(other_file),
        other_text(std::move(other_text)) {}

  const char* name;
  // The command; {F} is the bad file, {DIR} its folder, {ROOM} a good map,
  // {SCANS} good scans of it.
  const char* command;
  const char* file;  // written into {DIR}, unless 'missing'
  std::string text;
  // Fragments the one stderr line must hold; {F} and {DIR} as above.
  std::vector<std::string> expected;
  bool missing;
  // A second file in {DIR} (a ROS map's image, a sensor model).
  const char* other_file;
  std::string other_text;
};

void PrintTo(const BadInput& bad, std::ostream* os) { *os << bad.name; }

std::string Replace(std::string text, const std::string& from,
                    const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// kRoom and sweeps of it, simulated once.
const std::string& GoodScans() {
  static const std::string scans = [] {
    const std::string map = WriteTemp("good_room.csv", kRoom);
    const std::string path = TempDir() + "/good_scans.csv";
    EXPECT_EQ(Lrfcal("simulate --map=" + map +
                     " --pose=4,3,30 --sweeps=2 --out=" + path)
                  .exit_code,
              0);
    return path;
  }();
  return scans;
}

TEST(LrfcalCli, GuessStdAndMapStdMustBePositiveNumbers) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string base = "calibrate --map=" + map +
                           " --scans=" + GoodScans() +
                           " --x=4.5 --y=2.6 --theta_deg=24";
  for (const char* bad : {"0,5", "1", "1,2,3", "-1,5", "1,nan", "a,b"}) {
    const CommandRun run = Lrfcal(base + " --guess_std=" + bad);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
    EXPECT_NE(run.err.find("--guess_std"), std::string::npos) << run.err;
  }
  const CommandRun negative = Lrfcal(base + " --map_std_m=-0.01");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--map_std_m"), std::string::npos)
      << negative.err;
  // Given, they are in the report.
  const std::string report = TempDir() + "/guess_std.json";
  const CommandRun run =
      Lrfcal(base + " --guess_std=1.5,8 --map_std_m=0.02" + " --out=" + report);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  EXPECT_DOUBLE_EQ(j["guess"]["std"]["position_m"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["guess"]["std"]["theta_deg"].get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(j["noise"]["map_m"].get<double>(), 0.02);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["usable"].get<bool>());
}

class LrfcalCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(LrfcalCliBadInput, ExitsTwoWithOneLineNamingFileLineAndProblem) {
  const BadInput& bad = GetParam();
  const std::string dir = TempDir() + "/bad_" + bad.name;
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0) << dir;
  const std::string file = dir + "/" + bad.file;
  auto fill = [&](const std::string& text) {
    std::string t = Replace(text, "{F}", file);
    t = Replace(t, "{DIR}", dir);
    t = Replace(t, "{ROOM}", TempDir() + "/good_room.csv");
    return Replace(t, "{SCANS}", GoodScans());
  };
  if (!bad.missing) {
    std::ofstream(file, std::ios::binary) << fill(bad.text);
  }
  if (bad.other_file != nullptr) {
    std::ofstream(dir + "/" + bad.other_file, std::ios::binary)
        << fill(bad.other_text);
  }
  const CommandRun run = Lrfcal(fill(bad.command));
  EXPECT_EQ(run.exit_code, 2) << run.err << run.out;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_EQ(run.err.rfind("lrfcal: error: ", 0), 0u) << run.err;
  for (const std::string& fragment : bad.expected) {
    EXPECT_NE(run.err.find(fill(fragment)), std::string::npos)
        << "want '" << fill(fragment) << "' in: " << run.err;
  }
  EXPECT_EQ(run.out.find("nan"), std::string::npos) << run.out;
}

const char* kMapCommand =
    "calibrate --map={F} --scans={SCANS} --x=4.5 --y=2.6 --theta_deg=24";
const char* kScansCommand =
    "calibrate --map={ROOM} --scans={F} --x=4.5 --y=2.6 --theta_deg=24";
const char* kSensorCommand = "crlb --map={ROOM} --sensor={F} --pose=4,3,30";
const char* kNetworkCommand = "network --config={F}";

std::string Dxf(const std::string& entities) {
  return "0\nSECTION\n2\nENTITIES\n" + entities + "0\nENDSEC\n0\nEOF\n";
}
// A LINE whose x1 (line 8 of Dxf()) is 'x1'.
std::string DxfLine(const std::string& x1) {
  return Dxf("0\nLINE\n10\n" + x1 + "\n20\n0\n11\n1\n21\n0\n");
}
const char* kRosYaml =
    "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
const char* kPgm = "P2\n3 3\n255\n0 0 0\n255 255 255\n255 255 255\n";
const char* kSensor =
    "fov_deg: 180\nstd_m: 0.05\nmax_range_m: 30\nmin_range_m: 0.02\n"
    "linear_resolution_m: 0.001\nangular_resolution_deg: 0.5\n";
const char* kScansHeader = "scan,angle_deg,range_m\n";
const char* kLaserScanHeader =
    "angle_min,angle_increment,range_min,range_max,ranges\n";
// A FLASER line of three readings.
std::string Flaser(const std::string& r1, const std::string& laser_x = "0") {
  return "FLASER 3 1.0 " + r1 + " 3.0 " + laser_x + " 0 0 0 0 0 1.0 host 1.0\n";
}
std::string Network(const std::string& guess) {
  return "map: {ROOM}\nsensors:\n  - name: a\n    scans: {SCANS}\n"
         "    model: sim180\n" +
         guess;
}
const std::string kBinary(
    "\x7f"
    "ELF\x02\x01\x01\0\0\0",
    10);

INSTANTIATE_TEST_SUITE_P(
    EveryReader, LrfcalCliBadInput,
    ::testing::Values(
        // Map CSV.
        BadInput{"MapCsvMissing",
                 kMapCommand,
                 "m.csv",
                 "",
                 {"{F}: cannot open map file"},
                 true},
        BadInput{"MapFolder",
                 "crlb --map={DIR} --pose=4,3,30",
                 "unused",
                 "",
                 {"{DIR}: map file is a folder, not a file"}},
        BadInput{
            "MapCsvEmpty", kMapCommand, "m.csv", "", {"{F}: map has no walls"}},
        BadInput{"MapCsvColumns",
                 kMapCommand,
                 "m.csv",
                 "x1,y1,x2,y2\n0,0,1\n",
                 {"{F}:2: expected 4 fields"}},
        BadInput{"MapCsvNonNumeric",
                 kMapCommand,
                 "m.csv",
                 "0,0,1,0\n0,0,one,1\n",
                 {"{F}:2: x2 'one' is not a number"}},
        BadInput{"MapCsvNaN",
                 kMapCommand,
                 "m.csv",
                 "0,nan,1,1\n",
                 {"{F}:1: y1 is nan"}},
        BadInput{"MapCsvInf",
                 kMapCommand,
                 "m.csv",
                 "0,0,-inf,1\n",
                 {"{F}:1: x2 is -inf"}},
        BadInput{"MapCsvHuge",
                 kMapCommand,
                 "m.csv",
                 "0,0,1e9,1\n",
                 {"{F}:1: x2 = 1e9 m is beyond 1e8 m"}},
        BadInput{"MapCsvWide",
                 kMapCommand,
                 "m.csv",
                 "0,0,2e6,1\n",
                 {"{F}: the walls span 2e+06 m by 1 m, over the 1000 km of "
                  "any one site: wrong units?"}},
        BadInput{"MapCsvBinary",
                 kMapCommand,
                 "m.csv",
                 kBinary,
                 {"{F}:1: not a text line", "binary file"}},
        BadInput{"MapCsvNoWalls",
                 kMapCommand,
                 "m.csv",
                 "# walls to come\n",
                 {"{F}: map has no walls"}},
        BadInput{"MapCsvOnlySkippedWalls",
                 kMapCommand,
                 "m.csv",
                 "1,1,1,1\n0,0,0,0\n",
                 {"{F}: map has no walls"}},
        BadInput{"MapCsvLongLine",
                 kMapCommand,
                 "m.csv",
                 std::string(9 << 20, '1'),
                 {"{F}:1: line longer than 8 MiB"}},
        BadInput{"MapCsvViaSimulate",
                 "simulate --map={F} --pose=4,3,30 --out={DIR}/o.csv",
                 "m.csv",
                 "0,0,1,0\n0,0,one,1\n",
                 {"{F}:2: x2 'one' is not a number"}},
        BadInput{"MapCsvViaCrlb",
                 "crlb --map={F} --pose=4,3,30",
                 "m.csv",
                 "0,0,1,0\n0,0,one,1\n",
                 {"{F}:2: x2 'one' is not a number"}},
        BadInput{"MapCsvViaNetwork",
                 kNetworkCommand,
                 "net.yaml",
                 "map: m.csv\nsensors:\n  - name: a\n    scans: {SCANS}\n"
                 "    model: sim180\n",
                 {"{DIR}/m.csv:1: y1 is nan"},
                 false,
                 "m.csv",
                 "0,nan,1,1\n"},
        // Map DXF.
        BadInput{"DxfMissing",
                 kMapCommand,
                 "m.dxf",
                 "",
                 {"{F}: cannot open map file"},
                 true},
        BadInput{"DxfEmpty", kMapCommand, "m.dxf", "", {"{F}: empty DXF file"}},
        BadInput{"DxfGroupLost",
                 kMapCommand,
                 "m.dxf",
                 "0\nSECTION\nENTITIES\n0\n",
                 {"{F}:3: group code 'ENTITIES' is not an integer"}},
        BadInput{"DxfNonNumeric",
                 kMapCommand,
                 "m.dxf",
                 DxfLine("abc"),
                 {"{F}:8: LINE: x1 'abc' is not a number"}},
        BadInput{"DxfNaN",
                 kMapCommand,
                 "m.dxf",
                 DxfLine("nan"),
                 {"{F}:8: LINE: x1 is nan"}},
        BadInput{"DxfHuge",
                 kMapCommand,
                 "m.dxf",
                 DxfLine("1e9"),
                 {"{F}:8: LINE: point (1e+09, 0) m is beyond 1e8 m"}},
        BadInput{"DxfBinary",
                 kMapCommand,
                 "m.dxf",
                 "0\nSECTION\n" + kBinary,
                 {"{F}:3: not a text line", "binary file"}},
        // A binary DXF cut inside its second group (R12: 1-byte codes).
        BadInput{
            "DxfBinaryDxf",
            kMapCommand,
            "m.dxf",
            std::string("AutoCAD Binary DXF\r\n\x1a\0\0SECTION\0\x02ENT", 35),
            {"{F}: byte 35: the file ends inside a group: truncated?"}},
        BadInput{"DxfNoWalls",
                 kMapCommand,
                 "m.dxf",
                 Dxf("0\nTEXT\n1\nhello\n"),
                 {"{F}: map has no walls"}},
        BadInput{"DxfTruncated",
                 kMapCommand,
                 "m.dxf",
                 "0\nSECTION\n2\nENTITIES\n0\nLINE\n",
                 {"{F}:2: section ENTITIES has no 0/ENDSEC"}},
        // ROS map_server YAML + PGM.
        BadInput{"RosYamlMissing",
                 kMapCommand,
                 "m.yaml",
                 "",
                 {"{F}: cannot open map file"},
                 true},
        BadInput{"RosYamlEmpty",
                 kMapCommand,
                 "m.yaml",
                 "",
                 {"{F}: empty YAML file"}},
        BadInput{"RosYamlNonNumeric",
                 kMapCommand,
                 "m.yaml",
                 Replace(kRosYaml, "0.05", "abc"),
                 {"{F}:2: resolution 'abc' is not a number"}},
        BadInput{"RosYamlNaN",
                 kMapCommand,
                 "m.yaml",
                 Replace(kRosYaml, "0.05", "nan"),
                 {"{F}:2: resolution is nan"}},
        BadInput{"RosYamlColumns",
                 kMapCommand,
                 "m.yaml",
                 Replace(kRosYaml, "[0, 0, 0]", "[0, 0]"),
                 {"{F}:3: origin: must be a list of 3 numbers, has 2"}},
        BadInput{"RosYamlHuge",
                 kMapCommand,
                 "m.yaml",
                 Replace(kRosYaml, "[0, 0, 0]", "[1e9, 0, 0]"),
                 {"{F}:3: origin: is beyond 1e8 m"}},
        BadInput{"RosYamlBinary",
                 kMapCommand,
                 "m.yaml",
                 "image: map.pgm\n" + kBinary,
                 {"{F}:2: not a text line", "binary file"}},
        BadInput{"RosImageMissing",
                 kMapCommand,
                 "m.yaml",
                 kRosYaml,
                 {"{DIR}/map.pgm: cannot open map image"}},
        BadInput{"RosImageEmpty",
                 kMapCommand,
                 "m.yaml",
                 kRosYaml,
                 {"{DIR}/map.pgm:1: not a PGM image"},
                 false,
                 "map.pgm",
                 ""},
        BadInput{"RosImageBinary",
                 kMapCommand,
                 "m.yaml",
                 kRosYaml,
                 {"{DIR}/map.pgm:1: not a PGM image"},
                 false,
                 "map.pgm",
                 kBinary},
        BadInput{"RosImageNonNumeric",
                 kMapCommand,
                 "m.yaml",
                 kRosYaml,
                 {"{DIR}/map.pgm:4: pixel 1 'x' is not a whole number"},
                 false,
                 "map.pgm",
                 Replace(kPgm, "0 0 0", "0 x 0")},
        BadInput{"RosImageTooFewPixels",
                 kMapCommand,
                 "m.yaml",
                 kRosYaml,
                 {"{DIR}/map.pgm:5: ends before the pixel 3"},
                 false,
                 "map.pgm",
                 "P2\n3 3\n255\n0 0 0\n"},
        BadInput{"RosNoWalls",
                 kMapCommand,
                 "m.yaml",
                 kRosYaml,
                 {"{DIR}/map.pgm: map has no walls"},
                 false,
                 "map.pgm",
                 Replace(kPgm, "0 0 0", "255 255 255")},
        // Scans CSV.
        BadInput{"ScansMissing",
                 kScansCommand,
                 "s.csv",
                 "",
                 {"{F}: cannot open scans file"},
                 true},
        BadInput{"ScansFolder",
                 "calibrate --map={ROOM} --scans={DIR} --x=4.5 --y=2.6",
                 "unused",
                 "",
                 {"{DIR}: scans file is a folder, not a file"}},
        BadInput{"ScansEmpty",
                 kScansCommand,
                 "s.csv",
                 "",
                 {"{F}: no beams in scans file"}},
        BadInput{"ScansColumns",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,0\n",
                 {"{F}:2: expected 3 fields"}},
        BadInput{"ScansNonNumeric",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,zero,1\n",
                 {"{F}:2: angle_deg 'zero' is not a number"}},
        BadInput{"ScansNaNAngle",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,nan,1\n",
                 {"{F}:2: angle_deg is nan"}},
        BadInput{"ScansUnsorted",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,1,1\n0,0,1\n",
                 {"{F}:3: angle_deg 0 does not increase"}},
        BadInput{"ScansRepeatedAngle",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,1,1\n0,1,1\n",
                 {"{F}:3: angle_deg 1 does not increase"}},
        BadInput{"ScansNoValidReturn",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,-1,nan\n0,0,0\n0,1,\n",
                 {"{F}: no valid returns in any sweep"}},
        BadInput{"ScansOutsideFov",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,-100,1\n0,0,1\n",
                 {"{F}: beam angle -100", "outside the field of view"}},
        BadInput{"ScansHugeRange",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + "0,0,1e7\n",
                 {"{F}:2: range_m 1e7 is beyond 100 km"}},
        BadInput{"ScansBinary",
                 kScansCommand,
                 "s.csv",
                 kBinary,
                 {"{F}:1: not a text line", "binary file"}},
        BadInput{"ScansLongLine",
                 kScansCommand,
                 "s.csv",
                 std::string(kScansHeader) + std::string(9 << 20, '0'),
                 {"{F}:2: line longer than 8 MiB"}},
        BadInput{"ScansViaFeatures",
                 "features --scans={F}",
                 "s.csv",
                 std::string(kScansHeader) + "0,-1,nan\n0,0,0\n",
                 {"{F}: no valid returns in any sweep"}},
        // CARMEN log.
        BadInput{"CarmenEmpty",
                 kScansCommand,
                 "s.log",
                 "",
                 {"{F}: no FLASER or ROBOTLASER1 lines"}},
        BadInput{"CarmenColumns",
                 kScansCommand,
                 "s.log",
                 "FLASER 3 1.0 2.0 0 0 0 0 0 0 1.0 host 1.0\n",
                 {"{F}:1: FLASER with 3 readings needs 14 fields, has 13"}},
        BadInput{"CarmenNonNumeric",
                 kScansCommand,
                 "s.log",
                 Flaser("x"),
                 {"{F}:1: range 1 'x' is not a number"}},
        BadInput{"CarmenNaN",
                 kScansCommand,
                 "s.log",
                 Flaser("nan"),
                 {"{F}:1: range 1 is nan"}},
        BadInput{"CarmenHugePose",
                 kScansCommand,
                 "s.log",
                 Flaser("2", "1e9"),
                 {"{F}:1: laser pose beyond 1e8 m"}},
        BadInput{"CarmenRepeatedAngles",
                 kScansCommand,
                 "s.log",
                 "ROBOTLASER1 0 -1.0 2.0 0 8.0 0.01 0 3 1 2 3 0 0 0 0 0 0 0 "
                 "0 0 0 0 0 1.0 host 1.0\n",
                 {"{F}:1: angular_resolution 0 rad is zero"}},
        BadInput{"CarmenNoValidReturn",
                 kScansCommand,
                 "s.log",
                 "FLASER 3 0 0 0 0 0 0 0 0 0 1.0 host 1.0\n",
                 {"{F}: no valid returns in any sweep"}},
        BadInput{"CarmenOutsideFov",
                 "calibrate --map={ROOM} --scans={F} --sensor={DIR}/narrow.yaml"
                 " --x=4.5 --y=2.6 --theta_deg=24",
                 "s.log",
                 Flaser("2"),
                 {"{F}: beam angle -90", "outside the field of view"},
                 false,
                 "narrow.yaml",
                 Replace(kSensor, "fov_deg: 180", "fov_deg: 90")},
        BadInput{"CarmenBinary",
                 kScansCommand,
                 "s.log",
                 "FLASER " + kBinary,
                 {"{F}:1: not a text line", "binary file"}},
        // ROS LaserScan CSV.
        BadInput{"LaserScanColumns",
                 kScansCommand,
                 "s.csv",
                 "angle_min,angle_increment,range_min,range_max,ranges0,"
                 "ranges1\n-0.1,0.1,0.1,10,1\n",
                 {"{F}:2: expected 6 fields as in the header, found 5"}},
        BadInput{"LaserScanNonNumeric",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + "-0.1,0.1,0.1,10,1,abc\n",
                 {"{F}:2: range 1 'abc' is not a number"}},
        BadInput{"LaserScanNaN",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + "nan,0.1,0.1,10,1,1\n",
                 {"{F}:2: angle_min is nan"}},
        BadInput{"LaserScanHuge",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + "1e7,0.1,0.1,10,1,1\n",
                 {"{F}:2: angle_min 1e7 rad is beyond +-2 pi"}},
        BadInput{"LaserScanRepeatedAngles",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + "-0.1,0,0.1,10,1,1\n",
                 {"{F}:2: angle_increment 0 rad is zero"}},
        BadInput{"LaserScanNoValidReturn",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + "-0.1,0.1,0.1,10,nan,0\n",
                 {"{F}: no valid returns in any sweep"}},
        BadInput{"LaserScanOutsideFov",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + "-2.0,0.1,0.1,10,1,1\n",
                 {"{F}: beam angle -114", "outside the field of view"}},
        BadInput{"LaserScanNoRows",
                 kScansCommand,
                 "s.csv",
                 kLaserScanHeader,
                 {"{F}: no messages after the header (line 1)"}},
        BadInput{"LaserScanBinary",
                 kScansCommand,
                 "s.csv",
                 std::string(kLaserScanHeader) + kBinary,
                 {"{F}:2: not a text line", "binary file"}},
        // Sensor model YAML.
        BadInput{"SensorMissing",
                 kSensorCommand,
                 "lrf.yaml",
                 "",
                 {"{F}: cannot open sensor model file"},
                 true},
        BadInput{"SensorEmpty",
                 kSensorCommand,
                 "lrf.yaml",
                 "",
                 {"{F}: empty YAML file"}},
        BadInput{"SensorNonNumeric",
                 kSensorCommand,
                 "lrf.yaml",
                 Replace(kSensor, "0.05", "abc"),
                 {"{F}:2: std_m 'abc' is not a number"}},
        BadInput{"SensorNaN",
                 kSensorCommand,
                 "lrf.yaml",
                 Replace(kSensor, "0.05", "nan"),
                 {"{F}:2: std_m is nan"}},
        BadInput{"SensorHuge",
                 kSensorCommand,
                 "lrf.yaml",
                 Replace(kSensor, "max_range_m: 30", "max_range_m: 1e7"),
                 {"{F}:3: max_range_m: must be in (0, 100000], is 1e7"}},
        BadInput{"SensorColumns",
                 kSensorCommand,
                 "lrf.yaml",
                 std::string(kSensor) + "reflectivity: [[0, 0.1, 3]]\n",
                 {"{F}:7: reflectivity[0] must be a pair"}},
        BadInput{"SensorBinary",
                 kSensorCommand,
                 "lrf.yaml",
                 "fov_deg: 180\n" + kBinary,
                 {"{F}:2: not a text line", "binary file"}},
        BadInput{"SensorViaCalibrate",
                 "calibrate --map={ROOM} --scans={SCANS} --sensor={F}",
                 "lrf.yaml",
                 Replace(kSensor, "0.05", "nan"),
                 {"{F}:2: std_m is nan"}},
        // Network config YAML.
        BadInput{"NetworkMissing",
                 kNetworkCommand,
                 "net.yaml",
                 "",
                 {"{F}: cannot open network config"},
                 true},
        BadInput{"NetworkEmpty",
                 kNetworkCommand,
                 "net.yaml",
                 "",
                 {"{F}: empty YAML file"}},
        BadInput{"NetworkNonNumeric",
                 kNetworkCommand,
                 "net.yaml",
                 Network("    guess: {x: four}\n"),
                 {"{F}:6: x 'four' is not a number"}},
        BadInput{"NetworkGuessStdNotPositive",
                 kNetworkCommand,
                 "net.yaml",
                 Network("    guess: {x: 4, y: 3}\n    guess_std: [0, 5]\n"),
                 {"{F}:7: guess_std", "two positive numbers"}},
        BadInput{"NetworkGuessStdOneNumber",
                 kNetworkCommand,
                 "net.yaml",
                 Network("    guess_std: [1]\n"),
                 {"{F}:6: guess_std"}},
        BadInput{"NetworkMapStdNegative",
                 kNetworkCommand,
                 "net.yaml",
                 "map_std_m: -0.01\n" + Network(""),
                 {"{F}:1: map_std_m", ">= 0"}},
        BadInput{"NetworkNaN",
                 kNetworkCommand,
                 "net.yaml",
                 Network("    guess: {x: nan, y: 0}\n"),
                 {"{F}:6: x is nan"}},
        BadInput{"NetworkGuessOutsideTheMap",
                 kNetworkCommand,
                 "net.yaml",
                 Network("    guess: {x: 1e5, y: 0}\n"),
                 {"{F}:3: sensor 'a': guess x, y = (100000, 0) lies",
                  "outside the map's bounds"}},
        BadInput{"NetworkUnknownKey",
                 kNetworkCommand,
                 "net.yaml",
                 Network("    pose: 1\n"),
                 {"{F}:6: unknown key 'pose'"}},
        BadInput{"NetworkBinary",
                 kNetworkCommand,
                 "net.yaml",
                 "map: m.csv\n" + kBinary,
                 {"{F}:2: not a text line", "binary file"}},
        // Guesses.
        BadInput{"GuessOutsideTheMap",
                 "calibrate --map={ROOM} --scans={SCANS} --x=1e7 --y=0",
                 "unused",
                 "",
                 {"initial guess: x, y = (1e+07, 0) lies",
                  "outside the map's bounds"}},
        BadInput{"GuessNaN",
                 "calibrate --map={ROOM} --scans={SCANS} --x=nan --y=0",
                 "unused",
                 "",
                 // Refused as it is read, naming the flag.
                 {"--x: 'nan' is not a finite decimal number"}}),
    [](const ::testing::TestParamInfo<BadInput>& info) {
      return std::string(info.param.name);
    });

// Scans are read twice (the first line tells the format): from a pipe the
// second read would start mid-file, so a pipe is refused, not misread, and
// before it is opened (an open() that would wait for the writer).
TEST(LrfcalCliBadInput, ScansFromAPipeAreRefused) {
  const std::string fifo = TempDir() + "/scans_fifo.csv";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  const std::string text = ReadAll(GoodScans());
  signal(SIGPIPE, SIG_IGN);  // lrfcal may stop reading before the end
  std::atomic<bool> done{false};
  std::thread writer([&] {
    // Until a reader comes, or lrfcal ended without one.
    int fd = -1;
    while (fd < 0 && !done) {
      fd = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (fd < 0) return;
    fcntl(fd, F_SETFL, 0);
    if (write(fd, text.data(), text.size()) < 0) {
      // lrfcal closed the pipe early: what the test expects.
    }
    close(fd);
  });
  const CommandRun run =
      Lrfcal("calibrate --map=" + TempDir() + "/good_room.csv --scans=" + fifo +
             " --x=4.5 --y=2.6");
  done = true;
  writer.join();
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(fifo + ": scans file is a pipe, not a file"),
            std::string::npos)
      << run.err;
  unlink(fifo.c_str());
}

// The most memory a command given a huge file may take: 300 MB, under a
// third of a GiB file read whole (AddressSanitizer's shadow memory and red
// zones allow it more, still under the GiB).
#if defined(__SANITIZE_ADDRESS__)
constexpr long kMaxRssKb = 900 * 1024;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr long kMaxRssKb = 900 * 1024;
#else
constexpr long kMaxRssKb = 300 * 1024;
#endif
#else
constexpr long kMaxRssKb = 300 * 1024;
#endif

// How long lrfcal takes to start and exit, doing nothing.
double StartSeconds() {
  static const double seconds = [] {
    double best = 1e9;
    for (int i = 0; i < 3; ++i) best = std::min(best, Lrfcal("--help").seconds);
    return best;
  }();
  return seconds;
}

// A 1 GiB file that is 'head' and then a hole of NUL bytes: sparse, so it
// takes no disk and no time to make.
std::string SparseGiB(const std::string& name, const std::string& head) {
  const std::string path = TempDir() + "/" + name;
  const int fd = open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  EXPECT_GE(fd, 0) << path;
  EXPECT_EQ(write(fd, head.data(), head.size()),
            static_cast<ssize_t>(head.size()));
  EXPECT_EQ(ftruncate(fd, off_t{1} << 30), 0);
  close(fd);
  return path;
}

struct HugeInput {
  const char* name;
  const char* file;
  std::string head;     // the text before the NUL bytes
  const char* command;  // {F} the file, {ROOM} and {SCANS} good ones
  const char* where;    // ":line:" the error names, after the file
};

void PrintTo(const HugeInput& huge, std::ostream* os) { *os << huge.name; }

class LrfcalCliHugeInput : public ::testing::TestWithParam<HugeInput> {};

// Every reader stops at the first NUL byte of a 1 GiB file: exit 2 naming
// the line, at once (not after reading 1 GiB) and in bounded memory.
TEST_P(LrfcalCliHugeInput, FailsAtTheFirstBinaryLineInBoundedTimeAndMemory) {
  const HugeInput& huge = GetParam();
  const std::string file =
      SparseGiB(std::string(huge.name) + "_" + huge.file, huge.head);
  std::string command = Replace(huge.command, "{F}", file);
  command = Replace(command, "{ROOM}", TempDir() + "/good_room.csv");
  command = Replace(command, "{SCANS}", GoodScans());
  const CommandRun run = Lrfcal(command);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(file + huge.where +
                         " not a text line (control byte "
                         "0): is this a binary file?"),
            std::string::npos)
      << run.err;
  // Reading the whole GiB (even its holes) takes seconds and, slurped, a
  // GiB of memory; stopping at the first NUL takes what lrfcal's start does.
  EXPECT_LT(run.seconds, StartSeconds() + 0.5) << command;
  EXPECT_LT(run.max_rss_kb, kMaxRssKb) << command;
  unlink(file.c_str());
  std::printf("%s: exit %d in %.3f s (lrfcal --help: %.3f s), peak %ld MB\n",
              huge.name, run.exit_code, run.seconds, StartSeconds(),
              run.max_rss_kb / 1024);
}

INSTANTIATE_TEST_SUITE_P(
    EveryReader, LrfcalCliHugeInput,
    ::testing::Values(
        HugeInput{"MapCsv", "m.csv", "",
                  "calibrate --map={F} --scans={SCANS} --x=4 --y=3", ":1:"},
        HugeInput{"MapCsvAfterAWall", "m.csv", "0,0,1,0\n",
                  "crlb --map={F} --pose=4,3,30", ":2:"},
        HugeInput{"MapDxf", "m.dxf", "0\nSECTION\n",
                  "crlb --map={F} --pose=4,3,30", ":3:"},
        HugeInput{"MapRosYaml", "m.yaml", "image: map.pgm\n",
                  "crlb --map={F} --pose=4,3,30", ":2:"},
        HugeInput{"ScansCsv", "s.csv", "scan,angle_deg,range_m\n0,0,1\n",
                  "calibrate --map={ROOM} --scans={F} --x=4 --y=3", ":3:"},
        HugeInput{"ScansCarmen", "s.log", "", "features --scans={F}", ":1:"},
        HugeInput{"ScansLaserScan", "s.csv",
                  "angle_min,angle_increment,range_min,range_max,ranges\n",
                  "features --scans={F}", ":2:"},
        HugeInput{"Sensor", "lrf.yaml", "fov_deg: 180\n",
                  "crlb --map={ROOM} --sensor={F} --pose=4,3,30", ":2:"},
        HugeInput{"NetworkConfig", "net.yaml", "", "network --config={F}",
                  ":1:"}),
    [](const ::testing::TestParamInfo<HugeInput>& info) {
      return std::string(info.param.name);
    });

// A ROS map's image of 1 GiB: only its 2-byte magic is read.
TEST(LrfcalCliHugeInput, RosImageIsNotReadBeyondItsHeader) {
  const std::string dir = TempDir() + "/huge_ros";
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  std::ofstream(dir + "/m.yaml") << kRosYaml;
  const std::string image = SparseGiB("huge_ros/map.pgm", "");
  const CommandRun run = Lrfcal("crlb --map=" + dir + "/m.yaml --pose=4,3,30");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(image + ":1: not a PGM image"), std::string::npos)
      << run.err;
  EXPECT_LT(run.seconds, StartSeconds() + 0.5);
  EXPECT_LT(run.max_rss_kb, kMaxRssKb);
  unlink(image.c_str());
}

// Files of valid lines beyond what a calibration can use stop at the
// documented caps (core/internal/limits.h), in memory bounded by the parsed
// data at the cap, not by the file.
TEST(LrfcalCliHugeInput, ScansBeyondTenMillionBeamsStopAtTheCap) {
  // 101 LaserScan messages of 100,000 beams (20 MB): the 101st passes 1e7.
  std::string row = "-1.5,0.00003,0.1,30";
  for (int i = 0; i < 100000; ++i) row += ",2";
  row += "\n";
  const std::string path = TempDir() + "/many_beams.csv";
  {
    std::ofstream out(path);
    out << "angle_min,angle_increment,range_min,range_max,ranges\n";
    for (int k = 0; k < 101; ++k) out << row;
  }
  const CommandRun run = Lrfcal("features --scans=" + path);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(path + ":102: more than 10000000 beams in all"),
            std::string::npos)
      << run.err;
  // 1e7 beams of 16 bytes: 160 MB.
  EXPECT_LT(run.max_rss_kb, kMaxRssKb);
  std::printf("1e7 beams: exit %d in %.3f s, peak %ld MB\n", run.exit_code,
              run.seconds, run.max_rss_kb / 1024);
  unlink(path.c_str());
}

TEST(LrfcalCliHugeInput, MapsBeyondAMillionWallsStopAtTheCap) {
  const std::string path = TempDir() + "/many_walls.csv";
  {
    std::ofstream out(path);
    for (int i = 0; i <= 1000000; ++i) out << i << ",0," << i << ",1\n";
  }
  const CommandRun run = Lrfcal("crlb --map=" + path + " --pose=4,3,30");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(path + ":1000001: more than 1000000 walls"),
            std::string::npos)
      << run.err;
  EXPECT_LT(run.max_rss_kb, kMaxRssKb);
  std::printf("1e6 walls: exit %d in %.3f s, peak %ld MB\n", run.exit_code,
              run.seconds, run.max_rss_kb / 1024);
  unlink(path.c_str());
}

TEST(LrfcalCliHugeInput, MapsBeyondTwoMillionPointsStopAtTheCap) {
  const std::string path = TempDir() + "/many_points.csv";
  {
    std::ofstream out(path);
    out << "x,y\n";
    for (int i = 0; i <= 2000000; ++i) out << i * 0.01 << ",0\n";
  }
  const CommandRun run = Lrfcal("crlb --map=" + path + " --pose=4,3,30");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  // The header is line 1.
  EXPECT_NE(run.err.find(path + ":2000002: more than 2000000 points"),
            std::string::npos)
      << run.err;
  EXPECT_LT(run.max_rss_kb, kMaxRssKb);
  std::printf("2e6 points: exit %d in %.3f s, peak %ld MB\n", run.exit_code,
              run.seconds, run.max_rss_kb / 1024);
  unlink(path.c_str());
}

TEST(LrfcalCliHugeInput, DxfBeyondTwoMillionGroupsStopsAtTheCap) {
  const std::string path = TempDir() + "/many_groups.dxf";
  {
    std::ofstream out(path);
    out << "0\nSECTION\n2\nENTITIES\n";
    // 5 groups a LINE: 400,001 of them pass 2 million.
    for (int i = 0; i <= 400000; ++i) {
      out << "0\nLINE\n10\n" << i << "\n20\n0\n11\n" << i << "\n21\n1\n";
    }
    out << "0\nENDSEC\n0\nEOF\n";
  }
  const CommandRun run = Lrfcal("crlb --map=" + path + " --pose=4,3,30");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(path + ":4000006: more than 2000000 groups"),
            std::string::npos)
      << run.err;
  EXPECT_LT(run.max_rss_kb, kMaxRssKb);
  std::printf("2e6 DXF groups: exit %d in %.3f s, peak %ld MB\n", run.exit_code,
              run.seconds, run.max_rss_kb / 1024);
  unlink(path.c_str());
}

}  // namespace
