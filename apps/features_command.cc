// lrfcal features: the line segments and corners of a scan (paper §3.5.1;
// apps/commands.h).

#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/commands.h"
#include "core/internal/file_io.h"
#include "core/internal/preprocess.h"
#include "features/internal/features.h"

DEFINE_string(preset, "sensor",
              "features: thresholds: 'sensor' (derived from --sensor), "
              "'simulation' or 'field' (the paper's presets).");
DEFINE_double(cluster_m, 0.0,
              "features: DCC cluster threshold (m); 0 keeps the preset's.");
DEFINE_double(split_m, 0.0,
              "features: split threshold (m); 0 keeps the preset's.");
DEFINE_double(slope_deg, 0.0,
              "features: merge slope threshold (deg); 0 keeps the preset's.");
DEFINE_double(proximity_m, 0.0,
              "features: merge proximity threshold (m); 0 keeps the preset's.");

namespace lrfcal {
namespace {

// The thresholds: the preset's, with each override checked as it is set
// so that an error names the flag given (the presets' own are valid).
FeatureOptions ThresholdsOf(const FeaturesArgs& args,
                            const SensorModel& model) {
  FeatureOptions options;
  if (args.preset == "sensor") {
    options = FeatureOptions::FromSensor(model);
  } else if (args.preset == "simulation") {
    options = FeatureOptions::Simulation();
  } else if (args.preset == "field") {
    options = FeatureOptions::Field();
  } else {
    FlagError("preset",
              "'" + args.preset + "' is not one of sensor, simulation, field");
  }
  const struct {
    const char* flag;
    double value;
    double max;  // the merge slope: at most a right angle
    double* field;
    double scale;
  } overrides[] = {
      {"cluster_m", args.cluster_m, HUGE_VAL, &options.cluster_threshold_m, 1},
      {"split_m", args.split_m, HUGE_VAL, &options.split_threshold_m, 1},
      {"slope_deg", args.slope_deg, 90, &options.merge_slope_rad, M_PI / 180},
      {"proximity_m", args.proximity_m, HUGE_VAL, &options.merge_proximity_m,
       1},
  };
  std::string error;
  for (const auto& o : overrides) {
    if (o.value == 0.0) continue;  // the preset's
    if (!(o.value > 0.0 && o.value <= o.max)) {
      FlagError(o.flag, o.max == HUGE_VAL
                            ? "must be > 0 (0 keeps the preset's)"
                            : "must be in (0, 90] (0 keeps the preset's)");
    }
    *o.field = o.value * o.scale;
    if (!options.IsValid(&error)) FlagError(o.flag, error);
  }
  return options;
}

// The features as JSON, each printed as it is added.
nlohmann::json FeaturesJson(const FeaturesArgs& args,
                            const PreprocessedScan& scan,
                            const FeatureOptions& options,
                            const ScanFeatures& features) {
  nlohmann::json j;
  j["scans"] = args.scans_path;
  j["thresholds"] = {{"cluster_m", options.cluster_threshold_m},
                     {"split_m", options.split_threshold_m},
                     {"slope_deg", RadToDeg(options.merge_slope_rad)},
                     {"proximity_m", options.merge_proximity_m}};
  j["clusters"] = features.cluster_starts.size();
  std::printf(
      "%zu beams, %zu clusters, %zu segments, %zu vertices (sensor frame, m)\n",
      scan.size(), features.cluster_starts.size(), features.segments.size(),
      features.vertices.size());
  nlohmann::json segments = nlohmann::json::array();
  for (const LineSegment& s : features.segments) {
    segments.push_back({{"a", {s.a.x(), s.a.y()}},
                        {"b", {s.b.x(), s.b.y()}},
                        {"points", s.last - s.first + 1},
                        {"rms_mm", s.rms_m * 1e3}});
    std::printf(
        "  segment (%8.3f, %8.3f) - (%8.3f, %8.3f)  %4d points, rms %.1f mm\n",
        s.a.x(), s.a.y(), s.b.x(), s.b.y(), s.last - s.first + 1,
        s.rms_m * 1e3);
  }
  j["segments"] = segments;
  nlohmann::json vertices = nlohmann::json::array();
  for (const Vertex& v : features.vertices) {
    const double angle = RadToDeg(
        std::acos(std::clamp(v.direction_a.dot(v.direction_b), -1.0, 1.0)));
    vertices.push_back({{"point", {v.point.x(), v.point.y()}},
                        {"direction_a", {v.direction_a.x(), v.direction_a.y()}},
                        {"direction_b", {v.direction_b.x(), v.direction_b.y()}},
                        {"angle_deg", angle}});
    std::printf("  vertex  (%8.3f, %8.3f)  angle %.1f deg\n", v.point.x(),
                v.point.y(), angle);
  }
  j["vertices"] = vertices;
  return j;
}

}  // namespace

FeaturesArgs FeaturesArgsFromFlags() {
  FeaturesArgs args;
  args.scans_path = RequiredFlag("scans", FLAGS_scans);
  args.sensor = FLAGS_sensor;
  args.out_path = FLAGS_out;
  args.preset = FLAGS_preset;
  args.cluster_m = FLAGS_cluster_m;
  args.split_m = FLAGS_split_m;
  args.slope_deg = FLAGS_slope_deg;
  args.proximity_m = FLAGS_proximity_m;
  return args;
}

int RunFeatures(const FeaturesArgs& args) {
  const SensorModel model = LoadSensorModel(args.sensor);
  const FeatureOptions options = ThresholdsOf(args, model);
  CheckOutput("out", args.out_path,
              {{"scans file", args.scans_path}, SensorInput(args.sensor)});

  const Scans scans = LoadScans(args.scans_path);
  CheckScansWithModel(scans, model, args.scans_path, args.sensor);
  const PreprocessedScan scan = Preprocess(scans, model, PreprocessOptions());
  const ScanFeatures features = ExtractFeatures(scan.Points(), options);

  const nlohmann::json j = FeaturesJson(args, scan, options, features);
  if (!args.out_path.empty()) {
    WriteFileAtomically(args.out_path, j.dump(2) + "\n");
    std::printf("  features  %s\n", args.out_path.c_str());
  }
  return kExitOk;
}

}  // namespace lrfcal
