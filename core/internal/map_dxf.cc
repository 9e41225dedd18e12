// DXF is read by hand rather than with dxflib: dxflib gives no line numbers,
// reads "1.5abc" as 1.5 and "abc" as 0, turns a line longer than 1024 bytes
// into a silently shifted stream of groups, and allocates whatever vertex
// count a file claims (an abort under fuzzing). The subset walls need is
// small: group-code pairs, four sections, eight entity types.

#include "core/internal/map_dxf.h"

#include <glog/logging.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "core/error.h"
#include "core/internal/limits.h"
#include "core/internal/text_fields.h"
#include "core/internal/wall_builder.h"

namespace lrfcal {
namespace {

// One chord per this many radians at most, whatever the tolerance: a curve
// needing more is a unit mistake or a corrupt radius.
constexpr int kMaxChordsPerCurve = 100000;

// Blocks nest a few levels in a plan (a door in a wall type in a storey);
// a self-insert is caught by name before this, so the cap only meets a
// hostile file, and bounds the recursion's stack (a few hundred bytes a
// level).
constexpr int kMaxBlockDepth = 64;

// A SPLINE's degree: CAD programs draw degree 3 (rarely more); de Boor's
// evaluation costs degree^2 a point, so a degree beyond this is taken for
// a corrupt file.
constexpr int kMaxSplineDegree = 25;

// The point at 't' of the NURBS of 'degree', 'knots' and homogeneous control
// points 'cw' (w x, w y, w), 't' in knot span [knots[span], knots[span+1]]
// (de Boor's algorithm).
Eigen::Vector2d SplinePoint(const std::vector<double>& knots,
                            const std::vector<Eigen::Vector3d>& cw, int degree,
                            int span, double t) {
  Eigen::Vector3d d[kMaxSplineDegree + 1];
  for (int j = 0; j <= degree; ++j) d[j] = cw[span - degree + j];
  for (int r = 1; r <= degree; ++r) {
    for (int j = degree; j >= r; --j) {
      const int i = span - degree + j;
      const double den = knots[i + degree - r + 1] - knots[i];
      const double a = den > 0.0 ? (t - knots[i]) / den : 0.0;
      d[j] = (1.0 - a) * d[j - 1] + a * d[j];
    }
  }
  return d[degree].head<2>() / d[degree].z();
}

// Entities drawn through INSERTs, every copy counted (and every MINSERT
// cell, even of an empty block): each is at most one wall's worth of work
// or more, so beyond the map's wall cap (kMaxWalls) the map could not be
// held anyway; it stops a few nested arrays (10 inserts of 10 inserts, 10
// levels deep: 1e10) from running for hours.
constexpr size_t kMaxExpandedEntities = internal::kMaxWalls;

// What a map's walls span (the larger side of their extent) in a building
// plan: from a room (1 m) to a campus (10 km). The unit mix-ups of CAD
// files (m for mm 1000x, m for inch 39x, cm 100x, mm for inch 25.4x) move
// a plan of 10-500 m out of it; a span outside is a warning, not an error:
// a test rig may be small.
constexpr double kMinPlausibleSpanM = 1.0;
constexpr double kMaxPlausibleSpanM = 1e4;

// The units a user can name, and what they are in metres.
struct NamedUnit {
  const char* name;
  double metres;
};
constexpr NamedUnit kNamedUnits[] = {
    {"m", 1.0}, {"mm", 1e-3}, {"cm", 1e-2}, {"in", 0.0254}, {"ft", 0.3048}};
// The entities read as walls, as the messages list them.
constexpr const char* kWallEntities =
    "LINE, LWPOLYLINE, POLYLINE, ARC, CIRCLE, ELLIPSE, SPLINE, HELIX, MLINE, "
    "SOLID, TRACE, 3DFACE and INSERT of them";
// How every message that doubts the units ends.
constexpr const char* kSetUnits =
    " Set them with --map_units=m|mm|cm|in|ft (DxfOptions::unit_m)";

std::string UnitText(double metres);

// "mm" for 1e-3, or "" for a unit without a short name.
std::string UnitName(double metres) {
  for (const NamedUnit& u : kNamedUnits) {
    if (u.metres == metres) return u.name;
  }
  return "";
}

// A group: the code line and the value line after it.
struct Group {
  int code = 0;
  std::string value;  // trimmed
  int line = 0;       // 1-based line of the value
};

std::string Trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::string Upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(c));
  return text;
}

// The groups of a DXF file, ASCII or binary, one at a time: the reader above
// them is the same for both.
class GroupSource {
 public:
  virtual ~GroupSource() = default;
  // The next group into 'g'; false at the end of the file.
  virtual bool Next(Group* g) = 0;
};

// Streams the groups of an ASCII DXF file, a code line and a value line at a
// time (each bounded by ReadTextLine), never holding the whole file.
class AsciiGroupReader : public GroupSource {
 public:
  AsciiGroupReader(std::istream& in, const std::string& file)
      : in_(in), file_(file) {}

  bool Next(Group* g) override {
    std::string code_text;
    if (!Line(&code_text)) return false;
    const int line = line_;
    code_text = Trim(code_text);
    // Group codes run from -5 to 1071.
    const bool digits =
        !code_text.empty() && code_text.size() <= 5 &&
        std::all_of(code_text.begin() + (code_text[0] == '-' ? 1 : 0),
                    code_text.end(), [](char c) { return std::isdigit(c); }) &&
        code_text != "-";
    if (!digits) {
      throw InputError(file_, line,
                       "group code '" + code_text.substr(0, 40) +
                           "' is not an integer: not an ASCII DXF file, or "
                           "a line added or lost");
    }
    std::string value;
    if (!Line(&value)) {
      throw InputError(
          file_, line,
          "group code " + code_text + " has no value line: truncated file?");
    }
    g->code = std::stoi(code_text);
    g->value = Trim(value);
    g->line = line + 1;
    return true;
  }

 private:
  bool Line(std::string* text) {
    if (!internal::ReadTextLine(in_, file_, line_ + 1, text,
                                /*allow_ctrl_z=*/true)) {
      return false;
    }
    ++line_;
    if (ctrl_z_line_ > 0) {
      // Ctrl-Z ends a DOS-era file: anything after it is not text.
      throw InputError(file_, ctrl_z_line_,
                       "not a text line (control byte 26): is this a binary "
                       "file?");
    }
    const size_t z = text->find('\x1a');
    if (z != std::string::npos) {
      if (text->find_first_not_of('\x1a', z) != std::string::npos) {
        throw InputError(file_, line_,
                         "not a text line (control byte 26): is this a "
                         "binary file?");
      }
      text->resize(z);
      ctrl_z_line_ = line_;
      // A line of Ctrl-Z alone is no line: the file ends before it.
      if (z == 0) return Line(text);
    }
    return true;
  }

  std::istream& in_;
  const std::string& file_;
  int line_ = 0;
  int ctrl_z_line_ = 0;  // the line of a closing Ctrl-Z
};

// What a binary DXF starts with: AutoCAD's "AutoCAD Binary DXF\r\n\x1a\0",
// or with "\n" for "\r\n" (as dxf-rs writes it).
constexpr char kBinarySentinel[] = "AutoCAD Binary DXF";

// Streams the groups of a binary DXF file (the sentinel read already). Group
// codes are 1 byte in R12 files (255: a 2-byte code follows) and 2 bytes
// from R13 on, little-endian; each value is typed by its code as the DXF
// reference's group code ranges say. A group's 'line' is its byte offset,
// which the errors name.
class BinaryGroupReader : public GroupSource {
 public:
  BinaryGroupReader(std::istream& in, const std::string& file, long offset)
      : in_(in), file_(file), offset_(offset) {
    // The first group is 0/SECTION: its code's second byte is 0 in 2-byte
    // codes, 'S' in 1-byte ones.
    const int first = in_.get();
    const int second = in_.peek();
    if (first != std::char_traits<char>::eof()) in_.unget();
    wide_ = second == 0;
  }

  bool Next(Group* g) override {
    if (ended_) return false;
    const long start = offset_;
    int b = Byte(false);
    if (b < 0) return false;
    int code = 0;
    if (wide_) {
      code = static_cast<int16_t>(b | (Byte(true) << 8));
    } else if (b == 255) {
      const int low = Byte(true);
      code = static_cast<int16_t>(low | (Byte(true) << 8));
    } else {
      code = b;
    }
    if (code < -5 || code > 1071) {
      Fail(start, "group code " + std::to_string(code) +
                      " is not a DXF group code (-5 to 1071): a corrupt "
                      "binary DXF file");
    }
    g->code = code;
    g->line = Line(start);
    g->value = Value(code, start);
    if (code == 0 && g->value == "EOF") ended_ = true;
    return true;
  }

 private:
  [[noreturn]] void Fail(long offset, const std::string& problem) const {
    throw InputError(file_, 0,
                     "byte " + std::to_string(offset) + ": " + problem);
  }
  // Offsets beyond int are a file beyond 2 GB: the group cap stops a
  // drawing long before.
  int Line(long offset) const {
    if (offset > std::numeric_limits<int>::max()) {
      Fail(offset, "binary DXF beyond 2 GB");
    }
    return static_cast<int>(offset);
  }
  // The next byte; -1 at the end, an error there when 'needed'.
  int Byte(bool needed) {
    const int c = in_.get();
    if (c == std::char_traits<char>::eof()) {
      if (needed) Fail(offset_, "the file ends inside a group: truncated?");
      return -1;
    }
    ++offset_;
    return c;
  }
  uint64_t Little(int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) {
      v |= static_cast<uint64_t>(Byte(true)) << (8 * i);
    }
    return v;
  }
  std::string Value(int code, long start) {
    auto in = [code](int lo, int hi) { return code >= lo && code <= hi; };
    char text[32];
    if (in(10, 59) || in(110, 149) || in(210, 239) || in(460, 469) ||
        in(1010, 1059)) {
      const uint64_t bits = Little(8);
      double v;
      std::memcpy(&v, &bits, sizeof(v));
      std::snprintf(text, sizeof(text), "%.17g", v);
      return text;
    }
    if (in(60, 79) || in(170, 179) || in(270, 289) || in(370, 389) ||
        in(400, 409) || in(1060, 1070)) {
      return std::to_string(static_cast<int16_t>(Little(2)));
    }
    if (in(90, 99) || in(420, 429) || in(440, 459) || code == 1071) {
      return std::to_string(static_cast<int32_t>(Little(4)));
    }
    if (in(160, 169)) return std::to_string(static_cast<int64_t>(Little(8)));
    if (in(290, 299)) return std::to_string(Byte(true));
    if (in(310, 319) || code == 1004) {
      // A chunk of bytes (thumbnails, proxy graphics): nothing for walls.
      const int length = Byte(true);
      for (int i = 0; i < length; ++i) Byte(true);
      return "";
    }
    // Every other code is a string, NUL-terminated.
    std::string value;
    for (int c = Byte(true); c != 0; c = Byte(true)) {
      if (value.size() >= internal::kMaxLineBytes) {
        Fail(start, "a string of group " + std::to_string(code) +
                        " longer than " +
                        std::to_string(internal::kMaxLineBytes) +
                        " bytes: a corrupt binary DXF file");
      }
      value.push_back(static_cast<char>(c));
    }
    return Trim(value);
  }

  std::istream& in_;
  const std::string& file_;
  long offset_;
  bool wide_ = false;
  bool ended_ = false;  // after 0/EOF: what follows is not read
};

