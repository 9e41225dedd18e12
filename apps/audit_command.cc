// lrfcal audit: which walls of the map disagree with what calibrated
// sensors see (apps/commands.h; solvers/monitor.h, AuditMap).

#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/network_config.h"
#include "apps/network_resume.h"
#include "apps/report.h"
#include "apps/report_reader.h"
#include "core/error.h"
#include "core/internal/file_io.h"
#include "plot/plot.h"
#include "solvers/monitor.h"

DEFINE_string(network, "",
              "audit: an earlier network report (lrfcal network --out): "
              "every sensor it calibrated (status ok or degenerate) is "
              "audited at its pose, with its scans and model.");

DEFINE_double(max_offset_m, 0.25,
              "audit: the largest error of a drawn wall to call it misdrawn "
              "(the map's worst error, as its user knows it): returns farther "
              "from every wall are missing walls or objects.");

namespace lrfcal {
namespace {

// A sensor of a report at its calibrated pose, with the calibration's
// options (its loss, map std, mirroring) for the audit's calibrator.
struct Audited {
  AuditedSensor sensor;
  CalibrationOptions options;
  std::string status;
};

Audited FromReport(const nlohmann::json& entry, const std::string& path,
                   const std::string& sensor) {
  Audited a;
  CalibrationResult fit;
  try {
    fit = ReadCalibration(entry);
    a.sensor.pose = report::PoseOf(report::Field(entry, "pose"));
  } catch (const std::exception& e) {
    throw InputError(
        path, 0,
        std::string("is damaged, not as lrfcal wrote it: ") + e.what());
  }
  UseReportsNoise(entry, fit, path, &a.options);
  const nlohmann::json& settings = At(entry, "settings");
  a.sensor.mirrored = At(settings, "mirrored").is_boolean() &&
                      At(settings, "mirrored").get<bool>();
  a.sensor.name = TextAt(entry, "name");
  a.sensor.model = LoadSensorModel(sensor);
  a.status = TextAt(entry, "calibration_status");
  if (a.status.empty()) a.status = TextAt(entry, "status");
  return a;
}

Audited OneSensor(const AuditArgs& args, std::string* sensor) {
  const nlohmann::json report = ReadCalibrationReport(args.calibration_path);
  // The model defaults to the calibration's.
  if (!args.sensor_given && !ReportInput(report, "sensor").empty()) {
    *sensor = ReportInput(report, "sensor");
  }
  CheckCalibratedWith(report, args.calibration_path, args.map_path, *sensor);
  Audited a = FromReport(report, args.calibration_path, *sensor);
  if (a.sensor.name.empty()) a.sensor.name = args.scans_path;
  std::vector<std::string> warnings;
  a.sensor.scans = LoadScans(args.scans_path, &warnings);
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s\n", args.scans_path.c_str(),
                 w.c_str());
  }
  CheckScansWithModel(a.sensor.scans, a.sensor.model, args.scans_path, *sensor);
  return a;
}

// The network report's sensors that have a pose to audit at (ok or
// degenerate: a pose the fit fixed along the walls it saw); the others
// are named on stderr.
std::vector<Audited> NetworkSensors(AuditArgs* args_in) {
  AuditArgs& args = *args_in;
  const nlohmann::json report = ReadNetworkReport(args.network_path);
  if (args.map_path.empty()) {
    args.map_path = TextAt(report, "map");
    if (args.map_path.empty()) {
      throw InputError(args.network_path, 0, "names no map: give --map");
    }
    args.map_options = MapOptionsFromFlags(args.map_path);
  }
  const std::string map_digest = FileDigest(args.map_path);
  std::vector<Audited> sensors;
  for (const nlohmann::json& entry : report["sensors"]) {
    const std::string name = TextAt(entry, "name");
    const std::string status = TextAt(entry, "status");
    if (status != "ok" && status != "degenerate") {
      std::fprintf(stderr,
                   "lrfcal: audit: sensor '%s' left out: its status is '%s'\n",
                   name.c_str(), status.c_str());
      continue;
    }
    NetworkSensor as_configured;
    as_configured.model_name = ReportInput(entry, "sensor");
    CheckEntryMadeWith(entry, args.network_path, map_digest, args.map_path,
                       as_configured);
    const std::string where = args.network_path + ": sensor '" + name + "'";
    Audited a = FromReport(entry, where, as_configured.model_name);
    const std::string scans = ReportInput(entry, "scans");
    a.sensor.scans = LoadScans(scans);
    CheckScansAgainstModel(a.sensor.scans, a.sensor.model, scans);
    sensors.push_back(std::move(a));
  }
  if (sensors.empty()) {
    throw InputError(args.network_path, 0,
                     "has no sensor with a pose to audit (none ok or "
                     "degenerate)");
  }
  return sensors;
}

