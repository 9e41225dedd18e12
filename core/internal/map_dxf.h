#ifndef LRFCAL_CORE_INTERNAL_MAP_DXF_H_
#define LRFCAL_CORE_INTERNAL_MAP_DXF_H_

#include <istream>
#include <string>
#include <vector>

#include "core/map.h"

namespace lrfcal {

// Reads the walls of a DXF drawing: ASCII (any AutoCAD version's group-code
// pairs) or binary (R12's 1-byte and R13+'s 2-byte group codes, after the
// "AutoCAD Binary DXF" sentinel with CR LF or LF). The ENTITIES section's
// model space is read, projected onto the plan (z ignored):
//   LINE                      one wall;
//   LWPOLYLINE, POLYLINE      a wall per edge, closing edge when flag 1 is
//                             set; bulges (arc edges) become chords;
//   ARC, CIRCLE               chords within options.chord_tolerance_m;
//   ELLIPSE                   chords likewise (arcs of it too);
//   SPLINE                    (NURBS, by its control points, knots and
//                             weights) chords likewise, each knot span
//                             halved until they are within the tolerance;
//   HELIX                     its spline (the AcDbSpline groups), projected:
//                             a vertical helix's plan is its circle;
//   SOLID, TRACE              its outline (corners drawn 1, 2, 4, 3);
//   MLINE                     each element's line through its vertices'
//                             miters, drawn in its dashes (MLEDIT's cuts,
//                             doors, left open); caps (MLINESTYLE) not read;
//   INSERT (and MINSERT)      its block's entities, placed by the insertion
//                             point, x/y scale (negative: mirrored),
//                             rotation, rows and columns, less the block's
//                             base point; nested to kMaxBlockDepth (64)
//                             levels and 1e6 entities drawn in all. Arcs
//                             under a mirrored or non-uniform scale are
//                             ellipse arcs: their chords are placed.
// A block's entities on layer "0" are on their INSERT's layer (as CAD
// programs draw them); options.layers selects the entities drawn, whatever
// the layer of the INSERTs that reach them. A block that inserts itself,
// directly or through others, or an INSERT of a block not in the BLOCKS
// section, or of an xref, is an InputError.
// A 3DFACE is its visible edges (group 70's flags hide edges), projected to
// the plan: a vertical face is one wall. Entities in planes tilted from the
// plan (extrusion neither +z nor -z), those marked invisible (group 60) and
// those on layers the LAYER table freezes or turns off (unless
// options.layers names them) are skipped, with a warning each.
// Annotation (TEXT, MTEXT, DIMENSION, HATCH, POINT, ATTRIB ...) is skipped
// with one warning per type. Any other entity on a selected layer (3DSOLID,
// meshes, a SPLINE of fit points only, ...) is an InputError: a wall left out
// silently would be a wrong map. Coordinates are scaled by options.unit_m or
// $INSUNITS. Errors name the file, the line (a binary file's byte offset) and
// the entity (type and handle).
Map ParseDxfMap(std::istream& in, const std::string& file_name,
                const DxfOptions& options,
                std::vector<std::string>* warnings = nullptr);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_MAP_DXF_H_