// The skipped_ key of entities in planes tilted from the plan.
constexpr char kOutOfPlan[] = "out-of-plan (tilted)";

// An entity of the ENTITIES section: its type and the groups after it.
struct Entity {
  std::string type;
  int line = 0;  // of the type name
  std::vector<Group> groups;
  std::string handle;
  std::string layer = "0";
  bool paper_space = false;
  bool invisible = false;  // group 60 set: not shown

  // "LINE 1F", or "LINE" when the file has no handles.
  std::string Name() const {
    return handle.empty() ? type : type + " " + handle;
  }
};

// A block of the BLOCKS section: drawn where an INSERT places it.
struct Block {
  std::string name;                                // as written
  int line = 0;                                    // of its BLOCK
  Eigen::Vector2d base = Eigen::Vector2d::Zero();  // drawing units
  bool external = false;  // an xref: its entities are in another file
  std::vector<Entity> entities;
};

// Where the entities being read land: map metres = linear * p + offset for
// a point p in their drawing units (the units' scale, then every enclosing
// INSERT's).
struct Placement {
  Eigen::Matrix2d linear = Eigen::Matrix2d::Identity();
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  // The most 'linear' stretches a length (its largest singular value): a
  // chord's stray from a curve grows by at most this.
  double stretch = 1.0;
  // The INSERT's layer, which its block's entities on layer "0" take (as
  // CAD programs draw them); empty outside blocks.
  std::string layer;
  std::vector<std::string> chain;  // blocks being drawn, outermost first

  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const {
    return linear * p + offset;
  }
};

class DxfReader {
 public:
  DxfReader(const std::string& file, const DxfOptions& options,
            std::vector<std::string>* warnings)
      : file_(file), options_(options), walls_(file, warnings) {}

  Map Read(std::istream& in);

 private:
  // The ASCII or binary groups of 'in', by its first bytes.
  std::unique_ptr<GroupSource> OpenGroups(std::istream& in);

  // What the sections of the file hold, as ReadSections gathers them.
  struct Sections {
    std::vector<Entity> entities;        // of the ENTITIES section
    std::vector<Entity> block_entities;  // of the BLOCKS section
    bool have_entities = false;
    bool have_eof = false;
    bool any = false;   // any group at all
    int last_line = 0;  // of the last group read
    size_t held = 0;    // groups kept, against kMaxDxfGroups
  };
  // The sections up to 0/EOF (what follows it must still be groups).
  void ReadSections(GroupSource& reader, Sections* sections);
  // The section whose 0/SECTION is on 'section_line', from its name to its
  // 0/ENDSEC: the entities of ENTITIES and BLOCKS kept, HEADER and TABLES
  // read.
  void ReadSection(GroupSource& reader, int section_line, Sections* sections);
  // Fails unless the drawing has every layer the options name.
  void CheckLayersInDrawing() const;
  // Units in the options replace the header's (with a warning if they
  // differ).
  void UseUnitsGiven();
  // The warnings for the entities skipped (not walls) or hidden.
  void WarnSkipped();
  // With no layers chosen and more than one read, the warning that lists
  // them: furniture, text and grid layers read as walls.
  void WarnEveryLayerRead();

  // A binary file's "line" is a byte offset, said as one.
  [[noreturn]] void Fail(int line, const std::string& problem) const {
    if (binary_ && line > 0) {
      throw InputError(file_, 0,
                       "byte " + std::to_string(line) + ": " + problem);
    }
    throw InputError(file_, line, problem);
  }
  [[noreturn]] void Fail(const Entity& e, int line,
                         const std::string& problem) const {
    Fail(line, e.Name() + ": " + problem);
  }
  // "plan.dxf:12" (or "plan.dxf: byte 12"), for warnings.
  std::string Where(int line) const {
    return file_ + (binary_ ? ": byte " : ":") + std::to_string(line);
  }

  void ReadHeader(const std::vector<Group>& groups);
  // The warning when the walls' span is implausible for a building plan in
  // the units used.
  void CheckUnits(const Map& map);
  void ReadLayerTable(const std::vector<Group>& groups);
  // Adds a group of the ENTITIES section: a 0 starts an entity, the others
  // belong to the last one.
  void AddToEntities(Group&& g, std::vector<Entity>* entities) const;
  // The blocks of the BLOCKS section's entities (BLOCK ... ENDBLK each).
  void ReadBlocks(std::vector<Entity>&& entities);
  // Reads 'entities' placed by place_ (model space, or a block's).
  void ReadEntities(const std::vector<Entity>& entities);
  // Draws the block that the INSERT (or MINSERT) at entities[i] names; returns
  // the index of its last entity (a SEQEND after ATTRIBs, or i).
  size_t ReadInsert(const std::vector<Entity>& entities, size_t i);
  // The index of the INSERT at entities[i]'s last entity: its SEQEND when
  // attributes follow it (counted as skipped), else i.
  size_t SkipAttributes(const std::vector<Entity>& entities, size_t i);
  // The block the INSERT 'e' draws; fails when it is missing, inserts
  // itself, nests too deep or is an external reference.
  const Block& InsertedBlock(const Entity& e) const;
  // Where an INSERT puts its block, and a MINSERT its grid of copies.
  struct InsertGeometry {
    double x = 0.0, y = 0.0;    // the insertion point
    double sx = 1.0, sy = 1.0;  // the scales
    double rotation_deg = 0.0;
    int columns = 1, rows = 1;
    double column_step = 0.0, row_step = 0.0;
  };
  InsertGeometry ReadInsertGeometry(const Entity& e) const;
  // Reads 'block' placed as the INSERT 'e' puts it, once per copy.
  void DrawInsert(const Entity& e, const Block& block,
                  const InsertGeometry& geometry);

  // The layer 'e' is drawn on: its own, or its INSERT's when it is "0".
  const std::string& LayerOf(const Entity& e) const {
    return e.layer == "0" && !place_.layer.empty() ? place_.layer : e.layer;
  }
  bool Selected(const Entity& e) const;
  // Whether a CAD program shows 'e' (on the layer LayerOf gives): not when
  // it is invisible (group 60 set) or its layer is frozen or off in the
  // LAYER table, unless the options name that layer. A wall left out of a
  // plan's view (construction lines, an old layout on a frozen layer) is
  // not a wall the plan shows; read, it moved poses (GDAL's frozen-off
  // test file: 1,466 m of walls where the drawing shows 240 m). Counts
  // what it hides, for the warnings.
  bool Shown(const Entity& e);
  // The same for an INSERT, which hides its whole block when invisible or
  // on a frozen layer; on a layer that is off, only the block's entities
  // on layer 0 (which take the INSERT's layer) are hidden, by Shown.
  bool InsertShown(const Entity& e);
  // The options name 'layer' (any case).
  bool Named(const std::string& layer) const {
    return selected_.count(Upper(layer)) > 0;
  }
  // The one group 'code' of 'e' (an error if repeated), or null.
  const Group* Find(const Entity& e, int code) const;
  double Number(const Entity& e, const Group& g, const std::string& what) const;
  double Required(const Entity& e, int code, const std::string& what) const;
  double Optional(const Entity& e, int code, const std::string& what,
                  double default_value) const;
  int Flags(const Entity& e, int code) const;
  // +1, or -1 when the entity's extrusion is (0, 0, -1): its object
  // coordinate system then has x mirrored.
  double OcsSign(const Entity& e) const;
  // Whether 'e' lies in a plane tilted from the plan (its extrusion neither
  // +z nor -z): a 3D element (a ramp, a roof, a cut face), whose outline in
  // the plan is no wall. Such entities are skipped with a warning, not
  // refused: a drawing of walls with one of them (ezdxf's POLI-ALL210) is
  // still a plan.
  bool Tilted(const Entity& e) const;
  // The extrusion (groups 210, 220, 230; +z when absent).
  Eigen::Vector3d Extrusion(const Entity& e) const;

  // Map coordinates of a drawing point, checked against kMaxCoordinateM.
  Eigen::Vector2d Point(const Entity& e, int line,
                        const Eigen::Vector2d& p) const {
    return Checked(e, line, place_.Apply(p));
  }
  // 'p_m' (map metres) if within kMaxCoordinateM.
  Eigen::Vector2d Checked(const Entity& e, int line,
                          const Eigen::Vector2d& p_m) const;
  // Line of group 'code' of 'e', or of the entity when it lacks one.
  int LineOf(const Entity& e, int code) const {
    const Group* g = Find(e, code);
    return g != nullptr ? g->line : e.line;
  }
  int Chords(const Entity& e, int line, double radius_m,
             double sweep_rad) const;
  // Adds chords of the arc center + axes * (cos a, sin a), drawing units,
  // for a from 'start_rad' through 'sweep_rad' (signed, counter-clockwise):
  // a circle's axes are radius * I, an ellipse's its major and minor axes.
  // The chords are placed, not the arc: under a mirrored or non-uniformly
  // scaled INSERT a circle's arc is an ellipse's, its chords the placed
  // ones, their stray grown by at most the placed axes' largest stretch,
  // which the chord count allows for.
  void AddArc(const Entity& e, int line, const Eigen::Vector2d& center,
              const Eigen::Matrix2d& axes, double start_rad, double sweep_rad);
  // Adds the edge p -> q (drawing units) of a polyline with 'bulge' (tan of
  // a quarter of the included angle, positive counter-clockwise).
  void AddEdge(const Entity& e, int line, const Eigen::Vector2d& p,
               const Eigen::Vector2d& q, double bulge);
  void AddWall(const Entity& e, int line, const Eigen::Vector2d& a,
               const Eigen::Vector2d& b);
  // The wall a-b (map metres), a chord of a curve whose tangents at a and
  // b are 'ta' and 'tb' in drawing units (WallBuilder::AddChord). A chord
  // turning a quarter turn or more (a tiny circle's) is a plain wall: the
  // blend of its tangents says little of the curve.
  void AddChord(const Entity& e, int line, const Eigen::Vector2d& a,
                const Eigen::Vector2d& b, const Eigen::Vector2d& ta,
                const Eigen::Vector2d& tb);

