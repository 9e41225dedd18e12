// Issue 14's bounds: what the searches derive from a map (rasters, sampled
// points, nearest-wall queries) is bounded by where the sensor can be and by
// stated caps, not by the map's extent or its wall count. The command-line
// cases run the built binary under a 1 GB address-space limit and a
// timeout, so that the code before the fix fails them by bad_alloc or by
// time, without taking the test machine's memory.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/internal/distance_field.h"
#include "core/internal/map_index.h"
#include "core/map.h"

namespace lrfcal {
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
    char pattern[] = "/tmp/lrfcal_bounds_test_XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  return dir;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The address-space limit the commands run under: 1 GB, 40 times what the
// room's calibration takes. AddressSanitizer reserves terabytes of shadow
// address space at start, so under it there is none, and the caps alone
// bound the memory.
#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kAddressSpaceLimit = "";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr const char* kAddressSpaceLimit = "";
#else
constexpr const char* kAddressSpaceLimit = "ulimit -v 1000000; ";
#endif
#else
constexpr const char* kAddressSpaceLimit = "ulimit -v 1000000; ";
#endif

// Runs lrfcal with 'args' under kAddressSpaceLimit and a timeout of
// 'seconds'; 124 is a timeout.
CommandRun Lrfcal(const std::string& args, int seconds = 60) {
  const std::string out = TempDir() + "/stdout", err = TempDir() + "/stderr";
  const std::string command = std::string(kAddressSpaceLimit) +
                              "exec timeout " + std::to_string(seconds) +
                              " " LRFCAL_BINARY " " + args + " >" + out +
                              " 2>" + err;
  CommandRun run;
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

// A 12 m x 9 m room, as lrfcal_cli_test's.
const char* kRoomWalls =
    "0,0,12,0\n12,0,12,8\n12,8,9,8\n9,8,9,9\n9,9,7,9\n7,9,7,8\n"
    "7,8,0,8\n0,8,0,0\n3,5,5,6.5\n";

// The room's walls scaled by 'scale', as "x1,y1,x2,y2" lines.
std::string RoomScaled(double scale) {
  std::istringstream in(kRoomWalls);
  std::ostringstream out;
  out << "x1,y1,x2,y2\n";
  double a, b, c, d;
  char comma;
  while (in >> a >> comma >> b >> comma >> c >> comma >> d) {
    out << a * scale << "," << b * scale << "," << c * scale << "," << d * scale
        << "\n";
  }
  return out.str();
}

// The room's scans at (4, 3, 30 deg), simulated once.
std::string RoomScans() {
  static const std::string scans = [] {
    const std::string map = WriteTemp("room.csv", RoomScaled(1.0));
    const std::string path = TempDir() + "/room_scans.csv";
    const CommandRun run =
        Lrfcal("simulate --map=" + map +
               " --pose=4,3,30 --sweeps=10 --seed=1 --out=" + path);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return path;
  }();
  return scans;
}

// The room and one wall 900 km away.
std::string StrayWallMap() {
  return WriteTemp("stray.csv", RoomScaled(1.0) + "900000,0,900010,0\n");
}

// The summary line's pose is the simulated (4, 3) within 5 cm.
void ExpectRoomPose(const CommandRun& run) {
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const size_t at = run.out.find("pose (");
  ASSERT_NE(at, std::string::npos) << run.out << run.err;
  double x = 0.0, y = 0.0;
  ASSERT_EQ(std::sscanf(run.out.c_str() + at, "pose (%lf, %lf", &x, &y), 2);
  EXPECT_NEAR(x, 4.0, 0.05) << run.out;
  EXPECT_NEAR(y, 3.0, 0.05) << run.out;
}

TEST(BoundsCli, AStrayWallFarAwayDoesNotMatterWithAGuess) {
  // Before: every search's raster spanned the 900 km (3 GB in 15 s).
  ExpectRoomPose(Lrfcal("calibrate --map=" + StrayWallMap() + " --scans=" +
                        RoomScans() + " --x=4.5 --y=3.5 --theta_deg=35"));
  ExpectRoomPose(Lrfcal("calibrate --map=" + StrayWallMap() +
                        " --scans=" + RoomScans() + " --x=4.5 --y=3.5"));
}

TEST(BoundsCli, AStrayWallFarAwayDoesNotMatterWithoutAGuess) {
  // Before: bad_alloc in the branch and bound, and the grid search scanned
  // positions over 900 km.
  for (const char* method : {"auto", "bnb", "grid"}) {
    SCOPED_TRACE(method);
    ExpectRoomPose(Lrfcal("calibrate --map=" + StrayWallMap() +
                          " --scans=" + RoomScans() + " --method=" + method));
  }
  ExpectRoomPose(Lrfcal("calibrate --map=" + StrayWallMap() +
                        " --scans=" + RoomScans() + " --theta_deg=35"));
}

// One clear line naming the map, exit 2.
void ExpectMapError(const CommandRun& run, const std::string& map,
                    const std::string& what) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("error: " + map + ":"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(what), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("bad_alloc"), std::string::npos) << run.err;
}

TEST(BoundsCli, AMapInMillimetresIsAClearError) {
  const std::string map = WriteTemp("room_mm.csv", RoomScaled(1000.0));
  // Its 42 km of walls: the global search's raster over 12 km x 9 km is
  // over its cap, an error that names the likely unit.
  ExpectMapError(Lrfcal("calibrate --map=" + map + " --scans=" + RoomScans()),
                 map, "millimetres");
  // Three times that, 126 km of walls, is also over the sampling cap at 50
  // points per metre: sampled thinner (and said so) when no density was
  // asked for, refused at that cap when one was.
  const std::string big = WriteTemp("room_3000.csv", RoomScaled(3000.0));
  const CommandRun thinned =
      Lrfcal("calibrate --map=" + big + " --scans=" + RoomScans());
  ExpectMapError(thinned, big, "millimetres");
  EXPECT_NE(thinned.err.find("points per metre, not 50"), std::string::npos)
      << thinned.err;
  ExpectMapError(Lrfcal("calibrate --map=" + big + " --scans=" + RoomScans() +
                        " --points_per_metre=50"),
                 big, "over the 5 million the map index holds");
  // Sampled sparsely, the search's raster of 12 km x 9 km is over its cap.
  ExpectMapError(Lrfcal("calibrate --map=" + map + " --scans=" + RoomScans() +
                        " --points_per_metre=0.1"),
                 map, "MiB a raster may take");
}

TEST(BoundsCli, ADxfInMillimetresLabelledMetresIsAClearError) {
  std::istringstream in(RoomScaled(1000.0));
  std::string line;
  std::getline(in, line);  // header
  std::ostringstream entities;
  int handle = 1;
  while (std::getline(in, line)) {
    double a, b, c, d;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &a, &b, &c, &d) != 4)
      continue;
    entities << "0\nLINE\n5\n"
             << std::hex << handle++ << std::dec << "\n8\n0\n10\n"
             << a << "\n20\n"
             << b << "\n11\n"
             << c << "\n21\n"
             << d << "\n";
  }
  const std::string map =
      WriteTemp("room_mm.dxf",
                "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n6\n0\nENDSEC\n"
                "0\nSECTION\n2\nENTITIES\n" +
                    entities.str() + "0\nENDSEC\n0\nEOF\n");
  ExpectMapError(Lrfcal("calibrate --map=" + map + " --scans=" + RoomScans()),
                 map, "millimetres");
}

