#include "apps/network_config.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "core/pose2.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

NetworkConfig Parse(const std::string& text,
                    const std::string& file_name = "site/net.yaml") {
  std::istringstream in(text);
  return ParseNetworkConfig(in, file_name);
}

::testing::AssertionResult FailsWith(
    const std::string& text, std::initializer_list<std::string> fragments) {
  return test::ThrowsInputError([&] { Parse(text); }, fragments);
}

constexpr const char* kNetwork =
    "# two sensors\n"
    "map: ../maps/room.csv\n"
    "loss: cauchy\n"
    "sensors:\n"
    "  - name: north\n"
    "    scans: scans/north.csv\n"
    "    model: sim180\n"
    "    guess: {x: 4.5, y: 2.6, theta_deg: 24}\n"
    "  - name: east-2\n"
    "    scans: /data/east.csv\n"
    "    model: models/lms.yaml\n"
    "    guess:\n"
    "      theta_deg: -90\n"
    "  - name: far\n"
    "    scans: far.csv\n"
    "    model: urg04lx\n";

TEST(NetworkConfig, ReadsTheMapSensorsAndGuessesRelativeToItsFolder) {
  const NetworkConfig c = Parse(kNetwork);
  EXPECT_EQ(c.path, "site/net.yaml");
  EXPECT_EQ(c.map_path, "maps/room.csv");
  EXPECT_EQ(c.options.loss, LossType::kCauchy);
  EXPECT_EQ(c.options.method, Method::kAuto);
  ASSERT_EQ(c.sensors.size(), 3u);
  EXPECT_EQ(c.sensor_lines, (std::vector<int>{5, 9, 14}));
  const NetworkSensor& north = c.sensors[0];
  EXPECT_EQ(north.name, "north");
  EXPECT_EQ(north.scans_path, "site/scans/north.csv");
  EXPECT_EQ(north.model_name, "sim180");
  ASSERT_TRUE(north.guess.x && north.guess.y && north.guess.theta_rad);
  EXPECT_EQ(*north.guess.x, 4.5);
  EXPECT_EQ(*north.guess.y, 2.6);
  EXPECT_DOUBLE_EQ(*north.guess.theta_rad, DegToRad(24));
  const NetworkSensor& east = c.sensors[1];
  EXPECT_EQ(east.scans_path, "/data/east.csv");  // absolute: as given
  EXPECT_EQ(east.model_name, "site/models/lms.yaml");
  EXPECT_FALSE(east.guess.x || east.guess.y);
  ASSERT_TRUE(east.guess.theta_rad);
  EXPECT_DOUBLE_EQ(*east.guess.theta_rad, DegToRad(-90));
  EXPECT_EQ(ScenarioOf(c.sensors[2].guess), Scenario::kD);
  // Files are not read here: none of them exists.
  EXPECT_FALSE(c.sensors[0].scans || c.sensors[0].model);
}

// A sensor mounted upside down says so in its entry; others are not.
TEST(NetworkConfig, MirroredIsASensorsOwn) {
  const NetworkConfig c = Parse(
      "map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n    model: "
      "sim180\n    mirrored: true\n  - name: b\n    scans: b.csv\n    "
      "model: sim180\n");
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_TRUE(c.sensors[0].mirrored);
  EXPECT_FALSE(c.sensors[1].mirrored);
  EXPECT_TRUE(FailsWith(
      "map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n    model: "
      "sim180\n    mirrored: maybe\n",
      {"site/net.yaml:6:", "'maybe' is not true or false"}));
}