  struct Vertex {
    Eigen::Vector2d point;
    double bulge = 0.0;
    int line = 0;
  };
  void AddPolyline(const Entity& e, const std::vector<Vertex>& vertices,
                   bool closed);
  void ReadLine(const Entity& e);
  // A 3DFACE as a plan view draws it: its visible edges (group 70 bits 1,
  // 2, 4, 8 hide edges 1-4), projected to the plan. A vertical face (a
  // wall's face in a 3D model) is then one segment; an edge seen end on
  // (vertical) or drawn twice is not a wall of its own, and is dropped
  // without the zero-length and duplicate warnings.
  void Read3dFace(const Entity& e);
  void ReadSolid(const Entity& e);
  // The edges corner[k] -> corner[k + 1] (cyclic) not hidden by bit k of
  // 'hidden', each once, none of zero length, as walls; 'lines' name them.
  void AddOutline(const Entity& e, const Eigen::Vector2d (&corner)[4],
                  const int (&lines)[4], int hidden);
  void ReadCircle(const Entity& e);
  void ReadArc(const Entity& e);
  void ReadEllipse(const Entity& e);
  void ReadSpline(const Entity& e);
  // A SPLINE's knots (40), weights (41) and control points (10, 20: x, y
  // and the line of the x).
  void ReadSplineGroups(const Entity& e, std::vector<double>* knots,
                        std::vector<double>* weights,
                        std::vector<Eigen::Vector3d>* cw) const;
  // Fails unless the degree, the knots and the weights make a curve of
  // the 'n' control points.
  void CheckSpline(const Entity& e, int degree,
                   const std::vector<double>& knots,
                   const std::vector<double>& weights, size_t n) const;
  // A spline's chords so far: they join end to end.
  struct SplineChords {
    int count = 0;
    Eigen::Vector2d previous;  // the last one's end
    bool first = true;
  };
  // Adds the chords of knot span 'span' of the NURBS (SplinePoint).
  void AddSplineSpan(const Entity& e, const std::vector<double>& knots,
                     const std::vector<Eigen::Vector3d>& cw, int degree,
                     int span, SplineChords* chords);
  void ReadHelix(const Entity& e);
  void ReadMline(const Entity& e);
  // An MLINE's vertex: its point, its miter's direction and, per element
  // of the style, its parameters (41).
  struct MlineVertex {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    Eigen::Vector2d miter = Eigen::Vector2d::Zero();
    int line = 0;
    std::vector<std::vector<double>> params;  // per element
  };
  std::vector<MlineVertex> ReadMlineVertices(const Entity& e,
                                             int elements) const;
  // Fails unless there are as many vertices as group 72 says, each with
  // the parameters of the style's 'elements'.
  void CheckMlineVertices(const Entity& e, int elements,
                          const std::vector<MlineVertex>& vertices) const;
  // Element j of the segment from -> to: its dashes, as walls.
  void AddMlineElement(const Entity& e, const MlineVertex& from,
                       const MlineVertex& to, int j);
  void ReadLwPolyline(const Entity& e);
  // Reads the POLYLINE at entities[i] with its VERTEX entities and SEQEND;
  // returns the index of the SEQEND.
  size_t ReadPolyline(const std::vector<Entity>& entities, size_t i);

  const std::string& file_;
  const DxfOptions& options_;
  internal::WallBuilder walls_;
  bool binary_ = false;
  double unit_m_ = 1.0;
  // Where unit_m_ came from, for the messages: "$INSUNITS 4", or "".
  std::string unit_source_;
  std::string UnitSource() const {
    return unit_source_.empty() ? "no $INSUNITS, so metres" : unit_source_;
  }
  bool insunits_set_ = false;  // to a unit, not 0 (unitless)
  Placement place_;
  std::map<std::string, Block> blocks_;  // by upper-case name
  size_t expanded_ = 0;                  // entities drawn through INSERTs
  std::set<std::string> layers_;  // upper case, from the table and entities
  std::set<std::string> selected_;
  std::map<std::string, int> skipped_;  // annotation type -> count
  // Layers the LAYER table freezes or turns off (upper case -> "frozen" or
  // "off"), and the entities Shown hid by their layer as written ("" for
  // the invisible ones).
  std::map<std::string, std::string> hidden_layers_;
  std::map<std::string, int> hidden_;
  // Model-space entities (drawn through INSERTs too) by the layer they are
  // drawn on, as written.
  std::map<std::string, size_t> layer_entities_;
};

std::unique_ptr<GroupSource> DxfReader::OpenGroups(std::istream& in) {
  // An ASCII DXF starts with a group code (digits, blanks, a BOM, '-'),
  // never 'A'.
  if (in.peek() == 'A') {
    const size_t n = sizeof(kBinarySentinel) - 1;
    std::string head(n, '\0');
    in.read(&head[0], n);
    if (static_cast<size_t>(in.gcount()) == n && head == kBinarySentinel) {
      // "\r\n\x1a" or "\n\x1a", then NUL.
      std::string tail;
      int c = in.get();
      while (c != std::char_traits<char>::eof() && c != 0 && tail.size() < 3) {
        tail.push_back(static_cast<char>(c));
        c = in.get();
      }
      if (c != 0 || (tail != "\r\n\x1a" && tail != "\n\x1a")) {
        Fail(1,
             "starts as binary DXF, but not with its sentinel ('AutoCAD "
             "Binary DXF', CR LF, Ctrl-Z, NUL): a truncated or corrupt binary "
             "DXF");
      }
      binary_ = true;
      return std::make_unique<BinaryGroupReader>(
          in, file_, static_cast<long>(n + tail.size() + 1));
    }
    // Not binary: read again from the start as text, for its error.
    in.clear();
    in.seekg(0);
    if (!in) Fail(1, "not a DXF file (neither a group code nor binary DXF)");
  }
  return std::make_unique<AsciiGroupReader>(in, file_);
}

Map DxfReader::Read(std::istream& in) {
  std::unique_ptr<GroupSource> source = OpenGroups(in);
  for (const std::string& layer : options_.layers) {
    selected_.insert(Upper(layer));
  }
  Sections sections;
  ReadSections(*source, &sections);
  if (!sections.any) Fail(0, "empty DXF file");
  if (!sections.have_eof) {
    Fail(sections.last_line, "no 0/EOF at the end: truncated file?");
  }
  if (!sections.have_entities) Fail(0, "no ENTITIES section");
  for (const Entity& e : sections.entities) layers_.insert(Upper(e.layer));
  for (const Entity& e : sections.block_entities) {
    layers_.insert(Upper(e.layer));
  }
  ReadBlocks(std::move(sections.block_entities));
  CheckLayersInDrawing();
  UseUnitsGiven();
  place_.linear = unit_m_ * Eigen::Matrix2d::Identity();
  place_.stretch = unit_m_;
  ReadEntities(sections.entities);
  WarnSkipped();
  Map map = walls_.Finish(
      !hidden_.empty()
          ? std::string(" shown: what it draws is invisible or on frozen or "
                        "off layers (name them in --dxf_layers to read them)")
      : options_.layers.empty()
          ? std::string(" (none of ") + kWallEntities + " in model space)"
          : std::string(" on the selected layers"),
      " (" + UnitSource() + ")" + kSetUnits);
  CheckUnits(map);
  WarnEveryLayerRead();
  return map;
}

void DxfReader::ReadSections(GroupSource& reader, Sections* sections) {
  Group g;
  while (reader.Next(&g)) {
    sections->any = true;
    sections->last_line = g.line;
    if (g.code == 999) continue;  // comment
    if (g.code != 0 || (g.value != "SECTION" && g.value != "EOF")) {
      Fail(g.line, "expected 0 and SECTION or EOF, found " +
                       std::to_string(g.code) + " '" + g.value.substr(0, 40) +
                       "'");
    }
    if (g.value == "EOF") {
      sections->have_eof = true;
      // What follows is ignored, but must still be groups: a line lost
      // before it would have shifted them.
      while (reader.Next(&g)) {
      }
      break;
    }
    ReadSection(reader, g.line, sections);
  }
}

void DxfReader::ReadSection(GroupSource& reader, int section_line,
                            Sections* sections) {
  Group g;
  if (!reader.Next(&g) || g.code != 2) {
    Fail(section_line, "SECTION without a name (group 2)");
  }
  sections->last_line = g.line;
  const std::string name = g.value;
  if (name == "ENTITIES") {
    if (sections->have_entities) {
      Fail(section_line, "a second ENTITIES section");
    }
    sections->have_entities = true;
  }
  // CLASSES, OBJECTS, THUMBNAILIMAGE: nothing for walls, skipped as they
  // stream.
  const bool keep = name == "HEADER" || name == "TABLES" || name == "BLOCKS" ||
                    name == "ENTITIES";
  std::vector<Group> body;
  bool ended = false;
  while (reader.Next(&g)) {
    sections->last_line = g.line;
    if (g.code == 0 && g.value == "ENDSEC") {
      ended = true;
      break;
    }
    if (!keep) continue;
    if (++sections->held > internal::kMaxDxfGroups) {
      Fail(g.line,
           "more than " + std::to_string(internal::kMaxDxfGroups) +
               " groups in the HEADER, TABLES, BLOCKS and "
               "ENTITIES sections: a drawing too large to read (split it, "
               "or purge what is not walls)");
    }
    if (name == "ENTITIES") {
      AddToEntities(std::move(g), &sections->entities);
    } else if (name == "BLOCKS") {
      AddToEntities(std::move(g), &sections->block_entities);
    } else {
      body.push_back(std::move(g));
    }
  }
  if (!ended) {
    Fail(section_line, "section " + name + " has no 0/ENDSEC: truncated file?");
  }
  if (name == "HEADER") ReadHeader(body);
  if (name == "TABLES") ReadLayerTable(body);
}