nlohmann::json SegmentJson(const Segment& s) {
  return {{"x1", s.a.x()}, {"y1", s.a.y()}, {"x2", s.b.x()}, {"y2", s.b.y()}};
}

// The wall as the user finds it in the map file (the 'index'): its
// line, null for a wall without one (an occupancy grid's).
nlohmann::json SourceJson(const WallSource& source, int wall) {
  return {{"index", source.line > 0 ? nlohmann::json(source.line) : nullptr},
          {"wall", wall},
          {"source", source.where}};
}

nlohmann::json WallsJson(const AuditResult& r) {
  nlohmann::json walls = nlohmann::json::array();
  for (const WallAudit& w : r.walls) {
    nlohmann::json j = SourceJson(w.source, w.wall);
    j.update(SegmentJson(w.segment));
    j["offset_m"] = w.dof > 0 ? nlohmann::json(w.offset_m) : nullptr;
    j["offset_std_m"] = w.dof > 0 ? StdJson(w.offset_std_m, 1.0) : nullptr;
    j["rotation_deg"] =
        w.dof > 0 ? nlohmann::json(RadToDeg(w.rotation_rad)) : nullptr;
    j["rotation_std_deg"] =
        w.dof > 0 ? StdJson(w.rotation_std_rad, 180.0 / M_PI) : nullptr;
    j["centre"] = {w.centre.x(), w.centre.y()};
    j["beams"] = w.beams;
    j["sensors"] = w.sensors;
    j["dof"] = w.dof;
    j["statistic"] = w.statistic;
    j["p_value"] = StdJson(w.p_value, 1.0);
    j["suspect"] = w.suspect;
    j["confounded_with"] = w.confounded_with;
    j["reason"] = w.reason;
    walls.push_back(j);
  }
  return walls;
}

nlohmann::json AuditJson(const AuditResult& r, const AuditArgs& args,
                         const std::vector<Audited>& sensors) {
  nlohmann::json report;
  report["map"] = args.map_path;
  report["level"] = args.level;
  report["tests"] = r.tests;
  report["test_level"] = r.test_level;
  report["map_std_m"] = r.map_std_m;
  report["map_std_estimate_m"] = r.map_std_estimate_m;
  report["map_std_estimated_from"] = r.estimated_from;
  nlohmann::json audited = nlohmann::json::array();
  for (const Audited& a : sensors) {
    audited.push_back({{"name", a.sensor.name},
                       {"pose", PoseJson(a.sensor.pose)},
                       {"status", a.status}});
  }
  report["sensors"] = audited;
  report["walls"] = WallsJson(r);
  report["phantom_walls"] = nlohmann::json::array();
  for (const PhantomWall& p : r.phantom_walls) {
    nlohmann::json j = SourceJson(p.source, p.wall);
    j.update(SegmentJson(p.segment));
    j["beams"] = p.beams;
    j["through"] = p.through;
    j["p_value"] = p.p_value;
    report["phantom_walls"].push_back(j);
  }
  report["missing_walls"] = nlohmann::json::array();
  for (const MissingWall& m : r.missing_walls) {
    nlohmann::json j = SegmentJson(m.segment);
    j["length_m"] = m.segment.Length();
    j["beams"] = m.beams;
    j["sensors"] = m.sensors;
    report["missing_walls"].push_back(j);
  }
  report["refits"] = nlohmann::json::array();
  for (const AuditRefit& f : r.refits) {
    if (!f.error.empty()) {
      report["refits"].push_back({{"name", f.name},
                                  {"walls", f.walls},
                                  {"before", PoseJson(f.before)},
                                  {"after", nullptr},
                                  {"status", nullptr},
                                  {"reason", "not refitted: " + f.error}});
      continue;
    }
    report["refits"].push_back({{"name", f.name},
                                {"walls", f.walls},
                                {"before", PoseJson(f.before)},
                                {"after", PoseJson(f.fit.pose)},
                                {"shift",
                                 {{"x_mm", f.shift(0) * 1e3},
                                  {"y_mm", f.shift(1) * 1e3},
                                  {"theta_deg", RadToDeg(f.shift(2))}}},
                                {"std", PoseStdJson(f.fit.std)},
                                {"status", StatusName(f.fit.status)},
                                {"reason", f.fit.reason}});
  }
  return report;
}

