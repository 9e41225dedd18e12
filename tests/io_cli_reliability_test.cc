// The command line's files as a hostile user gives them: --out naming an
// input, a device or a symlink; a FIFO for an input; a path with a newline;
// a name at NAME_MAX. Runs the built binary.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string TempDir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/lrfcal_io_cli_test_XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  return dir;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempDir() + "/" + name;
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Runs lrfcal with 'args' (split by the shell), killed after 60 s: a run
// that blocks fails its test instead of hanging the suite.
CommandRun Lrfcal(const std::string& args) {
  const std::string out = TempDir() + "/stdout", err = TempDir() + "/stderr";
  const std::string command = "timeout -s KILL 60 " +
                              std::string(LRFCAL_BINARY) + " " + args + " >" +
                              out + " 2>" + err;
  CommandRun run;
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

int Lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const char* kRoom =
    "x1,y1,x2,y2\n0,0,12,0\n12,0,12,8\n12,8,9,8\n9,8,9,9\n9,9,7,9\n7,9,7,8\n"
    "7,8,0,8\n0,8,0,0\n3,5,5,6.5\n";

// A room and two sweeps of it, in a folder of the test's own.
struct Inputs {
  std::string dir, map, scans;
};

Inputs MakeInputs(const std::string& name) {
  Inputs in;
  in.dir = TempDir() + "/" + name;
  in.map = WriteTemp(name + "/room.csv", kRoom);
  in.scans = in.dir + "/scans.csv";
  const CommandRun sim = Lrfcal("simulate --map=" + in.map +
                                " --pose=4,3,30 --sweeps=2 --out=" + in.scans);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  return in;
}

// Runs 'args', expects exit 2 with one line naming 'flag' and 'input',
// and 'input' as it was.
void ExpectRefused(const std::string& args, const std::string& flag,
                   const std::string& input) {
  const std::string before = ReadAll(input);
  const CommandRun run = Lrfcal(args);
  EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_TRUE(Contains(run.err, "--" + flag + ": ")) << run.err;
  EXPECT_TRUE(Contains(run.err, "'" + input + "'")) << run.err;
  EXPECT_EQ(ReadAll(input), before) << input << " was overwritten";
}

TEST(IoCli, CalibrateOutputsNamingAnInputAreRefused) {
  const Inputs in = MakeInputs("calibrate");
  const std::string calibrate = "calibrate --map=" + in.map +
                                " --scans=" + in.scans +
                                " --x=4.5 --y=2.6 --theta_deg=24";
  ExpectRefused(calibrate + " --out=" + in.scans, "out", in.scans);
  ExpectRefused(calibrate + " --out=" + in.dir + "/./room.csv", "out", in.map);
  // By identity: a hard link, a symlink.
  ASSERT_EQ(link(in.map.c_str(), (in.dir + "/room.png").c_str()), 0);
  ExpectRefused(calibrate + " --plot=" + in.dir + "/room.png", "plot", in.map);
  ASSERT_EQ(symlink("scans.csv", (in.dir + "/link.json").c_str()), 0);
  ExpectRefused(calibrate + " --out=" + in.dir + "/link.json", "out", in.scans);
  const std::string model =
      WriteTemp("calibrate/model.yaml",
                "fov_deg: 180\nstd_m: 0.05\nmax_range_m: 30\nmin_range_m: "
                "0.1\nlinear_resolution_m: 0.001\nangular_resolution_deg: 1\n");
  ExpectRefused(calibrate + " --sensor=" + model + " --out=" + model, "out",
                model);
  // The plot onto the report.
  const CommandRun both = Lrfcal(calibrate + " --out=" + in.dir +
                                 "/r.png --plot=" + in.dir + "/./r.png");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_TRUE(Contains(both.err, "--plot: ")) << both.err;
  // Other names still work.
  const CommandRun ok = Lrfcal(calibrate + " --out=" + in.dir + "/r.json");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(IoCli, SimulateAndFeaturesOutNamingAnInputAreRefused) {
  const Inputs in = MakeInputs("simulate");
  ExpectRefused("simulate --map=" + in.map + " --pose=4,3,30 --out=" + in.map,
                "out", in.map);
  ASSERT_EQ(symlink(in.map.c_str(), (in.dir + "/map_link.csv").c_str()), 0);
  ExpectRefused("simulate --map=" + in.dir + "/map_link.csv --pose=4,3,30 " +
                    "--out=" + in.map,
                "out", in.dir + "/map_link.csv");
  ExpectRefused("features --scans=" + in.scans + " --out=" + in.scans, "out",
                in.scans);
}

TEST(IoCli, NetworkOutputsNamingAnInputAreRefused) {
  const Inputs in = MakeInputs("network");
  const std::string config =
      WriteTemp("network/net.yaml",
                "map: room.csv\nsensors:\n  - name: a\n    scans: scans.csv\n"
                "    model: sim180\n    guess: {x: 4.5, y: 2.6, theta_deg: "
                "24}\n");
  ExpectRefused("network --config=" + config + " --out=" + config, "out",
                config);
  ExpectRefused(
      "network --config=" + config + " --out=" + in.dir + "/./room.csv", "out",
      in.map);
  ExpectRefused("network --config=" + config + " --out=" + in.scans, "out",
                in.scans);
  // The progress file <out>.partial, and a sensor's plot.
  ASSERT_EQ(link(config.c_str(), (in.dir + "/r.json.partial").c_str()), 0);
  ExpectRefused("network --config=" + config + " --out=" + in.dir + "/r.json",
                "out", config);
  fs::create_directories(in.dir + "/plots");
  ASSERT_EQ(link(in.scans.c_str(), (in.dir + "/plots/a.png").c_str()), 0);
  ExpectRefused(
      "network --config=" + config + " --plot_dir=" + in.dir + "/plots",
      "plot_dir", in.scans);
}

TEST(IoCli, OutOntoADeviceWritesItAndADiskFullExits2) {
  const Inputs in = MakeInputs("device");
  const std::string simulate =
      "simulate --map=" + in.map + " --pose=4,3,30 --out=";
  // Our own /dev/null in the test's folder, never the real one.
  const std::string null = in.dir + "/null";
  if (mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    const CommandRun run = Lrfcal(simulate + null);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::is_character_file(null)) << "replaced by a file";
  }
  if (fs::is_character_file("/dev/full")) {
    // Through a link of ours, so that not even a rename could touch it.
    const std::string full = in.dir + "/full.csv";
    ASSERT_EQ(symlink("/dev/full", full.c_str()), 0);
    const CommandRun run = Lrfcal(simulate + full);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
    EXPECT_TRUE(Contains(run.err, full + ": ")) << run.err;
    EXPECT_TRUE(Contains(run.err, "No space left on device")) << run.err;
    EXPECT_TRUE(fs::is_symlink(full));
  }
  // A mode of 600 stays 600.
  const std::string secret = WriteTemp("device/secret.csv", "");
  fs::permissions(secret, fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_EQ(Lrfcal(simulate + secret).exit_code, 0);
  EXPECT_EQ(fs::status(secret).permissions(),
            fs::perms::owner_read | fs::perms::owner_write);
  // A 255-byte name, NAME_MAX, is a valid name.
  const std::string longest = in.dir + "/" + std::string(251, 's') + ".csv";
  const CommandRun run = Lrfcal(simulate + longest);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(ReadAll(longest).empty());
}

TEST(IoCli, AFifoGivenAsAnInputIsRefusedAtOnce) {
  const Inputs in = MakeInputs("fifo");
  const std::string fifo = in.dir + "/pipe.csv";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string yaml_fifo = in.dir + "/pipe.yaml";
  ASSERT_EQ(mkfifo(yaml_fifo.c_str(), 0600), 0);
  for (const std::string& args :
       {"calibrate --map=" + in.map + " --scans=" + fifo + " --x=4 --y=3",
        "simulate --map=" + fifo + " --pose=4,3,30 --out=" + in.dir + "/s.csv",
        "network --config=" + yaml_fifo}) {
    const CommandRun run = Lrfcal(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.err;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
    EXPECT_TRUE(Contains(run.err, "pipe")) << run.err;
  }
  // A sensor's scans a FIFO: that sensor fails, the others run, nothing
  // blocks (its fingerprint for the report reads no FIFO either).
  const std::string config = WriteTemp(
      "fifo/net.yaml",
      "map: room.csv\nsensors:\n  - name: a\n    scans: scans.csv\n"
      "    model: sim180\n    guess: {x: 4.5, y: 2.6, theta_deg: 24}\n"
      "  - name: piped\n    scans: pipe.csv\n    model: sim180\n"
      "    guess: {x: 4.5, y: 2.6, theta_deg: 24}\n");
  const CommandRun run =
      Lrfcal("network --config=" + config + " --out=" + in.dir + "/r.json");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(Contains(ReadAll(in.dir + "/r.json"), "scans file is a pipe"))
      << run.out;
}

TEST(IoCli, APathWithANewlineIsOneErrorLine) {
  const Inputs in = MakeInputs("newline");
  // The shell keeps a newline inside single quotes.
  const CommandRun run =
      Lrfcal("simulate --map='" + in.dir +
             "/no\nsuch.csv' --pose=4,3,30 --out=" + in.dir + "/s.csv");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_TRUE(Contains(run.err, "no\\nsuch.csv")) << run.err;
}

}  // namespace
