#include "apps/network_config.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/wall_builder.h"
#include "core/internal/yaml_reader.h"
#include "core/pose2.h"
#include "core/sensor_model.h"

namespace lrfcal {
namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// 'path' as seen from the working folder, 'path' being relative to 'dir'
// (the config's folder) unless absolute.
std::string Resolve(const std::filesystem::path& dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || dir.empty()) return p.lexically_normal().string();
  return (dir / p).lexically_normal().string();
}

// A path value: present, a text, not empty.
std::string PathValue(const internal::YamlMap& yaml, const char* key,
                      const std::filesystem::path& dir) {
  const std::string text = yaml.Text(key);
  if (text.empty()) yaml.Fail(key, "is empty");
  return Resolve(dir, text);
}

// Names become file names (--plot_dir writes <name>.png) and table cells.
bool IsValidName(const std::string& name) {
  if (name.empty() || name[0] == '.' || name.size() > 100) return false;
  for (unsigned char c : name) {
    if (!std::isalnum(c) && c != '_' && c != '-' && c != '.') return false;
  }
  return true;
}

// A guessed coordinate: finite (the reader's Number), and within the
// coordinates any map may have (internal::kMaxCoordinateM): beyond them it
// is in no map's frame, whatever the map.
double Coordinate(const internal::YamlMap& guess, const char* key) {
  const double value = guess.Number(key);
  if (!(std::abs(value) <= internal::kMaxCoordinateM)) {
    guess.Fail(key,
               "must be a position within +-1e8 m, as every map's "
               "walls are");
  }
  return value;
}

InitialGuess ParseGuess(const internal::YamlMap& guess) {
  guess.CheckKeys({"x", "y", "theta_deg"});
  InitialGuess g;
  if (guess.Has("x")) g.x = Coordinate(guess, "x");
  if (guess.Has("y")) g.y = Coordinate(guess, "y");
  if (guess.Has("theta_deg")) {
    // As the command line's --theta_deg: within kMaxHeadingDeg (28 turns);
    // beyond, a number no one means as a heading (1e308 degrees once reached
    // ICP as 1.7e306 rad, a glog CHECK) is the config's mistake.
    const double degrees = guess.Number("theta_deg");
    if (!(std::abs(degrees) <= kMaxHeadingDeg)) {
      char text[120];
      std::snprintf(text, sizeof(text), "must be a heading within +-%g degrees",
                    kMaxHeadingDeg);
      guess.Fail("theta_deg", text);
    }
    g.theta_rad = DegToRad(degrees);
  }
  return g;
}

// The map's DXF keys and the calibration's options: the keys above the
// sensors.
void ParseSettings(const internal::YamlMap& yaml, NetworkConfig* config) {
  std::string ext = std::filesystem::path(config->map_path).extension();
  for (char& c : ext) c = static_cast<char>(std::tolower(c));
  for (const char* key : {"map_units", "dxf_layers"}) {
    if (yaml.Has(key) && ext != ".dxf") {
      yaml.Fail(key, "applies to a .dxf map only");
    }
  }
  if (yaml.Has("map_units")) {
    const std::string units = yaml.Text("map_units");
    if (!ParseUnitName(units, &config->map_options.dxf.unit_m)) {
      yaml.Fail("map_units", "'" + units + "' is not m, mm, cm, in or ft");
    }
  }
  if (yaml.Has("dxf_layers")) {
    const std::string layers = yaml.Text("dxf_layers");
    if (!ParseLayerNames(layers, &config->map_options.dxf.layers)) {
      yaml.Fail("dxf_layers",
                "'" + layers + "' has an empty layer name (want A,B,...)");
    }
  }
  if (yaml.Has("loss")) {
    // The same field calibrate --loss fills, resolved by the same function
    // (ResolveSettings): 'none' is the paper's method end to end.
    const std::string loss = yaml.Text("loss");
    if (!ParseLoss(loss, &config->options.loss)) {
      yaml.Fail("loss", "'" + loss + "' is not one of " + LossNames());
    }
  }
  if (yaml.Has("map_std_m")) {
    const double map_std_m = yaml.Number("map_std_m");
    if (!(map_std_m >= 0.0 && map_std_m < 1e3)) {
      yaml.Fail("map_std_m", "must be a number of metres >= 0");
    }
    config->options.map_std_m = map_std_m;
  }
  if (yaml.Has("method")) {
    const std::string method = yaml.Text("method");
    if (!ParseMethod(method, &config->options.method)) {
      yaml.Fail("method", "'" + method + "' is not one of " + MethodNames());
    }
  }
}

