// What a hostile user did to `lrfcal network` (issue 14): one sensor's
// pathological data, a file gone for a moment, a damaged report or progress
// file, a config of two documents or an absurd guess. One sensor never stops
// the others, and --resume never crashes nor keeps what it should rerun.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/network_config.h"
#include "apps/network_report.h"
#include "apps/network_resume.h"
#include "core/error.h"
#include "core/simulator.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

NetworkConfig ParseText(const std::string& yaml) {
  std::istringstream in(yaml);
  return ParseNetworkConfig(in, "site/net.yaml");
}

const char* kOneSensor =
    "map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n    model: sim180\n";

// Item 1a: a guess the searches cannot use is the config's error, at its
// line: a heading within kMaxHeadingDeg, as on the command line.
TEST(NetworkConfigGuess, HeadingsAndPositionsAreBounded) {
  for (const auto& [text, degrees] :
       std::vector<std::pair<std::string, double>>{
           {"450", 450.0}, {"-270", -270.0}, {"1e4", 1e4}}) {
    const NetworkConfig c = ParseText(std::string(kOneSensor) +
                                      "    guess: {theta_deg: " + text + "}\n");
    ASSERT_TRUE(c.sensors[0].guess.theta_rad) << text;
    EXPECT_NEAR(RadToDeg(*c.sensors[0].guess.theta_rad), degrees, 1e-9) << text;
  }
  for (const char* value : {"1e308", "-1e300", "10001"}) {
    EXPECT_TRUE(test::ThrowsInputError(
        [&] {
          ParseText(std::string(kOneSensor) +
                    "    guess: {theta_deg: " + value + "}\n");
        },
        {"site/net.yaml:6: theta_deg: must be a heading within +-10000"}))
        << value;
  }
  for (const char* value : {"1e9", "-2e8", "1e308"}) {
    EXPECT_TRUE(test::ThrowsInputError(
        [&] {
          ParseText(std::string(kOneSensor) + "    guess: {x: " + value +
                    ", y: 0}\n");
        },
        {"site/net.yaml:6: x: must be a position within +-1e8 m"}))
        << value;
  }
  // Not finite: refused by the reader, at the line.
  for (const char* value : {".nan", "nan", "inf", "-.inf", "1e999"}) {
    EXPECT_TRUE(test::ThrowsInputError(
        [&] {
          ParseText(std::string(kOneSensor) + "    guess: {x: 1, y: " + value +
                    "}\n");
        },
        {"site/net.yaml:6: y"}))
        << value;
  }
}

// Item 4: yaml-cpp's Load read the first document and dropped the rest.
TEST(NetworkConfigYaml, ASecondDocumentIsRefusedAtItsLine) {
  EXPECT_TRUE(test::ThrowsInputError(
      [&] { ParseText(std::string(kOneSensor) + "---\nmap: other.csv\n"); },
      {"site/net.yaml:6:", "second YAML document"}));
  EXPECT_TRUE(test::ThrowsInputError(
      [&] { ParseText("---\n" + std::string(kOneSensor) + "---\n"); },
      {"site/net.yaml:7:", "second YAML document"}));
  // One document, opened and closed by its markers, is one.
  EXPECT_EQ(
      ParseText("---\n" + std::string(kOneSensor) + "...\n").sensors.size(),
      1u);
}

