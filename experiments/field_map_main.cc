// Makes a wall map from a corrected CARMEN log (experiments/field_map.h):
// every sweep's pieces at its logged pose, merged into walls, written as the
// map CSV that LoadMap reads. experiments/data/intel_map.csv is
//
//   build/experiments/lrfcal_field_map --log=experiments/data/intel_field.log
//       --out=experiments/data/intel_map.csv
//
// --exclude_around=K leaves out sweep K's visit and everything within 60 s
// of it (RevisitSweeps): the map the field study tests sweep K against.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/internal/carmen_log.h"
#include "core/internal/file_io.h"
#include "experiments/field_map.h"

DEFINE_string(log, "", "Corrected CARMEN log (FLASER or ROBOTLASER1).");
DEFINE_string(out, "", "Map CSV to write.");
DEFINE_int32(exclude_around, -1,
             "Leave out this sweep's visit and sweeps within 60 s of it "
             "(-1: use every sweep).");
DEFINE_int32(min_sweeps, lrfcal::FieldMapOptions().min_sweeps,
             "Distinct sweeps a wall needs.");
DEFINE_double(max_range_m, lrfcal::FieldMapOptions().max_range_m,
              "Beams beyond this range are not mapped.");

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_log.empty() || FLAGS_out.empty()) {
    std::fprintf(stderr, "--log and --out are required\n");
    return 2;
  }
  try {
    const lrfcal::CarmenLog log = lrfcal::LoadCarmenLog(FLAGS_log);
    const int n = static_cast<int>(log.scans.size());
    if (FLAGS_exclude_around < -1 || FLAGS_exclude_around >= n) {
      std::fprintf(stderr, "--exclude_around: the log has sweeps 0..%d\n",
                   n - 1);
      return 2;
    }
    lrfcal::FieldMapOptions options;
    options.min_sweeps = FLAGS_min_sweeps;
    options.max_range_m = FLAGS_max_range_m;
    std::string error;
    if (!options.IsValid(&error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 2;
    }
    std::vector<bool> use;
    if (FLAGS_exclude_around >= 0) {
      use =
          lrfcal::RevisitSweeps(log.timestamps_s, log.laser_poses,
                                FLAGS_exclude_around, lrfcal::RevisitOptions());
    }
    int used = 0;
    for (int i = 0; i < n; ++i) used += use.empty() || use[i];
    lrfcal::FieldMapStats stats;
    const lrfcal::Map map =
        lrfcal::MakeFieldMap(log.scans, log.laser_poses, use, options, &stats);
    const std::string comment =
        "Walls made by lrfcal_field_map (experiments/field_map.h) from " +
        std::to_string(used) + " of the " + std::to_string(n) + " sweeps of " +
        FLAGS_log +
        (FLAGS_exclude_around >= 0
             ? " (without sweep " + std::to_string(FLAGS_exclude_around) +
                   "'s visit)"
             : std::string()) +
        "\nat their logged poses: " + std::to_string(stats.pieces) +
        " pieces, " + std::to_string(stats.merged_walls) + " merged walls, " +
        std::to_string(stats.dropped_walls) + " seen by fewer than " +
        std::to_string(options.min_sweeps) + " sweeps or too short, " +
        std::to_string(stats.joined_corners) + " ends joined at corners.";
    lrfcal::WriteFileAtomically(FLAGS_out, lrfcal::MapCsv(map, comment));
    std::printf("%d walls (%.0f m) from %d sweeps -> %s\n",
                static_cast<int>(map.segments().size()), map.TotalLength(),
                used, FLAGS_out.c_str());
  } catch (const lrfcal::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