// One entry of 'sensors'; 'lines_by_name' holds the names met so far, with
// their lines, so that a name given twice is an error naming both.
NetworkSensor ParseSensor(const internal::YamlMap& entry,
                          const std::filesystem::path& dir, Method method,
                          std::map<std::string, int>* lines_by_name) {
  entry.CheckKeys({"name", "scans", "model", "guess", "guess_std", "mirrored"});
  NetworkSensor sensor;
  sensor.name = entry.Text("name");
  if (!IsValidName(sensor.name)) {
    entry.Fail("name", "'" + sensor.name +
                           "' is not a sensor name (letters, digits, _ - "
                           "and ., not first a '.'; at most 100)");
  }
  const auto [it, inserted] =
      lines_by_name->emplace(sensor.name, entry.Line("name"));
  if (!inserted) {
    entry.Fail("name", "sensor '" + sensor.name +
                           "' is named twice (first at line " +
                           std::to_string(it->second) + ")");
  }
  sensor.scans_path = PathValue(entry, "scans", dir);
  const std::string model = entry.Text("model");
  if (EndsWith(model, ".yaml") || EndsWith(model, ".yml")) {
    sensor.model_name = Resolve(dir, model);
  } else {
    try {
      SensorModelByName(model);
    } catch (const InputError&) {
      entry.Fail("model", "'" + model +
                              "' is neither a built-in model (sim180, "
                              "urg04lx) nor a .yaml model file");
    }
    sensor.model_name = model;
  }
  if (entry.Has("guess")) sensor.guess = ParseGuess(entry.Mapping("guess"));
  if (entry.Has("guess_std")) {
    const std::vector<double> std = entry.Numbers("guess_std", 2);
    if (!(std[0] > 0.0 && std[1] > 0.0 && std::isfinite(std[0]) &&
          std::isfinite(std[1]))) {
      entry.Fail("guess_std",
                 "wants two positive numbers [POSITION_M, THETA_DEG]");
    }
    sensor.guess.position_std_m = std[0];
    sensor.guess.heading_std_rad = DegToRad(std[1]);
  }
  if (entry.Has("mirrored")) {
    const std::string mirrored = entry.Text("mirrored");
    if (mirrored != "true" && mirrored != "false") {
      entry.Fail("mirrored", "'" + mirrored + "' is not true or false");
    }
    sensor.mirrored = mirrored == "true";
  }
  const std::string missing = MissingGuessFor(method, sensor.guess);
  if (!missing.empty()) {
    const char* key = entry.Has("guess") ? "guess" : "name";
    entry.Fail(key, std::string("method '") + MethodName(method) + "' needs " +
                        missing + " in the guess of sensor '" + sensor.name +
                        "'");
  }
  return sensor;
}

}  // namespace

NetworkConfig ParseNetworkConfig(std::istream& in,
                                 const std::string& file_name) {
  const internal::YamlMap yaml(in, file_name);
  yaml.CheckKeys({"map", "sensors", "loss", "method", "map_std_m", "map_units",
                  "dxf_layers"});
  const std::filesystem::path dir =
      std::filesystem::path(file_name).parent_path();
  NetworkConfig config;
  config.path = file_name;
  config.map_path = PathValue(yaml, "map", dir);
  ParseSettings(yaml, &config);
  const std::vector<internal::YamlMap> entries = yaml.Mappings("sensors");
  if (entries.empty()) yaml.Fail("sensors", "lists no sensor");
  std::map<std::string, int> lines_by_name;
  for (const internal::YamlMap& entry : entries) {
    config.sensors.push_back(
        ParseSensor(entry, dir, config.options.method, &lines_by_name));
    config.sensor_lines.push_back(entry.line());
  }
  return config;
}

NetworkConfig LoadNetworkConfig(const std::string& path) {
  std::ifstream in;
  OpenForReading(path, "network config", &in);
  return ParseNetworkConfig(in, path);
}

}  // namespace lrfcal