// A diverging colour for an offset in [-1, 1] of the largest: blue
// (toward the drawn wall's right) through grey to vermillion (its left).
Rgb OffsetColour(double t) {
  const Rgb grey{0.6, 0.6, 0.6}, blue{0.0, 0.447, 0.698},
      red{0.835, 0.369, 0.0};
  const Rgb& end = t < 0.0 ? blue : red;
  const double f = std::min(1.0, std::abs(t));
  return {grey.r + f * (end.r - grey.r), grey.g + f * (end.g - grey.g),
          grey.b + f * (end.b - grey.b)};
}

void PlotAudit(const Map& map, const AuditResult& r,
               const std::vector<Audited>& sensors, const std::string& path) {
  std::vector<Eigen::Vector2d> positions;
  for (const Audited& a : sensors)
    positions.push_back(a.sensor.pose.translation());
  PlotOptions options;
  Plot plot(PlotBounds(map, positions), options);
  plot.SetTitle("lrfcal audit: walls that disagree with the beams");
  PlotView& view = plot.map_view();
  view.DrawAxes();
  view.DrawWalls(map);
  double largest = 0.0;
  for (const WallAudit& w : r.walls) {
    if (w.suspect) largest = std::max(largest, std::abs(w.offset_m));
  }
  for (const WallAudit& w : r.walls) {
    if (!w.suspect) continue;
    view.DrawPolyline({w.segment.a, w.segment.b},
                      OffsetColour(largest > 0 ? w.offset_m / largest : 0.0),
                      6.0);
    char text[64];
    std::snprintf(text, sizeof(text), "%+.0f mm", w.offset_m * 1e3);
    view.DrawLabel(w.centre, text, options.colours.text);
  }
  const Rgb phantom{0.80, 0.475, 0.655}, missing{0.0, 0.620, 0.451};
  for (const PhantomWall& p : r.phantom_walls) {
    view.DrawPolyline({p.segment.a, p.segment.b}, phantom, 5.0, true);
  }
  for (const MissingWall& m : r.missing_walls) {
    view.DrawPolyline({m.segment.a, m.segment.b}, missing, 5.0);
  }
  for (const Audited& a : sensors) {
    view.DrawPose(a.sensor.pose, options.colours.estimate);
  }
  char scale[120];
  std::snprintf(scale, sizeof(scale),
                "suspect wall, coloured by its offset (blue -%.0f mm to "
                "vermillion +%.0f mm along its normal)",
                largest * 1e3, largest * 1e3);
  if (largest > 0.0)
    plot.AddLegend(LegendSymbol::kLine, OffsetColour(1.0), scale);
  if (!r.phantom_walls.empty()) {
    plot.AddLegend(LegendSymbol::kDashedLine, phantom,
                   "phantom wall: beams pass through it");
  }
  if (!r.missing_walls.empty()) {
    plot.AddLegend(LegendSymbol::kLine, missing,
                   "missing wall: returns where the map has none");
  }
  if (largest == 0.0 && r.phantom_walls.empty() && r.missing_walls.empty()) {
    plot.AddLegend(LegendSymbol::kNone, options.colours.text,
                   "no wall disagrees with the beams");
  }
  plot.AddLegend(LegendSymbol::kArrow, options.colours.estimate,
                 "sensor at its calibrated pose");
  plot.Write(path);
}

