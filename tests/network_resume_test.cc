#include "apps/network_resume.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/network_report.h"
#include "core/error.h"
#include "core/simulator.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

// 'report' without the clock's keys and the interrupted flag.
nlohmann::json WithoutTimings(nlohmann::json report) {
  if (report.is_object()) {
    report.erase("timings_s");
    report.erase("runtime_s");
    report.erase("interrupted");
    for (auto& [key, value] : report.items()) value = WithoutTimings(value);
  } else if (report.is_array()) {
    for (nlohmann::json& value : report) value = WithoutTimings(value);
  }
  return report;
}

// A network of three sensors of the notched room, files on disk as the
// command has them, and the steps of `lrfcal network --out --resume`.
class NetworkResumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/network_resume_test_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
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
           "    guess: {x: 8, y: 3}\n"
           "  - name: c\n    scans: c.csv\n    model: sim180\n";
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
    const std::string map_digest = FileDigest(config_.map_path);
    for (size_t i = 0; i < config_.sensors.size(); ++i) {
      fingerprints.push_back(
          SensorFingerprint(config_, static_cast<int>(i), map_digest));
    }
    return fingerprints;
  }

  // A run as the command makes it (RunNetworkJob): resumed when 'resume',
  // stopped once 'stop_after' sensors finished (-1: never); returns the
  // report it wrote, and its notes in 'notes'.
  nlohmann::json Run(bool resume, int stop_after,
                     std::string* notes = nullptr) {
    NetworkJobOptions job;
    job.out_path = out_;
    job.resume = resume;
    job.num_threads = 1;  // in order: the first sensor finishes first
    std::atomic<int> finished{0};
    job.progress = [&](int done, int) { finished = done; };
    job.cancelled = [&] { return stop_after >= 0 && finished >= stop_after; };
    std::string told;
    job.note = [&](const std::string& text) { told += text + "\n"; };
    RunNetworkJob(config_, map_, FileDigest(config_.map_path), job);
    if (notes != nullptr) *notes = told;
    std::ifstream in(out_);
    return nlohmann::json::parse(in);
  }

  std::string dir_;
  std::string out_;
  NetworkConfig config_;
  Map map_;
};

TEST_F(NetworkResumeTest, InterruptedThenResumedIsTheUninterruptedReport) {
  const nlohmann::json whole = Run(false, -1);
  ASSERT_EQ(whole["summary"]["ok"], 3) << whole.dump(2);
  EXPECT_EQ(whole["interrupted"], false);
  EXPECT_EQ(whole["summary"]["not_run"], 0);

  const nlohmann::json stopped = Run(false, 1);
  EXPECT_EQ(stopped["interrupted"], true);
  EXPECT_EQ(stopped["sensors"][0]["status"], "ok");
  for (int i : {1, 2}) {
    EXPECT_EQ(stopped["sensors"][i]["status"], "not_run");
    EXPECT_EQ(stopped["sensors"][i]["reason"], "interrupted");
    EXPECT_TRUE(stopped["sensors"][i]["pose"].is_null());
  }
  EXPECT_EQ(stopped["summary"]["not_run"], 2);

  std::string notes;
  const nlohmann::json resumed = Run(true, -1, &notes);
  EXPECT_NE(notes.find("1 of 3 sensors kept; b rerun (did not finish)"),
            std::string::npos)
      << notes;
  EXPECT_EQ(resumed["interrupted"], false);
  // The run left no progress file: the report holds it all.
  EXPECT_FALSE(std::filesystem::exists(ProgressPath(out_)));
  // Byte for byte, but for the clock.
  EXPECT_EQ(WithoutTimings(resumed).dump(2), WithoutTimings(whole).dump(2));
  // The kept entry as it was, timings and all.
  EXPECT_EQ(resumed["sensors"][0], stopped["sensors"][0]);

  // All final now: a second resume runs nothing and changes nothing.
  const nlohmann::json again = Run(true, 0, &notes);
  EXPECT_NE(notes.find("3 of 3 sensors kept"), std::string::npos) << notes;
  // Every entry kept as it was, timings and all.
  EXPECT_EQ(again["sensors"].dump(2), resumed["sensors"].dump(2));
  EXPECT_EQ(WithoutTimings(again).dump(2), WithoutTimings(whole).dump(2));
}