void DxfReader::CheckLayersInDrawing() const {
  for (const std::string& layer : options_.layers) {
    if (!layers_.count(Upper(layer))) {
      std::string known;
      for (const std::string& l : layers_) {
        known += (known.empty() ? "" : ", ") + l;
      }
      Fail(0, "layer '" + layer + "' is not in the drawing (layers: " + known +
                  ")");
    }
  }
}

void DxfReader::UseUnitsGiven() {
  // The options' units win over $INSUNITS, also in a file without a HEADER.
  if (options_.unit_m > 0.0) {
    if (insunits_set_ && unit_m_ != options_.unit_m) {
      walls_.Warn(file_, "the units given (" + UnitText(options_.unit_m) +
                             ") override " + unit_source_ + " (" +
                             UnitText(unit_m_) + ")");
    }
    unit_m_ = options_.unit_m;
    unit_source_ = "the units given";
  }
}

void DxfReader::WarnSkipped() {
  for (const auto& [type, count] : skipped_) {
    walls_.Warn(file_, "skipped " + std::to_string(count) + " " + type +
                           (count == 1 ? " entity" : " entities") +
                           " (not walls)");
  }
  for (const auto& [layer, count] : hidden_) {
    const std::string n =
        std::to_string(count) + (count == 1 ? " entity" : " entities");
    walls_.Warn(file_, layer.empty()
                           ? "skipped " + n +
                                 " marked invisible (group 60), which a CAD "
                                 "program does not show"
                           : "skipped " + n + " on layer '" + layer +
                                 "', which the drawing has " +
                                 hidden_layers_[Upper(layer)] +
                                 ": a CAD program does not show them. Name "
                                 "it in --dxf_layers to read it");
  }
}

void DxfReader::WarnEveryLayerRead() {
  if (options_.layers.empty() && layer_entities_.size() > 1) {
    // Furniture, text and grid layers read as walls are a likely mistake:
    // the layers say which to choose.
    std::string list;
    for (const auto& [layer, count] : layer_entities_) {
      list += (list.empty() ? "" : ", ") + layer + " (" +
              std::to_string(count) + ")";
    }
    walls_.Warn(file_, std::string(hidden_.empty() ? "every layer was read"
                                                   : "every layer shown was "
                                                     "read") +
                           "; the layers (entities): " + list +
                           ". Choose the walls' with --dxf_layers=A,B "
                           "(DxfOptions::layers)");
  }
}

std::string UnitText(double metres) {
  const std::string name = UnitName(metres);
  if (!name.empty()) return name;
  char text[64];
  std::snprintf(text, sizeof(text), "%g m a unit", metres);
  return text;
}

void DxfReader::CheckUnits(const Map& map) {
  const Eigen::Vector2d size = map.bounds().max - map.bounds().min;
  const double span = size.maxCoeff();
  if (span >= kMinPlausibleSpanM && span <= kMaxPlausibleSpanM) return;
  // The named units in which it would be a plan, with what it would span.
  std::string fits;
  for (const NamedUnit& u : kNamedUnits) {
    const double s = span / unit_m_ * u.metres;
    if (s >= kMinPlausibleSpanM && s <= kMaxPlausibleSpanM) {
      char one[64];
      std::snprintf(one, sizeof(one), "%s%s %.3g m", fits.empty() ? "" : ", ",
                    u.name, s);
      fits += one;
    }
  }
  char text[500];
  std::snprintf(
      text, sizeof(text),
      "the walls span %.3g m by %.3g m, outside the 1 m to 10 km of a "
      "building plan, in %s units (%s): wrong units?%s%s%s%s",
      size.x(), size.y(), UnitText(unit_m_).c_str(), UnitSource().c_str(),
      fits.empty() ? "" : " It would span (in): ", fits.c_str(),
      fits.empty() ? "" : ".", kSetUnits);
  walls_.Warn(file_, text);
}

void DxfReader::ReadHeader(const std::vector<Group>& groups) {
  for (size_t i = 0; i < groups.size(); ++i) {
    if (groups[i].code != 9 || groups[i].value != "$INSUNITS") continue;
    if (i + 1 >= groups.size() || groups[i + 1].code != 70) {
      Fail(groups[i].line, "$INSUNITS without its value (group 70)");
    }
    const Group& g = groups[i + 1];
    double units = 0.0;
    if (!internal::ParseDouble(g.value, &units) || units != std::floor(units)) {
      Fail(g.line, "$INSUNITS '" + g.value + "' is not an integer");
    }
    // AutoCAD's unit codes 0-21; 0 is "unitless", taken for metres.
    static const double kMetres[] = {1.0,
                                     0.0254,
                                     0.3048,
                                     1609.344,
                                     1e-3,
                                     1e-2,
                                     1.0,
                                     1e3,
                                     2.54e-8,
                                     2.54e-5,
                                     0.9144,
                                     1e-10,
                                     1e-9,
                                     1e-6,
                                     0.1,
                                     10.0,
                                     100.0,
                                     1e9,
                                     1.495978707e11,
                                     9.4607304725808e15,
                                     3.0856775814913673e16,
                                     1200.0 / 3937.0};
    if (units < 0 || units > 21) {
      Fail(g.line, "$INSUNITS " + g.value + " is not a unit code 0-21");
    }
    unit_m_ = kMetres[static_cast<int>(units)];
    unit_source_ = "$INSUNITS " + g.value;
    insunits_set_ = units != 0;
    if (!insunits_set_) unit_source_ += ", unitless, taken for metres";
  }
}

void DxfReader::ReadLayerTable(const std::vector<Group>& groups) {
  // Table entries start with "0 LAYER"; the entry's name is its group 2,
  // its flags group 70 (1: frozen) and its colour group 62 (negative: the
  // layer is off). ("0 TABLE / 2 LAYER" opens the table itself, hence the
  // entry type.)
  std::string entry, name;
  double flags = 0.0, colour = 0.0;
  auto finish = [&] {
    if (entry != "LAYER" || name.empty()) return;
    layers_.insert(Upper(name));
    if (static_cast<int>(flags) & 1) {
      hidden_layers_[Upper(name)] = "frozen";
    } else if (colour < 0.0) {
      hidden_layers_[Upper(name)] = "off";
    }
  };
  // Both are 16-bit integers in the format: flags 0-65535 (as Flags reads
  // an entity's), a colour -32768-32767 (ACI numbers are at most 257).
  auto number = [this](const Group& g, const char* what, double low,
                       double high) {
    double v = 0.0;
    if (!internal::ParseDouble(g.value, &v) || v != std::floor(v) || v < low ||
        v > high) {
      char text[200];
      std::snprintf(text, sizeof(text),
                    "LAYER %s '%.40s' is not an integer %.0f to %.0f", what,
                    g.value.c_str(), low, high);
      Fail(g.line, text);
    }
    return v;
  };
  for (const Group& g : groups) {
    if (g.code == 0) {
      finish();
      entry = g.value;
      name.clear();
      flags = colour = 0.0;
    } else if (entry == "LAYER") {
      if (g.code == 2) name = g.value;
      if (g.code == 70) flags = number(g, "flags (group 70)", 0, 65535);
      if (g.code == 62) {
        colour = number(g, "colour (group 62)", -32768, 32767);
      }
    }
  }
  finish();
}

void DxfReader::AddToEntities(Group&& g, std::vector<Entity>* entities) const {
  if (g.code == 0) {
    if (g.value.empty()) Fail(g.line, "entity without a type name");
    Entity e;
    e.type = std::move(g.value);
    e.line = g.line;
    entities->push_back(std::move(e));
    return;
  }
  if (g.code == 999) return;
  if (entities->empty()) {
    Fail(g.line, "expected 0 and an entity type, found group code " +
                     std::to_string(g.code));
  }
  Entity& e = entities->back();
  if (g.code == 5) e.handle = g.value;
  if (g.code == 8) e.layer = g.value;
  if (g.code == 67) e.paper_space = g.value == "1";
  if (g.code == 60) e.invisible = g.value == "1";
  e.groups.push_back(std::move(g));
}

bool DxfReader::Selected(const Entity& e) const {
  return selected_.empty() || Named(LayerOf(e));
}

bool DxfReader::Shown(const Entity& e) {
  if (e.invisible) {
    ++hidden_[""];
    return false;
  }
  const std::string layer = LayerOf(e);
  if (!hidden_layers_.count(Upper(layer)) || Named(layer)) return true;
  ++hidden_[layer];
  return false;
}

bool DxfReader::InsertShown(const Entity& e) {
  const auto h = hidden_layers_.find(Upper(LayerOf(e)));
  const bool frozen =
      h != hidden_layers_.end() && h->second == "frozen" && !Named(LayerOf(e));
  return e.invisible || frozen ? Shown(e) : true;
}

void DxfReader::ReadBlocks(std::vector<Entity>&& entities) {
  Block* block = nullptr;  // the one open
  for (Entity& e : entities) {
    if (e.type == "BLOCK") {
      if (block != nullptr) {
        Fail(e, e.line,
             "inside block '" + block->name + "' (line " +
                 std::to_string(block->line) + "), which has no ENDBLK");
      }
      const Group* name = Find(e, 2);
      if (name == nullptr || name->value.empty()) {
        Fail(e, e.line, "block without a name (group 2)");
      }
      const std::string key = Upper(name->value);
      if (blocks_.count(key)) {
        Fail(e, name->line,
             "block '" + name->value + "' defined twice (first at line " +
                 std::to_string(blocks_[key].line) + ")");
      }
      block = &blocks_[key];
      block->name = name->value;
      block->line = e.line;
      block->base = {Optional(e, 10, "base x", 0.0),
                     Optional(e, 20, "base y", 0.0)};
      // Flags 4 and 8: an external reference, attached or overlaid.
      block->external = (Flags(e, 70) & (4 | 8)) != 0;
    } else if (e.type == "ENDBLK") {
      if (block == nullptr) Fail(e, e.line, "without a BLOCK before it");
      block = nullptr;
    } else {
      if (block == nullptr) {
        Fail(e, e.line, "in the BLOCKS section outside a BLOCK ... ENDBLK");
      }
      block->entities.push_back(std::move(e));
    }
  }
  if (block != nullptr) {
    Fail(block->line, "block '" + block->name + "' has no ENDBLK");
  }
}

