// The command line's strictness (issue 14): a flag given twice, numbers in
// a form no one writes, a pose no angle can be, the flag an error names,
// and scans that another sensor model measured. Runs the built binary, as
// lrfcal_cli_test.cc does (its helpers, copied).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

struct CommandRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string TempDir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/lrfcal_strict_cli_test_XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  return dir;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

CommandRun Lrfcal(const std::string& args) {
  const std::string out = TempDir() + "/stdout", err = TempDir() + "/stderr";
  const std::string command =
      std::string(LRFCAL_BINARY) + " " + args + " >" + out + " 2>" + err;
  CommandRun run;
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const char* kRoom =
    "x1,y1,x2,y2\n0,0,12,0\n12,0,12,8\n12,8,9,8\n9,8,9,9\n9,9,7,9\n7,9,7,8\n"
    "7,8,0,8\n0,8,0,0\n3,5,5,6.5\n";

TEST(StrictCli, AHeadingNoDoubleHoldsIsBadInput) {
  const std::string map = WriteTemp("room.csv", kRoom);
  // Printed "(0.000, 0.000, -nan deg)" and exited 0.
  const CommandRun run =
      Lrfcal("simulate --map=" + map + " --pose=0,0,1e308 --out=" + TempDir() +
             "/s.csv");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(Contains(run.err,
                       "lrfcal: error: --pose: heading 1e+308 deg is beyond "
                       "+-10000 deg"))
      << run.err;
  EXPECT_FALSE(Contains(run.out + run.err, "nan")) << run.out << run.err;
  const CommandRun crlb = Lrfcal("crlb --map=" + map + " --pose=3e8,0,0");
  EXPECT_EQ(crlb.exit_code, 2);
  EXPECT_TRUE(Contains(crlb.err, "--pose: X = 3e+08 m is beyond")) << crlb.err;
}

TEST(StrictCli, AFlagGivenTwiceWarnsAndTheLastIsUsed) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const CommandRun run =
      Lrfcal("simulate --map=" + map + " --pose=4,3,30 --out=" + TempDir() +
             "/s.csv --pose=4,3,31");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(Contains(run.err,
                       "lrfcal: warning: --pose given twice; the last value "
                       "'4,3,31' is used"))
      << run.err;
  EXPECT_TRUE(Contains(run.out, "31.000 deg")) << run.out;
}

TEST(StrictCli, HexAndNonFiniteNumbersInFlagsAreBadInput) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans =
      WriteTemp("one.csv", "scan,angle_deg,range_m\n0,0,1\n");
  for (const auto& [flag, want] :
       std::vector<std::pair<std::string, std::string>>{
           {"--x=0x1p3", "--x: '0x1p3' is not a finite decimal number"},
           {"--theta_deg=inf", "--theta_deg: 'inf' is not a finite decimal"},
           {"--threads=0x10", "--threads: '0x10' is not a whole number"},
           {"--guess_std=0x1p1,10", "--guess_std: '0x1p1' is not a positive"},
       }) {
    const CommandRun run =
        Lrfcal("calibrate --map=" + map + " --scans=" + scans + " " + flag);
    EXPECT_EQ(run.exit_code, 2) << flag;
    EXPECT_TRUE(Contains(run.err, "lrfcal: error: " + want)) << run.err;
  }
}

TEST(StrictCli, FeaturesErrorsNameTheFlagGiven) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/features.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + map + " --pose=4,3,30 --out=" + scans)
                .exit_code,
            0);
  // Named --preset, which was not given.
  const CommandRun slope =
      Lrfcal("features --scans=" + scans + " --slope_deg=100");
  EXPECT_EQ(slope.exit_code, 2);
  EXPECT_TRUE(Contains(slope.err,
                       "lrfcal: error: --slope_deg: must be in "
                       "(0, 90]"))
      << slope.err;
  EXPECT_FALSE(Contains(slope.err, "--preset")) << slope.err;
  // A negative threshold kept the preset's, silently.
  const CommandRun cluster =
      Lrfcal("features --scans=" + scans + " --cluster_m=-1");
  EXPECT_EQ(cluster.exit_code, 2);
  EXPECT_TRUE(Contains(cluster.err, "lrfcal: error: --cluster_m: must be > 0"))
      << cluster.err;
}

TEST(StrictCli, ScansOfAnotherSensorModelAreToldNamingTheFlag) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans = TempDir() + "/sim180.csv";
  const std::string report = TempDir() + "/report.json";
  ASSERT_EQ(Lrfcal("simulate --map=" + map +
                   " --pose=4,3,30 --sweeps=5 --out=" + scans)
                .exit_code,
            0);
  // sim180's 100 m beams read as a 4 m URG's.
  const CommandRun run = Lrfcal(
      "calibrate --map=" + map + " --scans=" + scans +
      " --sensor=urg04lx --x=4.2 --y=2.8 --theta_deg=28 --out=" + report);
  EXPECT_TRUE(Contains(run.err, "lrfcal: warning: " + scans + ": ")) << run.err;
  EXPECT_TRUE(Contains(run.err,
                       "lie beyond the max range 4 m of sensor model "
                       "'urg04lx'"))
      << run.err;
  EXPECT_TRUE(Contains(run.err, "another sensor model? (--sensor=urg04lx)"))
      << run.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  bool noted = false;
  for (const auto& note : j["notes"]) {
    noted = noted || Contains(note.get<std::string>(), "beyond the max range");
  }
  EXPECT_TRUE(noted) << j["notes"].dump();
  // The URG's 240 degrees read as sim180's 180: an error naming the flag.
  const std::string wide = TempDir() + "/urg.csv";
  ASSERT_EQ(Lrfcal("simulate --map=" + map +
                   " --pose=4,3,30 --sensor=urg04lx --out=" + wide)
                .exit_code,
            0);
  const CommandRun fov = Lrfcal("features --scans=" + wide);
  EXPECT_EQ(fov.exit_code, 2);
  EXPECT_TRUE(Contains(fov.err,
                       "is outside the field of view of sensor "
                       "'sim180'"))
      << fov.err;
  EXPECT_TRUE(Contains(fov.err, "(--sensor=sim180)")) << fov.err;
}

TEST(StrictCli, ALaserScanHeaderWithAGapIsBadInput) {
  const std::string map = WriteTemp("room.csv", kRoom);
  const std::string scans =
      WriteTemp("gap.csv",
                "angle_min,angle_increment,range_min,range_max,ranges0,ranges1,"
                "ranges3\n0,0.01,0,10,1,1,1\n");
  const CommandRun run = Lrfcal("calibrate --map=" + map + " --scans=" + scans);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(Contains(
      run.err, "lrfcal: error: " + scans + ":1: column 'ranges2' is missing"))
      << run.err;
}

}  // namespace