// Item 5: the config and calibrate --loss fill one field, which one function
// resolves (issue 17: a config's 'none' once still trimmed ICP).
TEST(NetworkConfigLoss, EveryLossAsTheCommandLineAppliesIt) {
  for (const char* loss : {"trimmed", "huber", "cauchy", "none"}) {
    const NetworkConfig c =
        ParseText(std::string("loss: ") + loss + "\n" + kOneSensor);
    CalibrationOptions cli;
    ASSERT_TRUE(ParseLoss(loss, &cli.loss));
    EXPECT_EQ(c.options.loss, cli.loss) << loss;
    const CalibrationSettings from_config = ResolveSettings(c.options);
    const CalibrationSettings from_cli = ResolveSettings(cli);
    EXPECT_EQ(from_config.refiner.loss, from_cli.refiner.loss) << loss;
    EXPECT_EQ(from_config.icp.trim_sigmas, from_cli.icp.trim_sigmas) << loss;
  }
  // 'none' is the paper's method end to end: plain ICP, untrimmed.
  EXPECT_EQ(ResolveSettings(
                ParseText(std::string("loss: none\n") + kOneSensor).options)
                .icp.trim_sigmas,
            0.0);
  EXPECT_TRUE(test::ThrowsInputError(
      [&] { ParseText(std::string("loss: l1\n") + kOneSensor); },
      {"site/net.yaml:1: loss: 'l1' is not one of trimmed, huber, cauchy, "
       "none"}));
}

// A network of three sensors of the notched room on disk, as the command
// has them, and the command's steps with the fingerprints as it takes them.
class NetworkReliabilityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/network_reliability_test_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ + "/room.csv")
        << "x1,y1,x2,y2\n0,0,12,0\n12,0,12,8\n12,8,9,8\n9,8,9,9\n9,9,7,9\n"
           "7,9,7,8\n7,8,0,8\n0,8,0,0\n2,5,4,6.5\n";  // test::RoomMap
    WriteSensorScans("a", Pose2(4, 3, DegToRad(30)), 1);
    WriteSensorScans("b", Pose2(8.3, 2.7, DegToRad(140)), 2);
    WriteSensorScans("c", Pose2(10.5, 6.5, DegToRad(-120)), 3);
    std::ofstream(dir_ + "/net.yaml")
        << "map: room.csv\nsensors:\n"
           "  - name: a\n    scans: a.csv\n    model: sim180\n"
           "    guess: {x: 4.4, y: 2.7, theta_deg: 24}\n"
           "  - name: b\n    scans: b.csv\n    model: sim180\n"
           "    guess: {x: 8, y: 3, theta_deg: 135}\n"
           "  - name: c\n    scans: c.csv\n    model: sim180\n"
           "    guess: {x: 10, y: 6, theta_deg: -115}\n";
    config_ = LoadNetworkConfig(dir_ + "/net.yaml");
    map_ = LoadMap(config_.map_path);
    out_ = dir_ + "/report.json";
  }

  void WriteSensorScans(const std::string& name, const Pose2& pose,
                        uint64_t seed) {
    SimulatorOptions sim;
    sim.num_scans = 2;
    sim.seed = seed;
    std::ofstream out(dir_ + "/" + name + ".csv");
    WriteScans(Simulate(test::RoomMap(), pose, SensorModel::Sim180(), sim),
               out);
  }

  std::vector<nlohmann::json> Fingerprints() const {
    std::vector<nlohmann::json> fingerprints;
    for (size_t i = 0; i < config_.sensors.size(); ++i) {
      fingerprints.push_back(SensorFingerprint(config_, static_cast<int>(i),
                                               FileDigest(config_.map_path)));
    }
    return fingerprints;
  }

  // A run as RunNetwork does it, 'between' called after the fingerprints
  // are taken and before any sensor reads its files; writes the report.
  nlohmann::json Run(bool resume, const std::function<void()>& between) {
    const std::vector<nlohmann::json> fingerprints = Fingerprints();
    std::vector<nlohmann::json> recorded = fingerprints;
    ResumeState state;
    NetworkOptions options;
    options.calibration = config_.options;
    options.num_threads = 1;
    if (resume) {
      state = LoadResume(config_, fingerprints, out_);
      options.skip.resize(config_.sensors.size());
      for (size_t i = 0; i < state.kept.size(); ++i) {
        options.skip[i] = !state.kept[i].is_null();
      }
    }
    bool called = false;
    options.cancelled = [&] {
      if (!called && between) between();
      called = true;
      return false;
    };
    const std::string map_digest = FileDigest(config_.map_path);
    options.finished = [&](int i, const NetworkSensorResult& s) {
      recorded[i] =
          FingerprintAsRead(config_, i, map_digest, fingerprints[i], s);
    };
    const MapIndex index(map_, ResolveSettings(options.calibration).map_index);
    NetworkResult result = CalibrateNetwork(index, config_.sensors, options);
    for (size_t i = 0; i < state.kept.size(); ++i) {
      if (!state.kept[i].is_null()) {
        result.sensors[i] = ResultFromEntry(state.kept[i], config_.sensors[i],
                                            map_, config_.options, false);
      }
    }
    const nlohmann::json report =
        ResumedNetworkReport(config_, result, state, recorded);
    std::ofstream(out_) << DumpJson(report, 2) << "\n";
    state_ = state;
    return report;
  }

  std::string dir_;
  std::string out_;
  NetworkConfig config_;
  Map map_;
  ResumeState state_;
};