size_t DxfReader::ReadInsert(const std::vector<Entity>& entities, size_t i) {
  const Entity& e = entities[i];
  const size_t last = SkipAttributes(entities, i);
  if (e.paper_space) {
    ++skipped_["paper-space"];
    return last;
  }
  if (!InsertShown(e)) return last;
  if (Tilted(e)) {
    ++skipped_[kOutOfPlan];
    return last;
  }
  const Block& block = InsertedBlock(e);
  const InsertGeometry geometry = ReadInsertGeometry(e);
  DrawInsert(e, block, geometry);
  return last;
}

size_t DxfReader::SkipAttributes(const std::vector<Entity>& entities,
                                 size_t i) {
  const Entity& e = entities[i];
  // Attributes (text) follow an INSERT with group 66 set, up to a SEQEND.
  size_t last = i;
  if (Flags(e, 66) & 1) {
    while (last + 1 < entities.size() && entities[last + 1].type == "ATTRIB") {
      ++last;
      ++skipped_["ATTRIB"];
    }
    if (last + 1 >= entities.size() || entities[last + 1].type != "SEQEND") {
      Fail(e, e.line,
           "attributes follow (group 66) but no SEQEND after them: "
           "truncated?");
    }
    ++last;
  }
  return last;
}

const Block& DxfReader::InsertedBlock(const Entity& e) const {
  const Group* name = Find(e, 2);
  if (name == nullptr) Fail(e, e.line, "missing block name (group 2)");
  const auto found = blocks_.find(Upper(name->value));
  if (found == blocks_.end()) {
    Fail(e, name->line,
         "block '" + name->value + "' is not in the BLOCKS section");
  }
  const Block& block = found->second;
  std::string chain;
  bool cycle = false;
  for (const std::string& b : place_.chain) {
    if (Upper(b) == Upper(block.name)) cycle = true;
    if (cycle) chain += b + " -> ";
  }
  if (cycle) {
    Fail(e, name->line,
         "block '" + block.name + "' inserts itself (" + chain + block.name +
             ")");
  }
  if (place_.chain.size() >= static_cast<size_t>(kMaxBlockDepth)) {
    Fail(e, name->line,
         "blocks nested more than " + std::to_string(kMaxBlockDepth) +
             " deep: a corrupt drawing?");
  }
  if (block.external) {
    Fail(e, name->line,
         "block '" + block.name +
             "' is an external reference (xref), drawn from another file: "
             "bind it in the CAD program");
  }
  return block;
}

DxfReader::InsertGeometry DxfReader::ReadInsertGeometry(const Entity& e) const {
  InsertGeometry g;
  // In the order of the file, so that the first bad group is reported.
  g.x = Optional(e, 10, "insertion x", 0.0);
  g.y = Optional(e, 20, "insertion y", 0.0);
  g.sx = Optional(e, 41, "x scale", 1.0);
  g.sy = Optional(e, 42, "y scale", 1.0);
  g.rotation_deg = Optional(e, 50, "rotation", 0.0);
  g.columns = Find(e, 70) != nullptr ? Flags(e, 70) : 1;
  g.rows = Find(e, 71) != nullptr ? Flags(e, 71) : 1;
  g.column_step = Optional(e, 44, "column spacing", 0.0);
  g.row_step = Optional(e, 45, "row spacing", 0.0);
  if (g.sx == 0.0 || g.sy == 0.0) {
    Fail(e, LineOf(e, g.sx == 0.0 ? 41 : 42),
         "scale 0 (group 41 or 42) draws the block as nothing");
  }
  if (std::abs(g.sx) > 1e9 || std::abs(g.sy) > 1e9 ||
      std::abs(g.rotation_deg) > 1e6) {
    Fail(e, e.line, "scale beyond 1e9 or rotation beyond 1e6 degrees");
  }
  if (g.columns < 1 || g.rows < 1) {
    Fail(e, LineOf(e, g.columns < 1 ? 70 : 71),
         "column and row counts (groups 70, 71) must be at least 1");
  }
  return g;
}

void DxfReader::DrawInsert(const Entity& e, const Block& block,
                           const InsertGeometry& g) {
  const double sign = OcsSign(e);
  const double a = g.rotation_deg * M_PI / 180.0;
  Eigen::Matrix2d rotate;
  rotate << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  // The INSERT's object coordinates (mirrored in x for extrusion -z) hold
  // the insertion point and the rotation; a block point p lands at
  // insertion + rotate * (cell + scale * (p - base)).
  const Eigen::Matrix2d ocs = Eigen::Vector2d(sign, 1.0).asDiagonal();
  const Eigen::Matrix2d local =
      ocs * rotate * Eigen::Vector2d(g.sx, g.sy).asDiagonal();
  const Placement outer = place_;
  Placement inner;
  inner.linear = outer.linear * local;
  inner.stretch =
      Eigen::JacobiSVD<Eigen::Matrix2d>(inner.linear).singularValues()(0);
  inner.layer = LayerOf(e);
  inner.chain = outer.chain;
  inner.chain.push_back(block.name);
  for (int c = 0; c < g.columns; ++c) {
    for (int r = 0; r < g.rows; ++r) {
      if (++expanded_ > kMaxExpandedEntities) {
        Fail(e, e.line,
             "more than " + std::to_string(kMaxExpandedEntities) +
                 " entities drawn through INSERTs (the map's wall cap): "
                 "a corrupt or runaway block nesting?");
      }
      const Eigen::Vector2d origin =
          Eigen::Vector2d(g.x, g.y) +
          rotate * Eigen::Vector2d(c * g.column_step, r * g.row_step);
      inner.offset = outer.Apply(ocs * origin) - inner.linear * block.base;
      place_ = inner;
      ReadEntities(block.entities);
    }
  }
  place_ = outer;
}

const Group* DxfReader::Find(const Entity& e, int code) const {
  const Group* found = nullptr;
  for (const Group& g : e.groups) {
    if (g.code != code) continue;
    if (found != nullptr) {
      Fail(e, g.line, "group " + std::to_string(code) + " given twice");
    }
    found = &g;
  }
  return found;
}

double DxfReader::Number(const Entity& e, const Group& g,
                         const std::string& what) const {
  double v = 0.0;
  if (!internal::ParseDouble(g.value, &v)) {
    Fail(e, g.line, what + " '" + g.value.substr(0, 40) + "' is not a number");
  }
  if (!std::isfinite(v)) Fail(e, g.line, what + " is " + g.value);
  return v;
}

double DxfReader::Required(const Entity& e, int code,
                           const std::string& what) const {
  const Group* g = Find(e, code);
  if (g == nullptr) {
    Fail(e, e.line,
         "missing " + what + " (group " + std::to_string(code) + ")");
  }
  return Number(e, *g, what);
}

double DxfReader::Optional(const Entity& e, int code, const std::string& what,
                           double default_value) const {
  const Group* g = Find(e, code);
  return g == nullptr ? default_value : Number(e, *g, what);
}

int DxfReader::Flags(const Entity& e, int code) const {
  const Group* g = Find(e, code);
  if (g == nullptr) return 0;
  const double v = Number(e, *g, "flags");
  if (v != std::floor(v) || v < 0 || v > 65535) {
    Fail(e, g->line, "flags '" + g->value + "' are not an integer 0-65535");
  }
  return static_cast<int>(v);
}

// The extrusion's direction: +1 or -1 along z for an entity in the plan, 0
// for a tilted one.
double ExtrusionSign(const Eigen::Vector3d& n) {
  const double norm = n.norm();
  // Drawn in the plan, seen from above or (mirrored) from below.
  if (norm > 0.0 && std::abs(n.x()) < 1e-6 * norm &&
      std::abs(n.y()) < 1e-6 * norm) {
    return n.z() > 0.0 ? 1.0 : -1.0;
  }
  return 0.0;
}

Eigen::Vector3d DxfReader::Extrusion(const Entity& e) const {
  return {Optional(e, 210, "extrusion x", 0.0),
          Optional(e, 220, "extrusion y", 0.0),
          Optional(e, 230, "extrusion z", 1.0)};
}

double DxfReader::OcsSign(const Entity& e) const {
  const Eigen::Vector3d n = Extrusion(e);
  const double sign = ExtrusionSign(n);
  if (sign != 0.0) return sign;
  char text[128];
  std::snprintf(text, sizeof(text),
                "drawn outside the plan (extrusion %g, %g, %g): not a wall",
                n.x(), n.y(), n.z());
  Fail(e, e.line, text);
}

bool DxfReader::Tilted(const Entity& e) const {
  return ExtrusionSign(Extrusion(e)) == 0.0;
}

Eigen::Vector2d DxfReader::Checked(const Entity& e, int line,
                                   const Eigen::Vector2d& p) const {
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > internal::kMaxCoordinateM) {
    char text[320];
    std::snprintf(text, sizeof(text),
                  "point (%g, %g) m is beyond 1e8 m: wrong units (%s)?%s",
                  p.x(), p.y(), UnitSource().c_str(), kSetUnits);
    Fail(e, line, text);
  }
  return p;
}

int DxfReader::Chords(const Entity& e, int line, double radius_m,
                      double sweep_rad) const {
  // A chord spanning angle a strays r (1 - cos(a/2)) from the arc.
  const double cos_half =
      std::max(-1.0, 1.0 - options_.chord_tolerance_m / radius_m);
  const double max_step = 2.0 * std::acos(cos_half);
  const double n = std::ceil(std::abs(sweep_rad) / max_step - 1e-9);
  if (!(n <= kMaxChordsPerCurve)) {
    Fail(e, line,
         "radius " + std::to_string(radius_m) + " m needs more than " +
             std::to_string(kMaxChordsPerCurve) +
             " chords: wrong units, or a corrupt radius or bulge?");
  }
  return std::max(1, static_cast<int>(n));
}

void DxfReader::AddWall(const Entity& e, int line, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  walls_.Add(a, b, Where(line) + ": " + e.Name(), line);
}

void DxfReader::AddChord(const Entity& e, int line, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b, const Eigen::Vector2d& ta,
                         const Eigen::Vector2d& tb) {
  const Eigen::Vector2d ta_m = place_.linear * ta;
  const Eigen::Vector2d tb_m = place_.linear * tb;
  if (!(ta_m.norm() > 0.0 && tb_m.norm() > 0.0) || !(ta_m.dot(tb_m) > 0.0)) {
    AddWall(e, line, a, b);
    return;
  }
  walls_.AddChord(a, b, {ta_m.normalized(), tb_m.normalized()},
                  Where(line) + ": " + e.Name(), line);
}