TEST(BoundsCli, ARosMapOf100MetreCellsIsAClearError) {
  // A 60 x 60 grid with an outline of occupied cells: at resolution 100 a
  // 6 km square, 24 km of walls.
  std::ostringstream pgm;
  pgm << "P2\n60 60\n255\n";
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      const bool wall = x == 0 || y == 0 || x == 59 || y == 59;
      pgm << (wall ? 0 : 254) << (x == 59 ? "\n" : " ");
    }
  }
  WriteTemp("square.pgm", pgm.str());
  const std::string map = WriteTemp(
      "square.yaml",
      "image: square.pgm\nresolution: 100\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ExpectMapError(Lrfcal("calibrate --map=" + map + " --scans=" + RoomScans()),
                 map, "MiB a raster may take");
}

TEST(BoundsCli, AHugeCircleAndAHugeDensityAreClearErrors) {
  // Before: 6.5 GB in 15 s (radius 900 km), and 7.5 GB. Now a radius of
  // 900 km spans more than any one site, and one of 400 km, within that,
  // samples to more points than the index holds.
  auto circle = [](const std::string& radius) {
    return WriteTemp(
        "circle.dxf",
        "0\nSECTION\n2\nENTITIES\n0\nCIRCLE\n5\n1\n8\n0\n10\n0\n20\n"
        "0\n40\n" +
            radius + "\n0\nENDSEC\n0\nEOF\n");
  };
  ExpectMapError(
      Lrfcal("calibrate --map=" + circle("900000") + " --scans=" + RoomScans()),
      circle("900000"), "over the 1000 km of any one site");
  ExpectMapError(
      Lrfcal("calibrate --map=" + circle("400000") + " --scans=" + RoomScans()),
      circle("400000"), "points");
  const CommandRun dense =
      Lrfcal("calibrate --map=" + WriteTemp("room.csv", RoomScaled(1.0)) +
             " --scans=" + RoomScans() + " --points_per_metre=1e9");
  EXPECT_EQ(dense.exit_code, 2) << dense.err;
  EXPECT_NE(dense.err.find("points_per_metre must be in (0, 1000]"),
            std::string::npos)
      << dense.err;
}