// Item 1b: whatever one sensor's scans hold, the others get their answers
// and the report is written.
TEST_F(NetworkReliabilityTest, PathologicalScansFailOnlyTheirSensor) {
  // Ranges of 1e-300 m, a sweep of beams all at the sensor (once a SIGSEGV
  // in Ceres' covariance): whatever b's verdict, the others have theirs.
  std::string tiny = "scan,angle_deg,range_m\n";
  for (int k = 0; k < 2; ++k) {
    for (int i = -90; i <= 90; ++i) {
      tiny += std::to_string(k) + "," + std::to_string(i) + ",1e-300\n";
    }
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"all_nan", "scan,angle_deg,range_m\n0,-90,nan\n0,0,nan\n0,90,nan\n"},
      {"empty", ""},
      {"header_only", "scan,angle_deg,range_m\n"},
      // Bytes of no UTF-8 in a field the reason quotes: the report's JSON
      // would throw on them.
      {"latin1", "scan,angle_deg,range_m\n0,0,1\xe9\n"},
      {"tiny", tiny},
  };
  for (const auto& [name, text] : cases) {
    std::ofstream(dir_ + "/b.csv", std::ios::binary | std::ios::trunc) << text;
    const nlohmann::json report = Run(false, nullptr);
    EXPECT_EQ(report["sensors"][0]["status"], "ok") << name;
    if (name != "tiny") {
      EXPECT_EQ(report["sensors"][1]["status"], "failed") << name;
      EXPECT_FALSE(report["sensors"][1]["reason"].get<std::string>().empty())
          << name;
      EXPECT_EQ(report["summary"]["failed"], 1) << name;
    }
    EXPECT_EQ(report["sensors"][2]["status"], "ok") << name;
    // Written, and read back as JSON.
    EXPECT_FALSE(
        nlohmann::json::parse(ReadAll(out_), nullptr, false).is_discarded())
        << name;
  }
}

// Item 2: a scans file missing for a moment, while its sensor read it, is
// not a verdict: the intact file's --resume reruns the sensor.
TEST_F(NetworkReliabilityTest, AFileGoneForAMomentIsRerunOnResume) {
  const std::string scans = dir_ + "/b.csv", aside = dir_ + "/b.csv.aside";
  const nlohmann::json first = Run(false, [&] { fs::rename(scans, aside); });
  fs::rename(aside, scans);  // back, as it was when the run started
  EXPECT_EQ(first["sensors"][1]["status"], "failed");
  EXPECT_NE(first["sensors"][1]["reason"].get<std::string>().find(
                "cannot open scans file"),
            std::string::npos);
  // Before: the fingerprint of the intact file, which --resume then kept.
  EXPECT_TRUE(first["sensors"][1]["fingerprint"].is_null());
  EXPECT_FALSE(first["sensors"][0]["fingerprint"].is_null());

  const nlohmann::json resumed = Run(true, nullptr);
  EXPECT_TRUE(state_.kept[1].is_null());
  EXPECT_EQ(state_.why_rerun[1],
            "its files could not be read, or changed while it ran");
  EXPECT_FALSE(state_.kept[0].is_null());
  EXPECT_FALSE(state_.kept[2].is_null());
  EXPECT_EQ(resumed["sensors"][1]["status"], "ok");
  EXPECT_FALSE(resumed["sensors"][1]["fingerprint"].is_null());
}