void DxfReader::AddArc(const Entity& e, int line, const Eigen::Vector2d& center,
                       const Eigen::Matrix2d& axes, double start_rad,
                       double sweep_rad) {
  // The chords of a unit circle stray at most 1 - cos(step / 2) from it;
  // mapped, at most that times the map's largest stretch.
  const double radius_m =
      Eigen::JacobiSVD<Eigen::Matrix2d>(place_.linear * axes)
          .singularValues()(0);
  const int n = std::max(std::abs(sweep_rad) >= 2.0 * M_PI ? 3 : 1,
                         Chords(e, line, radius_m, sweep_rad));
  Eigen::Vector2d previous, previous_tangent;
  for (int k = 0; k <= n; ++k) {
    const double a = start_rad + sweep_rad * k / n;
    // Checked like a drawn point: a huge radius must not slip through.
    const Eigen::Vector2d p = Point(
        e, line, center + axes * Eigen::Vector2d(std::cos(a), std::sin(a)));
    const Eigen::Vector2d tangent =
        axes * Eigen::Vector2d(-std::sin(a), std::cos(a));
    if (k > 0) AddChord(e, line, previous, p, previous_tangent, tangent);
    previous = p;
    previous_tangent = tangent;
  }
}

void DxfReader::AddEdge(const Entity& e, int line, const Eigen::Vector2d& p,
                        const Eigen::Vector2d& q, double bulge) {
  const Eigen::Vector2d p_m = Point(e, line, p);
  const Eigen::Vector2d q_m = Point(e, line, q);
  const double chord = (q - p).norm();
  if (std::abs(bulge) < 1e-12 || chord == 0.0) {
    AddWall(e, line, p_m, q_m);
    return;
  }
  // The arc's centre lies on the chord's perpendicular bisector, left of
  // p -> q for a counter-clockwise bulge below a half turn.
  const double sweep = 4.0 * std::atan(bulge);
  const Eigen::Vector2d left =
      Eigen::Vector2d(-(q - p).y(), (q - p).x()) / chord;
  const Eigen::Vector2d center =
      0.5 * (p + q) + left * (chord * (1.0 - bulge * bulge) / (4.0 * bulge));
  const double radius = (p - center).norm();
  const double start = std::atan2(p.y() - center.y(), p.x() - center.x());
  if (!center.allFinite() ||
      !(radius * place_.stretch <= 2.0 * internal::kMaxCoordinateM)) {
    Fail(e, line,
         "bulge " + std::to_string(bulge) + " makes an arc beyond 1e6 m");
  }
  const int n = Chords(e, line, radius * place_.stretch, sweep);
  const auto tangent_at = [](double a) {
    return Eigen::Vector2d(-std::sin(a), std::cos(a));
  };
  Eigen::Vector2d previous = p_m;
  for (int k = 1; k <= n; ++k) {
    const double a = start + sweep * k / n;
    // The last point is q itself, not its recomputation.
    const Eigen::Vector2d point =
        k == n ? q_m
               : Point(e, line,
                       center +
                           radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    AddChord(e, line, previous, point, tangent_at(start + sweep * (k - 1) / n),
             tangent_at(a));
    previous = point;
  }
}

void DxfReader::AddPolyline(const Entity& e,
                            const std::vector<Vertex>& vertices, bool closed) {
  if (vertices.size() < 2) {
    walls_.Warn(Where(e.line) + ": " + e.Name(),
                "polyline with fewer than 2 vertices skipped");
    return;
  }
  const size_t edges = closed ? vertices.size() : vertices.size() - 1;
  for (size_t i = 0; i < edges; ++i) {
    const Vertex& v = vertices[i];
    const Vertex& w = vertices[(i + 1) % vertices.size()];
    AddEdge(e, v.line, v.point, w.point, v.bulge);
  }
}

// Values are read in the file's order, one statement each, so that the
// first bad group is the one reported.
void DxfReader::ReadLine(const Entity& e) {
  const double x1 = Required(e, 10, "x1");
  const double y1 = Required(e, 20, "y1");
  const double x2 = Required(e, 11, "x2");
  const double y2 = Required(e, 21, "y2");
  const Eigen::Vector2d a = Point(e, LineOf(e, 10), {x1, y1});
  const Eigen::Vector2d b = Point(e, LineOf(e, 11), {x2, y2});
  AddWall(e, e.line, a, b);
}

// The corners of a 3DFACE, SOLID or TRACE (groups 10-13 and 20-23), as
// their errors name them.
constexpr const char* kCornerNames[4][2] = {{"corner 1 x", "corner 1 y"},
                                            {"corner 2 x", "corner 2 y"},
                                            {"corner 3 x", "corner 3 y"},
                                            {"corner 4 x", "corner 4 y"}};

void DxfReader::Read3dFace(const Entity& e) {
  // World coordinates (a 3DFACE has no object coordinate system); the
  // fourth corner is the third again for a triangle.
  Eigen::Vector2d corner[4];
  int lines[4];
  for (int k = 0; k < 4; ++k) {
    const double x = Required(e, 10 + k, kCornerNames[k][0]);
    const double y = Required(e, 20 + k, kCornerNames[k][1]);
    lines[k] = LineOf(e, 10 + k);
    corner[k] = Point(e, lines[k], {x, y});
  }
  AddOutline(e, corner, lines, Flags(e, 70));
}

// An MLINE (AutoCAD's multiline, how many plans draw walls: two or more
// parallel lines) as its elements' lines, with the style's scale and
// justification already applied in its geometry. Per vertex (11/21): the
// segment's direction (12/22), the miter's (13/23), and per element of the
// style (group 73 of them) its parameters: 74 says how many 41 follow, the
// first the element's offset along the miter, the rest where its dashes
// start and end along the segment, from the element's start (a cut that
// MLEDIT made for a door: the wall has a gap there; an odd count leaves
// the last dash open to the segment's end); 75 and 42 are area fill. The
// end caps and the miter lines, which the MLINESTYLE object defines, are
// not read: a wall's ends are its lines' ends.
void DxfReader::ReadMline(const Entity& e) {
  // AutoCAD's MLINESTYLE holds at most 16 elements.
  constexpr int kMaxElements = 16;
  const int elements = Flags(e, 73);
  if (elements < 1 || elements > kMaxElements) {
    Fail(e, LineOf(e, 73),
         "element count (group 73) must be 1 to " +
             std::to_string(kMaxElements));
  }
  const std::vector<MlineVertex> vertices = ReadMlineVertices(e, elements);
  CheckMlineVertices(e, elements, vertices);
  const size_t n = vertices.size();
  const bool closed = (Flags(e, 71) & 2) != 0;
  const size_t segments = n < 2 ? 0 : (closed ? n : n - 1);
  for (size_t i = 0; i < segments; ++i) {
    for (int j = 0; j < elements; ++j) {
      AddMlineElement(e, vertices[i], vertices[(i + 1) % n], j);
    }
  }
  if (segments == 0) Fail(e, e.line, "fewer than 2 vertices");
}

std::vector<DxfReader::MlineVertex> DxfReader::ReadMlineVertices(
    const Entity& e, int elements) const {
  std::vector<MlineVertex> vertices;
  size_t pending = 0;  // 41s still owed to the last 74
  // With subclass markers, the AcDbMline groups only.
  const bool marked = std::any_of(e.groups.begin(), e.groups.end(),
                                  [](const Group& g) { return g.code == 100; });
  bool in_mline = !marked;
  for (const Group& g : e.groups) {
    if (g.code == 100) in_mline = Upper(g.value) == "ACDBMLINE";
    if (!in_mline) continue;
    if (g.code == 11) {
      if (pending > 0) Fail(e, g.line, "vertex before its element parameters");
      vertices.emplace_back();
      vertices.back().line = g.line;
      vertices.back().p.x() = Number(e, g, "vertex x");
      continue;
    }
    const bool per_vertex = g.code == 21 || g.code == 13 || g.code == 23 ||
                            g.code == 74 || g.code == 41;
    if (!per_vertex) continue;
    if (vertices.empty()) {
      Fail(e, g.line,
           "group " + std::to_string(g.code) + " before the first vertex");
    }
    MlineVertex& v = vertices.back();
    if (g.code == 21) v.p.y() = Number(e, g, "vertex y");
    if (g.code == 13) v.miter.x() = Number(e, g, "miter x");
    if (g.code == 23) v.miter.y() = Number(e, g, "miter y");
    if (g.code == 74) {
      const double n = Number(e, g, "parameter count");
      if (pending > 0 || n != std::floor(n) || n < 0 || n > 1e4 ||
          static_cast<int>(v.params.size()) == elements) {
        Fail(e, g.line,
             "parameter count (group 74) out of place: each vertex lists " +
                 std::to_string(elements) +
                 " elements (group 73), each its count of parameters (41)");
      }
      v.params.emplace_back();
      pending = static_cast<size_t>(n);
    }
    if (g.code == 41) {
      if (pending == 0) {
        Fail(e, g.line, "element parameter (41) beyond its count (74)");
      }
      v.params.back().push_back(Number(e, g, "element parameter"));
      --pending;
    }
  }
  if (pending > 0) Fail(e, e.line, "element parameters (41) missing");
  return vertices;
}

void DxfReader::CheckMlineVertices(
    const Entity& e, int elements,
    const std::vector<MlineVertex>& vertices) const {
  if (Find(e, 72) != nullptr &&
      Flags(e, 72) != static_cast<int>(vertices.size())) {
    Fail(e, LineOf(e, 72),
         "says " + Find(e, 72)->value + " vertices (group 72), has " +
             std::to_string(vertices.size()));
  }
  for (const MlineVertex& v : vertices) {
    if (static_cast<int>(v.params.size()) != elements) {
      Fail(e, v.line,
           "vertex with " + std::to_string(v.params.size()) +
               " element parameter lists, not the style's " +
               std::to_string(elements) + " (group 73)");
    }
  }
}

void DxfReader::AddMlineElement(const Entity& e, const MlineVertex& from,
                                const MlineVertex& to, int j) {
  auto at = [&](const MlineVertex& v) {
    const std::vector<double>& p = v.params[j];
    return Eigen::Vector2d(v.p + v.miter * (p.empty() ? 0.0 : p[0]));
  };
  const Eigen::Vector2d a = at(from), b = at(to);
  const double length = (b - a).norm();
  if (!(length > 0.0)) return;
  const Eigen::Vector2d u = (b - a) / length;
  // The dashes: [t1, t2], [t3, t4], ..., the last open when odd; one
  // whole dash without any.
  std::vector<double> t(
      from.params[j].begin() + (from.params[j].empty() ? 0 : 1),
      from.params[j].end());
  if (t.empty()) t.push_back(0.0);
  if (t.size() % 2 == 1) t.push_back(length);
  for (size_t k = 0; k + 1 < t.size(); k += 2) {
    const double t0 = std::clamp(t[k], 0.0, length);
    const double t1 = std::clamp(t[k + 1], 0.0, length);
    if (!(t1 > t0)) continue;
    AddWall(e, from.line, Point(e, from.line, a + t0 * u),
            Point(e, from.line, a + t1 * u));
  }
}

// A SOLID or TRACE: a filled triangle or quadrilateral in its object
// coordinate system's plane, its corners listed 1, 2, 3, 4 but drawn
// 1, 2, 4, 3 (DXF's order); the fourth may be left out (a triangle). Its
// outline is the walls (a thick wall drawn filled).
void DxfReader::ReadSolid(const Entity& e) {
  const double sign = OcsSign(e);
  Eigen::Vector2d listed[4];
  int listed_lines[4];
  for (int k = 0; k < 4; ++k) {
    if (k == 3 && Find(e, 13) == nullptr && Find(e, 23) == nullptr) {
      listed[3] = listed[2];
      listed_lines[3] = listed_lines[2];
      continue;
    }
    const double x = Required(e, 10 + k, kCornerNames[k][0]);
    const double y = Required(e, 20 + k, kCornerNames[k][1]);
    listed_lines[k] = LineOf(e, 10 + k);
    listed[k] = Point(e, listed_lines[k], {sign * x, y});
  }
  const Eigen::Vector2d corner[4] = {listed[0], listed[1], listed[3],
                                     listed[2]};
  const int lines[4] = {listed_lines[0], listed_lines[1], listed_lines[3],
                        listed_lines[2]};
  AddOutline(e, corner, lines, 0);
}

void DxfReader::AddOutline(const Entity& e, const Eigen::Vector2d (&corner)[4],
                           const int (&lines)[4], int hidden) {
  // Equal up to rounding (the corners' coordinates as written).
  auto same = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return (p - q).norm() <= 1e-9 * std::max(1.0, p.norm());
  };
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> drawn;
  for (int k = 0; k < 4; ++k) {
    if (hidden & (1 << k)) continue;
    const Eigen::Vector2d a = corner[k], b = corner[(k + 1) % 4];
    if (same(a, b)) continue;  // seen end on, or a triangle's closing corner
    const bool again = std::any_of(drawn.begin(), drawn.end(), [&](auto& d) {
      return (same(d.first, a) && same(d.second, b)) ||
             (same(d.first, b) && same(d.second, a));
    });
    if (again) continue;
    drawn.push_back({a, b});
    AddWall(e, lines[k], a, b);
  }
}

