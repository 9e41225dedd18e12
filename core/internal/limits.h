#ifndef LRFCAL_CORE_INTERNAL_LIMITS_H_
#define LRFCAL_CORE_INTERNAL_LIMITS_H_

// How much of a file the readers hold, so that any input, a 1 GB log or a
// 1 GB run of NUL bytes, is read in bounded memory and a corrupt one fails
// early with an InputError naming the line, rather than exhausting memory.

#include <cstddef>

namespace lrfcal {
namespace internal {

// The most beams a sweep may have: 100,000 (a 360 degree sensor at 0.0036
// degrees; real ones have at most a few thousand).
constexpr int kMaxBeamsPerSweep = 100000;

// The longest text line a reader accepts: twice what the longest valid one
// needs, a CARMEN ROBOTLASER1 (or a LaserScan row) of kMaxBeamsPerSweep
// readings and as many remissions, 20 characters each (8 MiB). A longer
// line is a binary file or a file without newlines.
constexpr size_t kMaxLineBytes = 8u << 20;

// The most beams (all sweeps together) a scans file may hold: 10 million,
// 160 MB parsed (an angle and a range each). That is 27,000 sweeps of 361
// beams, twice the 13,631 sweeps of the whole Intel Research Lab log; a
// calibration gains nothing from more, its error then set by the map.
constexpr size_t kMaxBeams = 10000000;

// The most walls a map may have: a million (about 100 MB while read, more
// in the map index), far beyond a building plan's thousands.
constexpr size_t kMaxWalls = 1000000;

// The most points a map of points may have: 2 million (about 300 MB while
// they are made walls), 20 km of walls at a point a centimetre, finer than
// the extraction needs (its tolerance is three times the points' scatter):
// thin a denser cloud first.
constexpr size_t kMaxMapPoints = 2000000;

// The largest YAML file (a sensor model, a ROS map, a network config):
// 4 MiB, a network of 20,000 sensors. yaml-cpp holds the whole document as
// a tree of many times its size.
constexpr size_t kMaxYamlBytes = 4u << 20;

// The most DXF groups (code and value line pairs) of the HEADER, TABLES,
// BLOCKS and ENTITIES sections held while a drawing is read: 2 million,
// about 150 MB held (75 bytes a group with its entity's share), a plan of
// 150,000 LINEs. Other sections (CLASSES, OBJECTS) are skipped as they
// stream by; a bigger drawing is mostly annotation, to purge or leave on
// layers not exported.
constexpr size_t kMaxDxfGroups = 2000000;

// The most points a map index samples its walls to (points_per_metre times
// their length): 5 million, about 300 MB with the kd-tree over them (60
// bytes a point), 100 km of walls at the paper's 50 per metre. More is a
// unit mistake (a drawing in millimetres, a circle of 900 km) or a density
// no sensor's noise can use.
constexpr double kMaxSampledPoints = 5e6;

// The densest sampling a map index accepts: 1000 points per metre, a point
// a millimetre, ten times finer than the best LRF's noise.
constexpr double kMaxPointsPerMetre = 1000.0;

// The most memory one raster a search derives from the map may take (a
// distance field, a score grid, a pyramid of them counted together): 512
// MiB, 134 million floats, a 2.9 km square at 0.25 m for one field (the
// branch and bound's pyramid of up to 11 levels: an 880 m square). Rasters
// span only where the sensor can be and what its beams reach, so a bigger
// one is a map in the wrong unit (millimetres as metres, a ROS map of 100 m
// cells) rather than a site.
constexpr double kMaxRasterBytes = 512.0 * (1 << 20);

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_LIMITS_H_