// Item 2: a file changed while its sensor ran: what was read is unknown.
TEST_F(NetworkReliabilityTest, AFileChangedDuringTheRunIsNotFinal) {
  const nlohmann::json first = Run(false, [&] {
    WriteSensorScans("c", Pose2(10.5, 6.5, DegToRad(-120)), 99);
  });
  EXPECT_EQ(first["sensors"][2]["status"], "ok");
  EXPECT_TRUE(first["sensors"][2]["fingerprint"].is_null());
  Run(true, nullptr);
  EXPECT_TRUE(state_.kept[2].is_null());
  EXPECT_FALSE(state_.kept[0].is_null());
}

// Item 3: a damaged report reruns the sensor of each damaged entry; it
// neither crashes (nlohmann's type_error) nor loses the others.
TEST_F(NetworkReliabilityTest, IllTypedReportEntriesAreRerun) {
  const nlohmann::json whole = Run(false, nullptr);
  ASSERT_EQ(whole["summary"]["ok"], 3) << whole.dump(2);
  const std::vector<std::pair<const char*, nlohmann::json>> damages = {
      {"pose", "here"},
      {"e_pp_mm", "small"},
      {"candidates", 7},
      {"beams", nlohmann::json::array({1, 2})},
      {"covariance", {{"matrix", {{1, 0}, {0, 1}}}}},
      {"converged", "yes"},
      {"runtime_s", "fast"},
      {"icp_path", {{{"x", "a"}}}},
      {"unobservable", "none"},
      {"std", 3},
  };
  for (const auto& [key, value] : damages) {
    nlohmann::json report = whole;
    report["sensors"][1][key] = value;
    std::ofstream(out_) << report.dump(2) << "\n";
    ResumeState state;
    ASSERT_NO_THROW(state = LoadResume(config_, Fingerprints(), out_)) << key;
    EXPECT_FALSE(state.kept[0].is_null()) << key;
    EXPECT_TRUE(state.kept[1].is_null()) << key;
    EXPECT_NE(state.why_rerun[1].find("its entry is damaged"),
              std::string::npos)
        << key << ": " << state.why_rerun[1];
    EXPECT_FALSE(state.kept[2].is_null()) << key;
  }
  // And the command's resume of such a report is the whole report.
  nlohmann::json report = whole;
  report["sensors"][1]["pose"] = "here";
  std::ofstream(out_) << report.dump(2) << "\n";
  const nlohmann::json resumed = Run(true, nullptr);
  EXPECT_EQ(resumed["sensors"][1]["status"], "ok");
  EXPECT_TRUE(resumed["sensors"][1]["pose"].is_object());
}

// Item 3: the progress file's damage: an entry naming another sensor, a
// corrupt line in the middle.
TEST_F(NetworkReliabilityTest, DamagedProgressLinesLoseNothingElse) {
  const nlohmann::json whole = Run(false, nullptr);
  fs::remove(out_);
  {
    ProgressFile progress(out_, config_);
    // Line 2: 'b' holds a's entry: before, a's result stood for b too, and
    // the report had two sensors named a.
    nlohmann::json a_as_b = whole["sensors"][0];
    a_as_b["fingerprint"] = whole["sensors"][1]["fingerprint"];
    progress.Append({{"name", "b"}, {"entry", a_as_b}});
    progress.Append({{"name", "a"}, {"entry", whole["sensors"][0]}});
  }
  {
    // A corrupt line in the middle, then c's: before, c was lost with it.
    std::ofstream out(ProgressPath(out_), std::ios::app);
    out << "{\"name\": \"x\", \"entr\n";
    out << nlohmann::json({{"name", "c"}, {"entry", whole["sensors"][2]}})
               .dump()
        << "\n";
  }
  ResumeState state = LoadResume(config_, Fingerprints(), out_);
  EXPECT_FALSE(state.kept[0].is_null());
  EXPECT_TRUE(state.kept[1].is_null());
  EXPECT_EQ(state.why_rerun[1], "its progress line is damaged");
  EXPECT_FALSE(state.kept[2].is_null()) << state.why_rerun[2];

  const nlohmann::json resumed = Run(true, nullptr);
  ASSERT_EQ(resumed["sensors"].size(), 3u);
  EXPECT_EQ(resumed["sensors"][0]["name"], "a");
  EXPECT_EQ(resumed["sensors"][1]["name"], "b");
  EXPECT_EQ(resumed["sensors"][2]["name"], "c");
  EXPECT_EQ(resumed["summary"]["ok"], 3);
}