void DxfReader::ReadCircle(const Entity& e) {
  const double cx = Required(e, 10, "center x");
  const double cy = Required(e, 20, "center y");
  const double radius = Required(e, 40, "radius");
  if (!(radius > 0.0)) Fail(e, LineOf(e, 40), "radius must be positive");
  const double sign = OcsSign(e);
  const Eigen::Vector2d center(sign * cx, cy);
  AddArc(e, e.line, center, radius * Eigen::Matrix2d::Identity(), 0.0,
         2.0 * M_PI);
}

void DxfReader::ReadArc(const Entity& e) {
  const double cx = Required(e, 10, "center x");
  const double cy = Required(e, 20, "center y");
  const double radius = Required(e, 40, "radius");
  if (!(radius > 0.0)) Fail(e, LineOf(e, 40), "radius must be positive");
  const double start_deg = Required(e, 50, "start angle");
  const double end_deg = Required(e, 51, "end angle");
  if (std::abs(start_deg) > 1e6 || std::abs(end_deg) > 1e6) {
    Fail(e, LineOf(e, std::abs(start_deg) > 1e6 ? 50 : 51),
         "angle beyond 1e6 degrees");
  }
  const double sign = OcsSign(e);
  const Eigen::Vector2d center(sign * cx, cy);
  // Counter-clockwise from start to end in the object's coordinates; equal
  // angles are a full turn.
  double sweep_deg = std::fmod(end_deg - start_deg, 360.0);
  if (sweep_deg <= 0.0) sweep_deg += 360.0;
  double start = start_deg * M_PI / 180.0;
  double sweep = sweep_deg * M_PI / 180.0;
  if (sign < 0.0) {
    // Mirrored x: the angle a becomes pi - a and the turn clockwise.
    start = M_PI - start;
    sweep = -sweep;
  }
  AddArc(e, e.line, center, radius * Eigen::Matrix2d::Identity(), start, sweep);
}

void DxfReader::ReadEllipse(const Entity& e) {
  const double cx = Required(e, 10, "center x");
  const double cy = Required(e, 20, "center y");
  const double mx = Required(e, 11, "major axis x");
  const double my = Required(e, 21, "major axis y");
  const double ratio = Required(e, 40, "axis ratio");
  const double start = Optional(e, 41, "start parameter", 0.0);
  const double end = Optional(e, 42, "end parameter", 2.0 * M_PI);
  if (!(ratio > 0.0 && ratio <= 1.0)) {
    Fail(e, LineOf(e, 40), "axis ratio (group 40) must be in (0, 1]");
  }
  if (mx == 0.0 && my == 0.0) Fail(e, LineOf(e, 11), "major axis of length 0");
  if (std::abs(start) > 1e6 || std::abs(end) > 1e6) {
    Fail(e, LineOf(e, std::abs(start) > 1e6 ? 41 : 42),
         "parameter beyond 1e6 radians");
  }
  const double sign = OcsSign(e);
  // The centre and the major axis are world coordinates; the minor axis is
  // the extrusion crossed with the major: to its left seen from +z, to its
  // right from -z.
  Eigen::Matrix2d axes;
  axes << mx, -sign * ratio * my, my, sign * ratio * mx;
  // Counter-clockwise in the parameter; equal parameters are a full turn.
  double sweep = std::fmod(end - start, 2.0 * M_PI);
  if (sweep <= 0.0) sweep += 2.0 * M_PI;
  AddArc(e, e.line, {cx, cy}, axes, start, sweep);
}

void DxfReader::ReadLwPolyline(const Entity& e) {
  const double sign = OcsSign(e);
  const int flags = Flags(e, 70);
  std::vector<Vertex> vertices;
  bool have_y = true;
  const Group* count_group = nullptr;
  double count = -1;
  for (const Group& g : e.groups) {
    if (g.code == 10) {
      if (!have_y) Fail(e, g.line, "vertex without a y (group 20)");
      vertices.push_back({{sign * Number(e, g, "x"), 0.0}, 0.0, g.line});
      have_y = false;
    } else if (g.code == 20) {
      if (vertices.empty() || have_y) {
        Fail(e, g.line, "y (group 20) without an x (group 10) before it");
      }
      vertices.back().point.y() = Number(e, g, "y");
      have_y = true;
    } else if (g.code == 42) {
      if (vertices.empty()) Fail(e, g.line, "bulge (group 42) before a vertex");
      vertices.back().bulge = Number(e, g, "bulge");
    } else if (g.code == 90) {
      count = Number(e, g, "vertex count");
      count_group = &g;
    }
  }
  if (!have_y) Fail(e, vertices.back().line, "vertex without a y (group 20)");
  if (count >= 0 && count != static_cast<double>(vertices.size())) {
    // The count as written: one beyond long long (1e300) has no integer.
    Fail(e, count_group->line,
         "says " + count_group->value.substr(0, 40) +
             " vertices (group 90), has " + std::to_string(vertices.size()));
  }
  // Mirroring x reverses the turn of every bulge.
  for (Vertex& v : vertices) v.bulge *= sign;
  AddPolyline(e, vertices, (flags & 1) != 0);
}

// A HELIX is a SPLINE (its AcDbSpline groups: the curve, as AutoCAD draws
// it) followed by the AcDbHelix groups that made it (axis, radius, turns),
// whose 10, 40 and 41 are not the spline's. Projected to the plan it is the
// spline of its projected control points (a projection is affine): a
// vertical helix's plan is its circle, a spiral stair's outline.
void DxfReader::ReadHelix(const Entity& e) {
  Entity spline = e;
  const auto helix = std::find_if(
      spline.groups.begin(), spline.groups.end(), [](const Group& g) {
        return g.code == 100 && Upper(g.value) == "ACDBHELIX";
      });
  spline.groups.erase(helix, spline.groups.end());
  ReadSpline(spline);
}

void DxfReader::ReadSpline(const Entity& e) {
  OcsSign(e);  // its control points are world coordinates, but in the plan
  const int degree = Flags(e, 71);
  std::vector<double> knots;
  std::vector<double> weights;
  std::vector<Eigen::Vector3d> cw;  // x, y, line
  ReadSplineGroups(e, &knots, &weights, &cw);
  const size_t n = cw.size();
  CheckSpline(e, degree, knots, weights, n);
  std::vector<int> lines(n);
  for (size_t i = 0; i < n; ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w > 0.0)) Fail(e, e.line, "weights (group 41) must be positive");
    lines[i] = static_cast<int>(cw[i].z());
    // Checked like any drawn point: the curve lies in their hull.
    Point(e, lines[i], cw[i].head<2>());
    cw[i] = Eigen::Vector3d(w * cw[i].x(), w * cw[i].y(), w);
  }
  SplineChords chords;
  for (int span = degree; span < static_cast<int>(n); ++span) {
    AddSplineSpan(e, knots, cw, degree, span, &chords);
  }
}

void DxfReader::ReadSplineGroups(const Entity& e, std::vector<double>* knots,
                                 std::vector<double>* weights,
                                 std::vector<Eigen::Vector3d>* cw) const {
  bool have_y = true;
  size_t fit_points = 0;
  for (const Group& g : e.groups) {
    if (g.code == 40) knots->push_back(Number(e, g, "knot"));
    if (g.code == 41) weights->push_back(Number(e, g, "weight"));
    if (g.code == 11) ++fit_points;
    if (g.code == 10) {
      if (!have_y) Fail(e, g.line, "control point without a y (group 20)");
      cw->push_back({Number(e, g, "x"), 0.0, static_cast<double>(g.line)});
      have_y = false;
    } else if (g.code == 20) {
      if (cw->empty() || have_y) {
        Fail(e, g.line, "y (group 20) without an x (group 10) before it");
      }
      cw->back().y() = Number(e, g, "y");
      have_y = true;
    }
  }
  if (!have_y) Fail(e, e.line, "control point without a y (group 20)");
  if (cw->empty()) {
    Fail(e, e.line,
         fit_points > 0 ? "fit points without control points: save the "
                          "drawing with the spline's control points (or "
                          "explode it into lines)"
                        : "no control points (group 10)");
  }
}