void PrintAudit(const AuditResult& r, const AuditArgs& args,
                size_t num_sensors) {
  int tested = 0, suspects = 0;
  for (const WallAudit& w : r.walls) {
    tested += w.dof > 0;
    suspects += w.suspect;
  }
  std::printf(
      "lrfcal audit: %d walls tested with %zu sensor(s); %d tests at a "
      "false-alarm rate of %g for the run (each at %.2g)\n",
      tested, num_sensors, r.tests, args.level, r.test_level);
  std::printf("  %d suspect, %zu phantom, %zu missing wall(s)\n", suspects,
              r.phantom_walls.size(), r.missing_walls.size());
  std::printf(
      "  map std  %.1f mm allowed; %.1f mm shown by %d walls' offsets%s\n",
      r.map_std_m * 1e3, r.map_std_estimate_m * 1e3, r.estimated_from,
      r.map_std_estimate_m > 2.0 * r.map_std_m
          ? " (over twice it: give --map_std_m when calibrating)"
          : "");
  for (const WallAudit& w : r.walls) {
    if (!w.suspect) continue;
    std::printf("  suspect  %s: %s\n", w.source.where.c_str(),
                w.reason.c_str());
  }
  for (const PhantomWall& p : r.phantom_walls) {
    std::printf("  phantom  %s: %d of %d beams pass through it\n",
                p.source.where.c_str(), p.through, p.beams);
  }
  for (const MissingWall& m : r.missing_walls) {
    std::printf("  missing  (%.2f, %.2f)-(%.2f, %.2f): %d returns\n",
                m.segment.a.x(), m.segment.a.y(), m.segment.b.x(),
                m.segment.b.y(), m.beams);
  }
  for (const AuditRefit& f : r.refits) {
    if (!f.error.empty()) {
      std::printf("  refit    %s: not refitted: %s\n", f.name.c_str(),
                  f.error.c_str());
      continue;
    }
    std::printf(
        "  refit    %s without those walls: moved %.1f mm, %.1f mm, "
        "%.3f deg (%s)\n",
        f.name.c_str(), f.shift(0) * 1e3, f.shift(1) * 1e3,
        RadToDeg(f.shift(2)), StatusName(f.fit.status));
  }
  if (!args.out_path.empty())
    std::printf("  report   %s\n", args.out_path.c_str());
  if (!args.plot_path.empty())
    std::printf("  plot     %s\n", args.plot_path.c_str());
}

}  // namespace

AuditArgs AuditArgsFromFlags() {
  AuditArgs args;
  args.network_path = FLAGS_network;
  if (args.network_path.empty()) {
    args.scans_path = RequiredFlag("scans", FLAGS_scans);
    args.calibration_path = RequiredFlag("calibration", FLAGS_calibration);
  } else if (FlagGiven("scans") || FlagGiven("calibration")) {
    FlagError("network",
              "takes each sensor's scans and calibration from the network "
              "report: leave out --scans and --calibration");
  }
  args.map_path =
      args.network_path.empty() ? RequiredFlag("map", FLAGS_map) : FLAGS_map;
  args.sensor = FLAGS_sensor;
  args.sensor_given = FlagGiven("sensor");
  args.out_path = FLAGS_out;
  args.plot_path = FLAGS_plot;
  if (!args.plot_path.empty()) PlotFormatOf(args.plot_path);
  args.level = LevelFromFlags();
  AuditOptions audit;
  audit.max_offset_m = FLAGS_max_offset_m;
  std::string error;
  if (!audit.IsValid(&error)) FlagError("max_offset_m", error);
  args.max_offset_m = FLAGS_max_offset_m;
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  args.num_threads = FLAGS_threads;
  if (!args.map_path.empty()) {
    args.map_options = MapOptionsFromFlags(args.map_path);
  }
  return args;
}

int RunAudit(const AuditArgs& given) {
  AuditArgs args = given;
  std::string sensor = args.sensor;
  const std::vector<Audited> sensors =
      args.network_path.empty() ? std::vector<Audited>{OneSensor(args, &sensor)}
                                : NetworkSensors(&args);
  const std::vector<InputFile> inputs = {
      {"map file", args.map_path},
      {"scans file", args.scans_path},
      {"calibration report", args.calibration_path},
      {"network report", args.network_path}};
  CheckOutput("out", args.out_path, inputs);
  CheckOutput("plot", args.plot_path, inputs);
  for (const Audited& a : sensors) {
    WarnOfUntrustedStatus("sensor '" + a.sensor.name + "'", a.status,
                          "auditing the walls it sees");
  }
  const Map map = LoadMapWarning(args.map_path, args.map_options);
  CalibrationOptions options = sensors[0].options;
  options.num_threads = args.num_threads;
  options.map_name = args.map_path;
  const Calibrator calibrator(map, options);
  std::vector<AuditedSensor> audited;
  for (const Audited& a : sensors) audited.push_back(a.sensor);
  AuditOptions audit;
  audit.level = args.level;
  audit.max_offset_m = args.max_offset_m;
  audit.through_wall_rate = options.through_wall_rate;
  const AuditResult result = AuditMap(calibrator, audited, audit);
  if (!args.out_path.empty()) {
    WriteFileAtomically(args.out_path,
                        AuditJson(result, args, sensors).dump(2) + "\n");
  }
  if (!args.plot_path.empty()) PlotAudit(map, result, sensors, args.plot_path);
  PrintAudit(result, args, sensors.size());
  // Whatever it finds, the audit ran: 0.
  return kExitOk;
}

}  // namespace lrfcal
