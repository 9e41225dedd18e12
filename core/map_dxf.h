#ifndef LRFCAL_CORE_MAP_DXF_H_
#define LRFCAL_CORE_MAP_DXF_H_

#include <istream>
#include <string>
#include <vector>

#include "core/map.h"

namespace lrfcal {

// Reads the walls of an ASCII DXF drawing (any AutoCAD version's group-code
// pairs; binary DXF is refused). Only the ENTITIES section's model space is
// read, projected onto the plan (z ignored):
//   LINE                      one wall;
//   LWPOLYLINE, POLYLINE      a wall per edge, closing edge when flag 1 is
//                             set; bulges (arc edges) become chords;
//   ARC, CIRCLE               chords within options.chord_tolerance_m.
// Annotation (TEXT, MTEXT, DIMENSION, HATCH, POINT, ...) is skipped with one
// warning per type. Any other entity on a selected layer (INSERT, SPLINE,
// ELLIPSE, meshes, ...) is an InputError: a wall left out silently would
// be a wrong map. Coordinates are scaled by options.unit_m or $INSUNITS.
// Errors name the file, the line and the entity (type and handle).
Map ParseDxfMap(std::istream& in, const std::string& file_name,
                const DxfOptions& options,
                std::vector<std::string>* warnings = nullptr);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_MAP_DXF_H_