TEST(BoundsCli, ManyTinyWallsWithAnotherRoomsScansFinish) {
  // 160,000 walls of a centimetre on a 1 m lattice over 400 m x 400 m, and
  // the room's scans, which match nothing there. Before: every wall end
  // scanned every wall for T-junctions (5e10 distances; over 20 minutes at
  // a million walls).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(0.0, 0.5);
  std::ostringstream walls;
  walls << "x1,y1,x2,y2\n";
  for (int i = 0; i < 400; ++i) {
    for (int j = 0; j < 400; ++j) {
      const double x = i + jitter(rng), y = j + jitter(rng);
      walls << x << "," << y << "," << x + 0.01 << "," << y << "\n";
    }
  }
  const std::string map = WriteTemp("tiny.csv", walls.str());
  const CommandRun run = Lrfcal(
      "calibrate --map=" + map + " --scans=" + RoomScans() + " --x=200 --y=200",
      120);
  // Not a pose to use, said so: exit 1 (or 2 naming the map), not a
  // timeout or a crash.
  EXPECT_TRUE(run.exit_code == 1 || run.exit_code == 2)
      << run.exit_code << run.err;
  EXPECT_EQ(run.err.find("bad_alloc"), std::string::npos) << run.err;
}

// The library's parts.

TEST(MapIndexBounds, SearchRegionsKeepAStrayWallApart) {
  std::vector<Segment> walls = {{{0, 0}, {12, 0}},
                                {{12, 0}, {12, 8}},
                                {{12, 8}, {0, 8}},
                                {{0, 8}, {0, 0}},
                                {{900000, 0}, {900010, 0}}};
  const MapIndex index{Map(walls), MapIndexOptions()};
  const auto regions = index.SearchRegions(30.0);
  ASSERT_EQ(regions->size(), 2u);
  // The building's frame, not the stray wall's (MapIndex::origin).
  EXPECT_TRUE(index.origin().isZero());
  EXPECT_EQ((*regions)[0].max.x(), 12.0);
  EXPECT_EQ((*regions)[1].min.x(), 900000.0);
  // Walls within twice the reach are one region.
  EXPECT_EQ(index.SearchRegions(1e6)->size(), 1u);
}

