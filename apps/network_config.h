#ifndef LRFCAL_APPS_NETWORK_CONFIG_H_
#define LRFCAL_APPS_NETWORK_CONFIG_H_

#include <istream>
#include <string>
#include <vector>

#include "core/map.h"
#include "solvers/calibrate.h"
#include "solvers/network.h"

namespace lrfcal {

// A sensor network as `lrfcal network --config` describes it.
struct NetworkConfig {
  std::string path;            // the YAML file
  std::string map_path;        // relative to the working folder
  MapLoadOptions map_options;  // a DXF map's units and layers
  // Paths relative to the working folder; 'model_name' a built-in name or
  // a YAML path.
  std::vector<NetworkSensor> sensors;
  std::vector<int> sensor_lines;  // where each sensor's entry starts
  // Defaults but for the loss, 'method' and 'map_std_m', from the file.
  CalibrationOptions options;
};

// Reads a network config (YAML):
//   map: ../maps/asymmetric.csv     # relative to the YAML file's folder
//   loss: huber                     # optional: trimmed, huber, cauchy, none
//   method: auto                    # optional: as calibrate's --method
//   map_std_m: 0.02                 # optional: as calibrate's --map_std_m
//   map_units: mm                   # optional, a .dxf map: as --map_units
//   dxf_layers: WALLS,DOORS         # optional, a .dxf map: as --dxf_layers
//   sensors:
//     - name: north                 # unique; letters, digits, _ - .
//       scans: north.csv            # relative to the YAML file's folder
//       model: sim180               # built-in, or a model YAML (relative)
//       guess: {x: 75, y: 0, theta_deg: 90}  # optional, any of the three
//       guess_std: [2, 10]          # optional: metres, degrees (default)
//       mirrored: true              # optional: mounted upside down
// Paths are resolved against the folder of 'file_name'. A syntax error, an
// unknown, missing or repeated key, a duplicate sensor name, a value that
// is not a number or not one of the choices, an unknown built-in model, or
// a forced method whose guess a sensor lacks throws InputError naming
// 'file_name' and the line. The files named are not read here.
NetworkConfig ParseNetworkConfig(std::istream& in,
                                 const std::string& file_name);

// ParseNetworkConfig of the file 'path'; throws InputError if it cannot be
// opened.
NetworkConfig LoadNetworkConfig(const std::string& path);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_NETWORK_CONFIG_H_