void DxfReader::CheckSpline(const Entity& e, int degree,
                            const std::vector<double>& knots,
                            const std::vector<double>& weights,
                            size_t n) const {
  if (degree < 1 || degree > kMaxSplineDegree) {
    Fail(e, LineOf(e, 71),
         "degree (group 71) must be 1 to " + std::to_string(kMaxSplineDegree));
  }
  if (n < static_cast<size_t>(degree) + 1 || knots.size() != n + degree + 1) {
    Fail(e, e.line,
         std::to_string(n) + " control points of degree " +
             std::to_string(degree) + " need " +
             std::to_string(n + degree + 1) +
             " knots (group 40), and at least " + std::to_string(degree + 1) +
             " points; it has " + std::to_string(knots.size()) + " knots");
  }
  // The counts written, when written, must be the counts listed.
  for (const auto& [code, listed] :
       {std::pair<int, size_t>{72, knots.size()}, {73, n}}) {
    if (Find(e, code) != nullptr &&
        Flags(e, code) != static_cast<int>(listed)) {
      Fail(e, LineOf(e, code),
           "says " + Find(e, code)->value + " (group " + std::to_string(code) +
               "), has " + std::to_string(listed));
    }
  }
  if (!weights.empty() && weights.size() != n) {
    Fail(e, LineOf(e, 10),
         std::to_string(weights.size()) + " weights (group 41) for " +
             std::to_string(n) + " control points");
  }
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    if (knots[i + 1] < knots[i]) {
      Fail(e, e.line, "knots (group 40) must not decrease");
    }
  }
  if (!(knots[degree] < knots[n])) {
    Fail(e, e.line, "knots (group 40) leave the curve no length");
  }
}

// Each knot span is halved until the middle of each piece lies within
// the tolerance of its chord, measured in the map (so under any INSERT),
// starting from 4 pieces a span: a cubic's S-bend can put a midpoint on
// the chord.
void DxfReader::AddSplineSpan(const Entity& e, const std::vector<double>& knots,
                              const std::vector<Eigen::Vector3d>& cw,
                              int degree, int span, SplineChords* chords) {
  const double a = knots[span];
  const double b = knots[span + 1];
  if (!(a < b)) return;
  auto at = [&](double t) {
    return Point(e, e.line, SplinePoint(knots, cw, degree, span, t));
  };
  // The curve's direction at t, drawing units (AddChord): a difference
  // over a millionth of the span, one-sided at its ends, where a knot of
  // full multiplicity may turn a corner.
  auto direction = [&](double t) {
    const double h = 1e-6 * (b - a);
    return Eigen::Vector2d(
        SplinePoint(knots, cw, degree, span, std::min(b, t + h)) -
        SplinePoint(knots, cw, degree, span, std::max(a, t - h)));
  };
  struct Piece {
    double t0, t1;
    Eigen::Vector2d p0, p1;
    int depth;
  };
  std::vector<Piece> stack;
  for (int q = 3; q >= 0; --q) {
    const double t0 = a + (b - a) * q / 4.0;
    const double t1 = q == 3 ? b : a + (b - a) * (q + 1) / 4.0;
    stack.push_back({t0, t1, at(t0), at(t1), 0});
  }
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const double tm = 0.5 * (piece.t0 + piece.t1);
    const Eigen::Vector2d pm = at(tm);
    const Eigen::Vector2d chord = piece.p1 - piece.p0;
    const double length = chord.norm();
    const double stray = length > 0.0
                             ? std::abs(chord.x() * (pm - piece.p0).y() -
                                        chord.y() * (pm - piece.p0).x()) /
                                   length
                             : (pm - piece.p0).norm();
    if (stray > options_.chord_tolerance_m && piece.depth < 30) {
      stack.push_back({tm, piece.t1, pm, piece.p1, piece.depth + 1});
      stack.push_back({piece.t0, tm, piece.p0, pm, piece.depth + 1});
      continue;
    }
    if (++chords->count > kMaxChordsPerCurve) {
      Fail(e, e.line,
           "needs more than " + std::to_string(kMaxChordsPerCurve) +
               " chords: wrong units, or a corrupt spline?");
    }
    if (chords->first) chords->previous = piece.p0;
    chords->first = false;
    AddChord(e, e.line, chords->previous, piece.p1, direction(piece.t0),
             direction(piece.t1));
    chords->previous = piece.p1;
  }
}

size_t DxfReader::ReadPolyline(const std::vector<Entity>& entities, size_t i) {
  const Entity& e = entities[i];
  const int flags = Flags(e, 70);
  const bool selected = Selected(e) && !e.paper_space && Shown(e);
  if (selected && (flags & (16 | 64))) {
    Fail(e, e.line, "polygon and polyface meshes (flags 16, 64) are not walls");
  }
  // A 3D polyline's (flag 8) vertices are world coordinates; a 2D one's are
  // in its object coordinate system.
  const bool tilted = selected && !(flags & 8) && Tilted(e);
  if (tilted) ++skipped_[kOutOfPlan];
  const double sign = (flags & 8) || !selected || tilted ? 1.0 : OcsSign(e);
  std::vector<Vertex> vertices;
  size_t j = i + 1;
  for (; j < entities.size() && entities[j].type == "VERTEX"; ++j) {
    if (!selected || tilted) continue;
    const Entity& v = entities[j];
    // A spline-fit polyline lists its control points too (flag 16); the
    // fitted vertices are the curve.
    if (Flags(v, 70) & 16) continue;
    const double x = sign * Required(v, 10, "x");
    const double y = Required(v, 20, "y");
    const double bulge = sign * Optional(v, 42, "bulge", 0.0);
    vertices.push_back({{x, y}, bulge, LineOf(v, 10)});
  }
  if (j >= entities.size() || entities[j].type != "SEQEND") {
    Fail(e, e.line, "POLYLINE without SEQEND after its vertices: truncated?");
  }
  if (selected && !tilted) AddPolyline(e, vertices, (flags & 1) != 0);
  return j;
}

void DxfReader::ReadEntities(const std::vector<Entity>& entities) {
  // Not walls: text, dimensions, fills, markers, views.
  static const std::set<std::string> kAnnotation = {
      "TEXT",          "MTEXT",     "ATTRIB",     "ATTDEF",      "DIMENSION",
      "ARC_DIMENSION", "LEADER",    "MLEADER",    "MULTILEADER", "TOLERANCE",
      "HATCH",         "POINT",     "VIEWPORT",   "IMAGE",       "WIPEOUT",
      "OLEFRAME",      "OLE2FRAME", "ACAD_TABLE", "SHAPE"};
  for (size_t i = 0; i < entities.size(); ++i) {
    const Entity& e = entities[i];
    if (!place_.chain.empty() && ++expanded_ > kMaxExpandedEntities) {
      Fail(e, e.line,
           "more than " + std::to_string(kMaxExpandedEntities) +
               " entities drawn through INSERTs (the map's wall cap): a "
               "corrupt or runaway block nesting?");
    }
    if (e.type == "INSERT" || e.type == "MINSERT") {
      i = ReadInsert(entities, i);
      continue;
    }
    if (!e.paper_space) ++layer_entities_[LayerOf(e)];
    if (e.type == "POLYLINE") {
      i = ReadPolyline(entities, i);
      continue;
    }
    if (e.type == "VERTEX" || e.type == "SEQEND") {
      Fail(e, e.line, "without a POLYLINE before it");
    }
    if (!Selected(e)) continue;
    if (e.paper_space) {
      ++skipped_["paper-space"];
      continue;
    }
    if (!Shown(e)) continue;
    // A LINE's points are world coordinates whatever its extrusion; these
    // are drawn in their object coordinate system's plane.
    static const std::set<std::string> kInOwnPlane = {
        "LWPOLYLINE", "ARC", "CIRCLE", "ELLIPSE", "SPLINE", "SOLID", "TRACE"};
    if (kInOwnPlane.count(e.type) && Tilted(e)) {
      ++skipped_[kOutOfPlan];
      continue;
    }
    if (e.type == "LINE") {
      ReadLine(e);
    } else if (e.type == "3DFACE") {
      Read3dFace(e);
    } else if (e.type == "SOLID" || e.type == "TRACE") {
      ReadSolid(e);
    } else if (e.type == "LWPOLYLINE") {
      ReadLwPolyline(e);
    } else if (e.type == "ARC") {
      ReadArc(e);
    } else if (e.type == "CIRCLE") {
      ReadCircle(e);
    } else if (e.type == "ELLIPSE") {
      ReadEllipse(e);
    } else if (e.type == "SPLINE") {
      ReadSpline(e);
    } else if (e.type == "HELIX") {
      ReadHelix(e);
    } else if (e.type == "MLINE") {
      ReadMline(e);
    } else if (kAnnotation.count(e.type)) {
      ++skipped_[e.type];
    } else {
      Fail(e, e.line,
           "on layer '" + LayerOf(e) + "' cannot be read as walls (" +
               kWallEntities +
               " can): "
               "explode it into lines in the CAD program, or leave its layer "
               "out of the layers read");
    }
  }
}

}  // namespace

bool DxfOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(chord_tolerance_m >= 1e-4 && chord_tolerance_m <= 1.0)) {
    return fail("chord_tolerance_m must be in [1e-4, 1]");
  }
  if (!(unit_m >= 0.0 && std::isfinite(unit_m))) {
    return fail("unit_m must be >= 0 (0: from $INSUNITS)");
  }
  for (const std::string& layer : layers) {
    if (layer.empty()) return fail("empty layer name");
  }
  return true;
}

bool ParseUnitName(const std::string& name, double* metres) {
  for (const NamedUnit& u : kNamedUnits) {
    if (name == u.name) {
      *metres = u.metres;
      return true;
    }
  }
  return false;
}

bool ParseLayerNames(const std::string& text,
                     std::vector<std::string>* layers) {
  layers->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string name = text.substr(
        start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name.empty()) return false;
    layers->push_back(name);
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

Map ParseDxfMap(std::istream& in, const std::string& file_name,
                const DxfOptions& options, std::vector<std::string>* warnings) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  return DxfReader(file_name, options, warnings).Read(in);
}

}  // namespace lrfcal