TEST(NetworkConfig, UnknownKeyNamesItsLine) {
  EXPECT_TRUE(
      FailsWith("map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n"
                "    model: sim180\n    heading: 3\n",
                {"site/net.yaml:6:", "unknown key 'heading'"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nthreads: 2\nsensors: []\n",
                        {"site/net.yaml:2:", "unknown key 'threads'"}));
  EXPECT_TRUE(
      FailsWith("map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n"
                "    model: sim180\n    guess: {x: 1, z: 2}\n",
                {"site/net.yaml:6:", "unknown key 'z'"}));
}

TEST(NetworkConfig, MissingScansNamesTheSensorsLine) {
  EXPECT_TRUE(
      FailsWith("map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n"
                "    model: sim180\n  - name: b\n    model: sim180\n",
                {"site/net.yaml:6:", "missing key 'scans'"}));
  EXPECT_TRUE(
      FailsWith("sensors:\n  - name: a\n    scans: a.csv\n"
                "    model: sim180\n",
                {"site/net.yaml", "missing key 'map'"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n",
                        {"site/net.yaml:3:", "missing key 'model'"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nsensors:\n", {"site/net.yaml:2:"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nsensors: []\n",
                        {"site/net.yaml:2:", "lists no sensor"}));
}

TEST(NetworkConfig, DuplicateNameNamesBothLines) {
  EXPECT_TRUE(
      FailsWith("map: m.csv\nsensors:\n"
                "  - name: a\n    scans: a.csv\n    model: sim180\n"
                "  - name: b\n    scans: b.csv\n    model: sim180\n"
                "  - name: a\n    scans: c.csv\n    model: sim180\n",
                {"site/net.yaml:9:", "'a' is named twice (first at line 3)"}));
}

TEST(NetworkConfig, BadNumberNamesItsLine) {
  EXPECT_TRUE(
      FailsWith("map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n"
                "    model: sim180\n    guess:\n      x: 1\n      y: north\n",
                {"site/net.yaml:8:", "y 'north' is not a number"}));
  EXPECT_TRUE(
      FailsWith("map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n"
                "    model: sim180\n    guess: {theta_deg: .inf}\n",
                {"site/net.yaml:6:", "theta_deg '.inf' is not a number"}));
}

TEST(NetworkConfig, DxfMapUnitsAndLayers) {
  const std::string one = "  - name: a\n    scans: a.csv\n    model: sim180\n";
  const NetworkConfig c = Parse(
      "map: plan.DXF\nmap_units: mm\ndxf_layers: WALLS,Doors\nsensors:\n" +
      one);
  EXPECT_EQ(c.map_options.dxf.unit_m, 1e-3);
  EXPECT_EQ(c.map_options.dxf.layers,
            (std::vector<std::string>{"WALLS", "Doors"}));
  // Not given: $INSUNITS and every layer.
  const NetworkConfig plain = Parse("map: plan.dxf\nsensors:\n" + one);
  EXPECT_EQ(plain.map_options.dxf.unit_m, 0.0);
  EXPECT_TRUE(plain.map_options.dxf.layers.empty());
  EXPECT_TRUE(FailsWith("map: m.csv\nmap_units: mm\nsensors:\n" + one,
                        {"site/net.yaml:2:", "applies to a .dxf map only"}));
  EXPECT_TRUE(FailsWith("map: m.dxf\nmap_units: yard\nsensors:\n" + one,
                        {"site/net.yaml:2:", "'yard' is not m, mm, cm, in"}));
  EXPECT_TRUE(
      FailsWith("map: m.dxf\ndxf_layers: A,,B\nsensors:\n" + one,
                {"site/net.yaml:2:", "'A,,B' has an empty layer name"}));
}

TEST(NetworkConfig, BadValuesNameTheirLine) {
  const std::string one = "  - name: a\n    scans: a.csv\n    model: sim180\n";
  EXPECT_TRUE(
      FailsWith("map: m.csv\nloss: l2\nsensors:\n" + one,
                {"site/net.yaml:2:", "'l2' is not one of trimmed, huber"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nmethod: magic\nsensors:\n" + one,
                        {"site/net.yaml:2:", "'magic' is not one of auto"}));
  EXPECT_TRUE(FailsWith(
      "map: m.csv\nsensors:\n  - name: a\n    scans: a.csv\n    model: lms\n",
      {"site/net.yaml:5:", "'lms' is neither a built-in model"}));
  EXPECT_TRUE(FailsWith(
      "map: m.csv\nsensors:\n  - name: a/b\n    scans: a.csv\n    model: "
      "sim180\n",
      {"site/net.yaml:3:", "'a/b' is not a sensor name"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nsensors:\n  - just a text\n",
                        {"site/net.yaml:3:", "sensors[0] must be a mapping"}));
  EXPECT_TRUE(FailsWith("map: m.csv\nsensors: {a: 1}\n",
                        {"site/net.yaml:2:", "sensors: must be a list"}));
  // A forced method that a sensor's guess cannot feed.
  EXPECT_TRUE(FailsWith(
      "map: m.csv\nmethod: sweep\nsensors:\n  - name: a\n    scans: a.csv\n"
      "    model: sim180\n    guess: {theta_deg: 3}\n",
      {"site/net.yaml:7:",
       "'sweep' needs x and y in the guess of sensor 'a'"}));
  EXPECT_TRUE(FailsWith("map: [1, 2\n", {"site/net.yaml", "YAML:"}));
}

}  // namespace
}  // namespace lrfcal
