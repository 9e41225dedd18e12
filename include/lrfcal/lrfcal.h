#ifndef LRFCAL_LRFCAL_H_
#define LRFCAL_LRFCAL_H_

// lrfcal as a library: the pose of a fixed 2D laser range finder from its
// scans and a map of the walls. This one header is the public interface; it
// includes the headers below, which document each declaration in full, and
// they are all that `make install` puts in include/lrfcal/ with the plot
// component's three (docs/ARCHITECTURE.md, "Layers, and what is public"). With
// CMake:
//
//   find_package(lrfcal REQUIRED)
//   target_link_libraries(app PRIVATE lrfcal::lrfcal)
//
// A calibration (examples/calibrate_one/main.cc is a whole program):
//
//   #include <lrfcal/lrfcal.h>
//
//   lrfcal::Map map = lrfcal::LoadMap("walls.csv");
//   lrfcal::Scans scans = lrfcal::LoadScans("lrf3.csv");
//   lrfcal::SensorModel model = lrfcal::SensorModelByName("urg04lx");
//   lrfcal::CheckScansAgainstModel(scans, model, "lrf3.csv");
//   lrfcal::InitialGuess guess;
//   guess.x = 14.75;  // heading unknown: scenario B
//   guess.y = 0.7;
//   const lrfcal::Calibrator calibrator(map, lrfcal::CalibrationOptions());
//   lrfcal::CalibrationResult r = calibrator.Calibrate(scans, model, guess);
//   if (r.IsUsable()) {
//     // r.pose.x(), r.pose.y(), r.pose.theta() (radians); r.std.
//   } else {
//     // lrfcal::StatusName(r.status) and r.reason say why not; when
//     // ambiguous, r.candidates lists the poses that fit as well.
//   }
//
// The parts, in the order a caller meets them:
//
// - Map LoadMap(path): the walls, one segment "x1,y1,x2,y2" a line, metres,
//   or a map of points "x,y" made walls by line extraction; DXF and ROS
//   map_server maps too (core/map.h). Map(std::vector<Segment>) builds one
//   in code.
// - Scans LoadScans(path): the sweeps of one sensor, "scan,angle_deg,range_m"
//   rows; a Scans is a std::vector<Scan> of angles (radians) and ranges
//   (metres, NaN when invalid), every sweep with the same beams
//   (core/scan.h). CheckScansAgainstModel(scans, model, name) checks them
//   against the sensor's field of view.
// - SensorModel: field of view, range std, range limits and resolutions of
//   the sensor (core/sensor_model.h). Built in: SensorModel::Sim180() (the
//   paper's simulated 180-degree LRF) and SensorModel::Urg04lx() (Hokuyo
//   URG-04LX-UG01); SensorModelByName("sim180" | "urg04lx") picks one by
//   name.
// - InitialGuess: what is known of the pose, each of x, y (metres, map
//   frame) and theta_rad an std::optional, and how far off it may be
//   ('position_std_m', 'heading_std_rad'; 2 m and 10 deg by default). Which
//   parts are given picks the paper's scenario: A all three, B x and y, C
//   theta, D none; a lone x or y counts as no position (solvers/calibrate.h).
// - CalibrationOptions: what a user chooses, flat, with working defaults
//   (the CLI's flags and a network YAML fill the same struct): 'loss',
//   'correspondence', 'icp_metric', 'points_per_metre', 'method' to force
//   an initialiser, 'map_std_m', 'through_wall_rate', 'verify_guess',
//   'mirrored', 'num_threads', a 'progress' callback; IsValid(&error). Every
//   stage's own settings follow from it in one place inside the library.
// - Calibrator(map, options): what depends on the map alone (its index of
//   the walls and the rasters the searches derive from it), built once and
//   shared by every call; Calibrate(scans, model, guess) ->
//   CalibrationResult, const and safe on several threads at once. One per
//   map serves every sensor on it. Calibrate(map, scans, model, guess,
//   options) is the one-shot form.
// - CalibrationResult: 'pose' (a Pose2, T_map_sensor: x(), y(), theta() in
//   radians, ToString()), the verdict 'status' (ok, ambiguous, degenerate,
//   bad_fit, not_converged, no_walls_in_view) with its 'reason' and
//   IsUsable() (status ok), the facts behind it: 'converged', 'bad_fit'
//   (fewer than half the beams on walls, or residuals over twice the noise
//   model's 'noise'), 'rms_error_m', 'std' and 'covariance' (valid when
//   'covariance_valid'; they include the map's own error),
//   'observability' (the Cramer-Rao bound) and 'degenerate' (a corridor, or
//   one wall: a direction that cannot be known; 'converged' is then false
//   and 'reason' names the components), 'ambiguous' with every fitting pose in
//   'candidates' (best first), 'scenario', 'method', 'notes', 'timings'.
//
// - CalibrateNetwork(map, sensors, options) -> NetworkResult: many
//   sensors on one map at once, sharing one index of it, each NetworkSensor
//   with its name, scans (in memory or a file), model and guess; every
//   sensor gets a status (ok, ambiguous, degenerate, failed with its
//   reason), and one sensor's unreadable file or failed fit never stops
//   the others (solvers/network.h).
// - CheckPose(calibrator, fresh_scans, model, earlier, options) ->
//   CheckResult: has a calibrated sensor moved since? 'moved' (yes, no,
//   cannot_tell) from a chi-square test of the displacement against both
//   fits' covariances at options.level, with the shift, its std, the
//   p-value and the share of beams on things the map lacks
//   (solvers/monitor.h).
//
// Errors: a bad file or a bad argument throws lrfcal::InputError
// (core/error.h), whose what() is one line "file:line: problem". A fit that
// fails is not an exception: see 'status' and 'reason'. A
// broken precondition (a bug in the caller) is a glog CHECK.
//
// Also here: Simulate (core/simulator.h) makes the scans a sensor would see
// at a pose, ObservabilityAt (core/observability.h) the Cramer-Rao bound of
// a planned placement, Pose2 and DegToRad/RadToDeg (core/pose2.h). Plots are
// a separate component: find_package(lrfcal REQUIRED COMPONENTS plot),
// lrfcal::lrfcal_plot and "plot/calibration_plot.h" (needs cairo).

#include "core/error.h"
#include "core/fit_types.h"
#include "core/map.h"
#include "core/observability.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/monitor.h"
#include "solvers/network.h"

#endif  // LRFCAL_LRFCAL_H_