// The command itself, as a user meets it.
struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

CommandRun Lrfcal(const std::string& args, const std::string& dir) {
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  const std::string command =
      std::string(LRFCAL_BINARY) + " " + args + " >" + out + " 2>" + err;
  CommandRun run;
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

TEST_F(NetworkReliabilityTest, TheCommandWritesItsReportWhateverOneSensor) {
  // Bytes of no UTF-8 in b's reason: before, nlohmann's dump threw and the
  // command died without a report.
  std::ofstream(dir_ + "/b.csv", std::ios::trunc)
      << "scan,angle_deg,range_m\n0,0,1\xe9\n";
  const std::string args =
      "network --threads=1 --config=" + dir_ + "/net.yaml --out=" + out_;
  CommandRun run = Lrfcal(args, dir_);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json report = nlohmann::json::parse(ReadAll(out_));
  EXPECT_EQ(report["sensors"][0]["status"], "ok");
  EXPECT_EQ(report["sensors"][1]["status"], "failed");
  EXPECT_EQ(report["sensors"][2]["status"], "ok");

  // An ill-typed entry: before, --resume died of a type_error, every time.
  report["sensors"][0]["beams"] = "many";
  std::ofstream(out_) << report.dump(2) << "\n";
  run = Lrfcal(args + " --resume", dir_);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("a rerun (its entry is damaged"), std::string::npos)
      << run.err;
  report = nlohmann::json::parse(ReadAll(out_));
  EXPECT_EQ(report["sensors"][0]["status"], "ok");
  EXPECT_TRUE(report["sensors"][0]["beams"].is_object());
}

TEST_F(NetworkReliabilityTest, TheCommandRefusesAHeadingNoOneMeans) {
  // Before: 1e308 degrees reached ICP as 1.7e306 rad, a glog CHECK (exit
  // 134, no report). Now the config's mistake, at its line.
  std::ofstream(dir_ + "/net.yaml", std::ios::trunc)
      << "map: room.csv\nsensors:\n"
         "  - name: a\n    scans: a.csv\n    model: sim180\n"
         "    guess: {x: 4.4, y: 2.7, theta_deg: 1e308}\n"
         "  - name: b\n    scans: b.csv\n    model: sim180\n"
         "    guess: {x: 8, y: 3, theta_deg: 135}\n";
  const CommandRun run = Lrfcal(
      "network --threads=1 --config=" + dir_ + "/net.yaml --out=" + out_, dir_);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("net.yaml:6: theta_deg: must be a heading"),
            std::string::npos)
      << run.err;
}

TEST_F(NetworkReliabilityTest, TheCommandRefusesASecondDocument) {
  std::ofstream(dir_ + "/net.yaml", std::ios::app) << "---\nmap: other.csv\n";
  const CommandRun run = Lrfcal("network --config=" + dir_ + "/net.yaml", dir_);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir_ + "/net.yaml:15: a second YAML document"),
            std::string::npos)
      << run.err;
}

}  // namespace
}  // namespace lrfcal