TEST_F(NetworkResumeTest, AChangedScansFileRerunsItsSensor) {
  Run(false, -1);
  WriteSensorScans("b", Pose2(8.3, 2.7, DegToRad(140)), 99);
  const std::vector<nlohmann::json> fingerprints = Fingerprints();
  const ResumeState state = LoadResume(config_, fingerprints, out_);
  EXPECT_FALSE(state.kept[0].is_null());
  EXPECT_TRUE(state.kept[1].is_null());
  EXPECT_EQ(state.why_rerun[1], "its inputs changed");
  EXPECT_FALSE(state.kept[2].is_null());

  // The guess is an input too, and so is the map: every sensor's.
  config_.sensors[2].guess.x = 10.0;
  EXPECT_TRUE(LoadResume(config_, Fingerprints(), out_).kept[2].is_null());
  std::ofstream(config_.map_path, std::ios::app) << "1,1,2,1\n";
  for (const nlohmann::json& kept :
       LoadResume(config_, Fingerprints(), out_).kept) {
    EXPECT_TRUE(kept.is_null());
  }
}

TEST_F(NetworkResumeTest, AReportOfAnotherNetworkIsRefused) {
  Run(false, -1);
  NetworkConfig other = config_;
  other.path = dir_ + "/other.yaml";
  EXPECT_TRUE(test::ThrowsInputError(
      [&] { LoadResume(other, Fingerprints(), out_); },
      {"report.json", "is the report of config", "other.yaml"}));
  other = config_;
  other.map_path = dir_ + "/other_map.csv";
  EXPECT_TRUE(
      test::ThrowsInputError([&] { LoadResume(other, Fingerprints(), out_); },
                             {"report.json", "on map"}));
  std::ofstream(out_) << "[1, 2]\n";
  EXPECT_TRUE(
      test::ThrowsInputError([&] { LoadResume(config_, Fingerprints(), out_); },
                             {"report.json", "is not a network report"}));
}

TEST_F(NetworkResumeTest, AProgressFileOfAKilledRunIsResumedFrom) {
  const nlohmann::json whole = Run(false, -1);
  std::filesystem::remove(out_);
  {
    // As a run killed outright leaves it: two entries, the last line cut.
    ProgressFile progress(out_, config_);
    progress.Append({{"name", "a"}, {"entry", whole["sensors"][0]}});
    progress.Append({{"name", "c"}, {"entry", whole["sensors"][2]}});
  }
  std::ofstream(ProgressPath(out_), std::ios::app)
      << "{\"name\": \"b\", \"entry\": {\"sta";
  const ResumeState state = LoadResume(config_, Fingerprints(), out_);
  EXPECT_TRUE(state.found);
  EXPECT_FALSE(state.kept[0].is_null());
  EXPECT_TRUE(state.kept[1].is_null());
  EXPECT_FALSE(state.kept[2].is_null());
  ProgressFile progress(out_, config_);
  progress.Remove();
  EXPECT_FALSE(std::filesystem::exists(ProgressPath(out_)));
  // Nothing to resume from: every sensor runs.
  const ResumeState none = LoadResume(config_, Fingerprints(), out_);
  EXPECT_FALSE(none.found);
  for (const nlohmann::json& kept : none.kept) EXPECT_TRUE(kept.is_null());
}

TEST(FileDigest, SizeAndHashOfTheBytesOrAbsent) {
  const std::string path = ::testing::TempDir() + "/file_digest_test.txt";
  std::ofstream(path) << "abc";
  // FNV-1a 64 of "abc".
  EXPECT_EQ(FileDigest(path), "size 3 fnv1a64 e71fa2190541574b");
  EXPECT_EQ(FileDigest(path + ".missing"), "absent");
}

}  // namespace
}  // namespace lrfcal