TEST(MapIndexBounds, AFieldOverABoxHasTheWholeFieldsCells) {
  std::vector<Segment> walls = {{{0, 0}, {30, 0}},
                                {{30, 0}, {30, 20}},
                                {{30, 20}, {0, 20}},
                                {{0, 20}, {0, 0}},
                                {{5, 5}, {9, 12}}};
  const Map map(walls);
  const DistanceField whole(map, 0.25, 1.0);
  const DistanceField part(map, 0.25, 1.0, Bounds{{3.1, 4.2}, {11.3, 13.9}});
  EXPECT_LT(part.width() * part.height(), whole.width() * whole.height() / 4);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(3.2, 11.2), y(4.3, 13.8);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(x(rng), y(rng));
    ASSERT_EQ(part.Distance(p), whole.Distance(p)) << p.transpose();
  }
}

TEST(MapIndexBounds, FarQueriesAmongManyWallsEqualBruteForce) {
  // Past the rings, the kd-tree answers: the same wall as brute force.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(0.0, 50.0), unit(0.0, 1.0);
  std::vector<Segment> walls;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d a(coordinate(rng), coordinate(rng));
    const double t = 2 * M_PI * unit(rng);
    walls.push_back({a, a + (0.01 + unit(rng)) *
                                Eigen::Vector2d(std::cos(t), std::sin(t))});
  }
  const Map map(walls);
  const MapIndex index(map, MapIndexOptions());
  std::uniform_real_distribution<double> far(-5000.0, 5000.0);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d q = i % 2 == 0
                                  ? Eigen::Vector2d(far(rng), far(rng))
                                  : Eigen::Vector2d(coordinate(rng) * 1.4 - 10,
                                                    coordinate(rng) * 1.4 - 10);
    const ClosestPoint fast = index.NearestOnSegments(q);
    const ClosestPoint slow = map.FindClosest(q);
    ASSERT_NEAR(fast.distance, slow.distance, 1e-9) << q.transpose();
  }
}

TEST(MapIndexBounds, OverTheSampleCapTheSamplesThinAndAnswersStayExact) {
  // 120 km of walls at 50 per metre: 6 million samples, over the cap. The
  // index samples as densely as the cap allows, and the exact nearest wall
  // (which reads the samples only far from every wall) does not change.
  std::vector<Segment> walls = {{{0, 0}, {60000, 0}}, {{0, 4}, {60000, 4}}};
  for (int i = 0; i <= 60; ++i)
    walls.push_back({{1000.0 * i, 0}, {1000.0 * i, 4}});
  const Map map(walls);
  MapIndexOptions options;
  const MapIndex index(map, options);
  EXPECT_LT(index.points_per_metre(), options.points_per_metre);
  EXPECT_GT(index.points_per_metre(), 0.9 * 5e6 / map.TotalLength());
  EXPECT_LE(index.sampled().points.size(), 5000000u);
  // Queries in the index's frame (60 km from end to end: a local one).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-100.0, 60100.0), y(-50.0, 54.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d q = Eigen::Vector2d(x(rng), y(rng)) - index.origin();
    ASSERT_NEAR(index.NearestOnSegments(q).distance,
                index.map().FindClosest(q).distance, 1e-9)
        << q.transpose();
  }
}

TEST(MapIndexBounds, SamplingOverTheCapIsAnInputErrorNamingTheMap) {
  MapIndexOptions options;
  options.map_name = "plan.dxf";
  // Asked for its density (the sampled-point correspondence, or a density
  // given on the command line): kept or refused, never thinned.
  options.thin_to_fit = false;
  // 2 x 60,000 km at 50 per metre: 6e9 points.
  const Map map(std::vector<Segment>{{{0, 0}, {6e7, 0}}, {{0, 1}, {6e7, 1}}});
  try {
    const MapIndex index(map, options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "plan.dxf");
    EXPECT_NE(e.problem().find("points_per_metre"), std::string::npos);
  }
}

}  // namespace
}  // namespace lrfcal
