#include "core/map_ros.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <utility>

#include "core/error.h"
#include "core/file_io.h"
#include "core/internal/limits.h"
#include "core/internal/wall_builder.h"
#include "core/internal/yaml_reader.h"

namespace lrfcal {
namespace {

// 10^8 cells (a 10 km square at 1 m, 500 m at 5 cm) is beyond any building
// map; a header claiming more is corrupt, and must not allocate it.
constexpr double kMaxCells = 1e8;

// An 8-bit grey image, top row first.
struct Pgm {
  int width = 0;
  int height = 0;
  int max_value = 0;
  std::vector<uint8_t> pixels;
};

// Reads the text tokens of a PGM header and of a P2 body from the stream,
// keeping the line for error messages; never more than a token (or a
// comment of at most kMaxLineBytes) at a time.
class PgmTokens {
 public:
  PgmTokens(std::istream& in, const std::string& file) : in_(in), file_(file) {}

  // The next whitespace-separated token, skipping '#' comments; empty at
  // the end of the data. A token longer than any number stops at 64 bytes
  // (and is then no number).
  std::string Next() {
    using Traits = std::char_traits<char>;
    std::streambuf* buffer = in_.rdbuf();
    for (;;) {
      const Traits::int_type c = buffer->sgetc();
      if (Traits::eq_int_type(c, Traits::eof())) return "";
      if (c == '#') {
        size_t length = 0;
        for (Traits::int_type d = buffer->sbumpc();
             !Traits::eq_int_type(d, Traits::eof()) && d != '\n';
             d = buffer->sbumpc()) {
          if (++length > internal::kMaxLineBytes) {
            Fail("a comment longer than " +
                 std::to_string(internal::kMaxLineBytes >> 20) +
                 " MiB: not a PGM image?");
          }
        }
        ++line_;
      } else if (std::isspace(c)) {
        if (c == '\n') ++line_;
        buffer->sbumpc();
      } else {
        break;
      }
    }
    std::string token;
    for (Traits::int_type c = buffer->sgetc();
         !Traits::eq_int_type(c, Traits::eof()) && !std::isspace(c) &&
         c != '#' && token.size() < 64;
         c = buffer->sgetc()) {
      token.push_back(static_cast<char>(buffer->sbumpc()));
    }
    return token;
  }

  // The next token as an integer in [min, max]; 'what' names it.
  int Integer(const std::string& what, int min, int max) {
    const std::string token = Next();
    if (token.empty()) Fail("ends before the " + what + ": truncated?");
    if (token.find_first_not_of("0123456789") != std::string::npos) {
      Fail(what + " '" + token.substr(0, 20) + "' is not a whole number");
    }
    // Past 9 digits it is beyond every limit (and an int's).
    if (token.size() > 9 || std::stoi(token) < min || std::stoi(token) > max) {
      Fail(what + " " + token + " is outside [" + std::to_string(min) + ", " +
           std::to_string(max) + "]");
    }
    return std::stoi(token);
  }

  [[noreturn]] void Fail(const std::string& problem) const {
    throw InputError(file_, line_, problem);
  }

 private:
  std::istream& in_;
  const std::string& file_;
  int line_ = 1;
};

Pgm ReadPgm(const std::string& path) {
  std::ifstream in;
  OpenForReading(path, "map image", &in);
  char magic[2] = {0, 0};
  in.read(magic, 2);
  if (!in || magic[0] != 'P' || (magic[1] != '5' && magic[1] != '2')) {
    throw InputError(path, 1,
                     "not a PGM image (P5 or P2): convert the map image to "
                     "8-bit PGM");
  }
  PgmTokens tokens(in, path);
  Pgm pgm;
  pgm.width = tokens.Integer("width", 1, 100000);
  pgm.height = tokens.Integer("height", 1, 100000);
  if (static_cast<double>(pgm.width) * pgm.height > kMaxCells) {
    tokens.Fail(std::to_string(pgm.width) + " x " + std::to_string(pgm.height) +
                " cells is more than 1e8");
  }
  const std::string max_token = tokens.Next();
  double max_value = 0.0;
  if (max_token.empty() ||
      max_token.find_first_not_of("0123456789") != std::string::npos) {
    tokens.Fail("maximum grey value '" + max_token.substr(0, 20) +
                "' is not a whole number");
  }
  // Past 9 digits it is beyond 16 bits too.
  max_value = max_token.size() > 9 ? 1e9 : std::stod(max_token);
  if (max_value > 255 && max_value <= 65535) {
    tokens.Fail("maximum grey value " + max_token +
                " needs 16 bits; only 8-bit PGM is read");
  }
  if (max_value < 1 || max_value > 255) {
    tokens.Fail("maximum grey value " + max_token + " is outside [1, 255]");
  }
  pgm.max_value = static_cast<int>(max_value);
  const size_t cells = static_cast<size_t>(pgm.width) * pgm.height;
  if (magic[1] == '5') {
    // One whitespace byte, as the format has it (so a header ending in CRLF
    // leaves its LF as the first pixel, found below by the byte left
    // over), then a byte per pixel, read as the data holds them: the header
    // alone (19 bytes claiming 1e8 cells) must not make the reader allocate
    // what the data cannot fill.
    const int separator = in.get();
    if (separator == std::char_traits<char>::eof() ||
        !std::isspace(separator)) {
      tokens.Fail("the maximum grey value " + max_token +
                  " must be followed by one whitespace byte (a newline)");
    }
    constexpr size_t kChunk = 1 << 20;
    while (pgm.pixels.size() < cells && in) {
      const size_t have = pgm.pixels.size();
      const size_t want = std::min(kChunk, cells - have);
      pgm.pixels.resize(have + want);
      in.read(reinterpret_cast<char*>(pgm.pixels.data() + have),
              static_cast<std::streamsize>(want));
      pgm.pixels.resize(have + static_cast<size_t>(in.gcount()));
    }
    if (pgm.pixels.size() < cells) {
      throw InputError(path, 0,
                       "image data has " + std::to_string(pgm.pixels.size()) +
                           " bytes, " + std::to_string(pgm.width) + " x " +
                           std::to_string(pgm.height) + " needs " +
                           std::to_string(cells) + ": truncated?");
    }
    // More bytes than pixels is a size that does not match the data: the
    // image would be read shifted, or another image's first pixels as this
    // one's. Counted, not held.
    in.ignore(std::numeric_limits<std::streamsize>::max());
    const std::streamsize extra = in.gcount();
    if (extra > 0) {
      const bool crlf =
          separator == '\r' && pgm.pixels[0] == '\n' && extra == 1;
      throw InputError(
          path, 0,
          std::to_string(extra) + (extra == 1 ? " byte" : " bytes") +
              " after the " + std::to_string(pgm.width) + " x " +
              std::to_string(pgm.height) + " pixels: " +
              (crlf ? "the header ends in CRLF, and a PGM has one "
                      "whitespace byte after the maximum grey value, so its "
                      "LF would be the first pixel: save the image with LF "
                      "line ends"
                    : "wrong width or height, or more than one image?"));
    }
    for (size_t i = 0; i < cells; ++i) {
      if (pgm.pixels[i] > pgm.max_value) {
        throw InputError(path, 0,
                         "pixel " + std::to_string(i) + " is " +
                             std::to_string(pgm.pixels[i]) +
                             ", above the maximum " +
                             std::to_string(pgm.max_value));
      }
    }
  } else {
    for (size_t i = 0; i < cells; ++i) {
      pgm.pixels.push_back(static_cast<uint8_t>(
          tokens.Integer("pixel " + std::to_string(i), 0, pgm.max_value)));
    }
    if (!tokens.Next().empty()) {
      tokens.Fail("more pixels than " + std::to_string(pgm.width) + " x " +
                  std::to_string(pgm.height));
    }
  }
  return pgm;
}

std::string Folder(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// Straight walls at any angle from the staircases of cells they rasterise
// to, found before the axis-aligned and diagonal runs.
//
// A straight wall rasterised to cells is, seen along its nearer axis (u:
// columns for a wall within 45 degrees of the rows, rows otherwise), a
// chain of runs along u in successive lines v, v +- 1, ..., each run
// starting just after the previous one ends (u0 = previous u1 + 1, the
// cells the wall's centre line rounds to) or at its last cell (u0 =
// previous u1, every cell the wall passes through): a staircase. The
// chains are found among the cells of one face (occupied cells whose
// neighbour at v + 1, or at v - 1, is free), so that a thick wall's two
// faces are staircases of their own and its rows across it are not, and
// cut greedily into pieces whose run ends fit in a strip 2 kToleranceCells
// wide (the convex hull's width); a piece of three runs or more is one
// wall, the total least squares line through its cells.
//
// The tolerance: a cell that a straight line passes through has its centre
// within (r/2)(|cos a| + |sin a|) of it (the half-width of the square seen
// across a line at angle a), at most r/sqrt(2) at 45 degrees; a line
// rounded to one cell per column (or row) is within r/2 of its cells'
// centres. So every cell a straight wall covers, by either rasterisation,
// is within r/sqrt(2) of it, and cells whose centres all lie within
// r/sqrt(2) of some line could be a straight wall's. Three runs at least:
// two runs in neighbouring lines (a wall that steps by one cell, or an L corner
// missing its corner cell) fit a line within r/sqrt(2) whatever they are,
// and are left to the axis-aligned runs; with three, the middle run pins
// the line (two long runs joined by a step fit no line within r/sqrt(2)).
constexpr double kToleranceCells = 0.70710678118654752;  // 1 / sqrt(2)

// Cells (u0..u1, v) in a staircase's coordinates: u along the runs.
struct LineRun {
  int v, u0, u1;
};

// Sums over cells for a total least squares line, in coordinates relative
// to a chain's first cell (exact in double up to 2^53 / 4000^3).
struct CellSums {
  double n = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0;

  void Add(const LineRun& run, int u_ref, int v_ref) {
    const double a = run.u0 - u_ref, b = run.u1 - u_ref, v = run.v - v_ref;
    const double count = b - a + 1;
    // sum of k^2 for k in [a, b]: S(b) - S(a - 1), S(k) = k(k+1)(2k+1)/6,
    // a polynomial identity, so negative a and b too.
    auto s2 = [](double k) { return k * (k + 1) * (2 * k + 1) / 6; };
    const double sum_u = count * (a + b) / 2;
    n += count;
    su += sum_u;
    sv += count * v;
    suu += s2(b) - s2(a - 1);
    suv += v * sum_u;
    svv += count * v * v;
  }
};

// The line through the cells of 'sums': a point and its unit direction.
struct FittedLine {
  Eigen::Vector2d centre, direction;
};

FittedLine Fit(const CellSums& s) {
  const Eigen::Vector2d centre(s.su / s.n, s.sv / s.n);
  const double cuu = s.suu / s.n - centre.x() * centre.x();
  const double cvv = s.svv / s.n - centre.y() * centre.y();
  const double cuv = s.suv / s.n - centre.x() * centre.y();
  const double angle = 0.5 * std::atan2(2 * cuv, cuu - cvv);
  return {centre, Eigen::Vector2d(std::cos(angle), std::sin(angle))};
}

// A staircase wall found: its cells and its ends, in grid cell units (cell
// (c, r) has its centre at (c + 0.5, r + 0.5)).
struct StairWall {
  bool transposed;  // u is the row, v the column
  int side;         // its cells have a free neighbour at v + side
  std::vector<LineRun> runs;
  size_t cells = 0;
  Eigen::Vector2d a, b;
};

// The convex hull of points appended in increasing (u, v) order (Andrew's
// monotone chain, kept as they come), and its width: the narrowest strip
// that holds the points.
class StripHull {
 public:
  void Clear() {
    lower_.clear();
    upper_.clear();
  }
  void Add(const Eigen::Vector2d& p) {
    Push(&lower_, p, 1.0);
    Push(&upper_, p, -1.0);
  }
  double Width() const {
    std::vector<Eigen::Vector2d> hull(lower_.begin(), lower_.end());
    for (size_t i = upper_.size(); i-- > 0;) {
      if (i + 1 < upper_.size() && i > 0) hull.push_back(upper_[i]);
    }
    if (hull.size() < 3) return 0.0;
    double width = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d a = hull[i], d = hull[(i + 1) % hull.size()] - a;
      const double length = d.norm();
      if (length == 0.0) continue;
      double far = 0.0;
      for (const Eigen::Vector2d& p : hull) {
        far = std::max(far, std::abs(Cross(d, p - a)) / length);
      }
      width = std::min(width, far);
    }
    return width;
  }

 private:
  static double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  }
  static void Push(std::vector<Eigen::Vector2d>* chain,
                   const Eigen::Vector2d& p, double sign) {
    while (
        chain->size() >= 2 &&
        sign * Cross((*chain)[chain->size() - 1] - (*chain)[chain->size() - 2],
                     p - (*chain)[chain->size() - 2]) <=
            0.0) {
      chain->pop_back();
    }
    chain->push_back(p);
  }
  std::vector<Eigen::Vector2d> lower_, upper_;
};

// The staircase walls of 'grid' (see above), largest first.
std::vector<StairWall> FindStairWalls(const OccupancyGrid& grid) {
  const int w = grid.width, h = grid.height;
  auto occupied = [&](int c, int r) {
    return c >= 0 && c < w && r >= 0 && r < h && grid.Occupied(c, r);
  };
  std::vector<StairWall> found;
  std::vector<LineRun> runs;
  std::vector<long> next;
  std::vector<uint8_t> has_previous;
  std::vector<size_t> chain;
  for (const bool transposed : {false, true}) {
    const int nu = transposed ? h : w, nv = transposed ? w : h;
    auto at = [&](int u, int v) {
      return transposed ? occupied(v, u) : occupied(u, v);
    };
    for (const int side : {1, -1}) {
      // The face: occupied cells with a free neighbour at v + side.
      auto on = [&](int u, int v) { return at(u, v) && !at(u, v + side); };
      runs.clear();
      std::vector<size_t> line_begin(static_cast<size_t>(nv) + 1);
      for (int v = 0; v < nv; ++v) {
        line_begin[v] = runs.size();
        for (int u = 0; u < nu; ++u) {
          if (!on(u, v)) continue;
          const int u0 = u;
          while (u + 1 < nu && on(u + 1, v)) ++u;
          runs.push_back({v, u0, u});
        }
      }
      line_begin[nv] = runs.size();
      // The run of line v starting at u0, or -1.
      auto starting_at = [&](int v, int u0) -> long {
        if (v < 0 || v >= nv) return -1;
        const auto first = runs.begin() + line_begin[v];
        const auto last = runs.begin() + line_begin[v + 1];
        const auto it = std::lower_bound(
            first, last, u0,
            [](const LineRun& run, int value) { return run.u0 < value; });
        return it != last && it->u0 == u0 ? it - runs.begin() : -1;
      };
      next.resize(runs.size());
      has_previous.resize(runs.size());
      for (const int step : {1, -1}) {
        std::fill(has_previous.begin(), has_previous.end(), 0);
        for (size_t i = 0; i < runs.size(); ++i) {
          const LineRun& run = runs[i];
          // Just after its end; or at its last cell, for a run of two or
          // more (a run of one so continued would be a line along v).
          long j = starting_at(run.v + step, run.u1 + 1);
          if (j < 0 && run.u1 > run.u0) j = starting_at(run.v + step, run.u1);
          next[i] = j;
          if (j >= 0) has_previous[j] = 1;
        }
        for (size_t first = 0; first < runs.size(); ++first) {
          if (has_previous[first] || next[first] < 0) continue;
          chain.clear();
          for (long i = first; i >= 0; i = next[i]) chain.push_back(i);
          if (chain.size() < 3) continue;
          const int u_ref = runs[chain[0]].u0, v_ref = runs[chain[0]].v;
          // Run ends relative to the chain's first cell, v along the steps
          // (so that the ends come in increasing (u, v) order).
          auto end = [&](size_t k, bool last) {
            const LineRun& run = runs[chain[k]];
            return Eigen::Vector2d((last ? run.u1 : run.u0) - u_ref,
                                   step * (run.v - v_ref));
          };
          StripHull hull;
          auto restart = [&](size_t s, size_t e, CellSums* sums) {
            hull.Clear();
            *sums = CellSums();
            for (size_t k = s; k <= e; ++k) {
              hull.Add(end(k, false));
              hull.Add(end(k, true));
              sums->Add(runs[chain[k]], u_ref, v_ref);
            }
            return hull.Width() <= 2 * kToleranceCells;
          };
          auto emit = [&](size_t s, size_t e, const CellSums& sums) {
            if (e - s + 1 < 3) return;
            // Cells exactly on a line are a 45-degree diagonal, which the
            // diagonal runs give exactly.
            if (hull.Width() < 1e-9) return;
            const FittedLine line = Fit(sums);
            StairWall wall;
            wall.transposed = transposed;
            wall.side = side;
            for (size_t k = s; k <= e; ++k) wall.runs.push_back(runs[chain[k]]);
            wall.cells = static_cast<size_t>(sums.n);
            auto project = [&](int u, int v) {
              const Eigen::Vector2d p(u - u_ref, v - v_ref);
              const Eigen::Vector2d q =
                  line.centre +
                  line.direction.dot(p - line.centre) * line.direction +
                  Eigen::Vector2d(u_ref + 0.5, v_ref + 0.5);
              return transposed ? Eigen::Vector2d(q.y(), q.x()) : q;
            };
            wall.a = project(runs[chain[s]].u0, runs[chain[s]].v);
            wall.b = project(runs[chain[e]].u1, runs[chain[e]].v);
            found.push_back(std::move(wall));
          };
          // Greedy pieces: grow while the cells fit in the strip; a new
          // piece starts at the last run of the one before (walls meeting
          // at a corner share its cells) when the two fit, else after it.
          size_t s = 0;
          CellSums sums;
          restart(0, 0, &sums);
          for (size_t j = 1;; ++j) {
            if (j < chain.size()) {
              const StripHull before = hull;
              hull.Add(end(j, false));
              hull.Add(end(j, true));
              if (hull.Width() <= 2 * kToleranceCells) {
                sums.Add(runs[chain[j]], u_ref, v_ref);
                continue;
              }
              hull = before;
            }
            emit(s, j - 1, sums);
            if (j == chain.size()) break;
            s = j - 1;
            if (!restart(s, j, &sums)) restart(s = j, j, &sums);
          }
        }
      }
    }
  }
  std::stable_sort(
      found.begin(), found.end(),
      [](const StairWall& x, const StairWall& y) { return x.cells > y.cells; });
  return found;
}

}  // namespace

Map WallsFromGrid(const OccupancyGrid& grid, const std::string& file_name,
                  std::vector<std::string>* warnings) {
  CHECK_GT(grid.width, 0);
  CHECK_GT(grid.height, 0);
  CHECK_GT(grid.resolution_m, 0.0);
  CHECK_EQ(grid.occupied.size(), static_cast<size_t>(grid.width) * grid.height);
  const int w = grid.width;
  const int h = grid.height;
  auto index = [w](int c, int r) { return static_cast<size_t>(r) * w + c; };
  auto inside = [w, h](int c, int r) {
    return c >= 0 && c < w && r >= 0 && r < h;
  };
  // Runs along direction (dc, dr) among the cells 'member' accepts: the
  // length of each cell's run, and the runs as (first, last) cells.
  struct Run {
    int c0, r0, c1, r1;
  };
  auto find_runs = [&](int dc, int dr, const std::vector<uint8_t>& member,
                       std::vector<int>* length, std::vector<Run>* runs) {
    length->assign(member.size(), 0);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        // A run starts at a member whose predecessor is not one.
        if (!member[index(c, r)] ||
            (inside(c - dc, r - dr) && member[index(c - dc, r - dr)])) {
          continue;
        }
        int n = 0;
        while (inside(c + n * dc, r + n * dr) &&
               member[index(c + n * dc, r + n * dr)]) {
          ++n;
        }
        for (int k = 0; k < n; ++k)
          (*length)[index(c + k * dc, r + k * dr)] = n;
        runs->push_back({c, r, c + (n - 1) * dc, r + (n - 1) * dr});
      }
    }
  };
  // A run is kept when it is at least two cells long and one of its cells
  // has no longer run across it.
  auto keep = [&](const Run& run, int dc, int dr, const std::vector<int>& along,
                  const std::vector<int>& across) {
    const int n = along[index(run.c0, run.r0)];
    if (n < 2) return false;
    for (int k = 0; k < n; ++k) {
      const size_t i = index(run.c0 + k * dc, run.r0 + k * dr);
      if (along[i] >= across[i]) return true;
    }
    return false;
  };

  // The grid's corners must be within the map's coordinate limit.
  for (double cx : {0.0, static_cast<double>(w)}) {
    for (double cy : {0.0, static_cast<double>(h)}) {
      const Eigen::Vector2d p =
          grid.origin *
          Eigen::Vector2d(cx * grid.resolution_m, cy * grid.resolution_m);
      if (!(p.cwiseAbs().maxCoeff() <= internal::kMaxCoordinateM)) {
        throw InputError(file_name, 0,
                         "the grid reaches beyond 1e6 m: wrong resolution or "
                         "origin?");
      }
    }
  }
  internal::WallBuilder walls(file_name, warnings);
  auto add = [&](const Run& run) {
    auto centre = [&](int c, int r) {
      return grid.origin * Eigen::Vector2d((c + 0.5) * grid.resolution_m,
                                           (r + 0.5) * grid.resolution_m);
    };
    walls.Add(centre(run.c0, run.r0), centre(run.c1, run.r1), file_name);
  };

  // Staircases first: each becomes one wall, and its cells are taken.
  std::vector<uint8_t> taken(grid.occupied.size(), 0);
  {
    std::vector<StairWall> stairs = FindStairWalls(grid);
    for (const StairWall& stair : stairs) {
      auto cell = [&](int u, int v) {
        return stair.transposed ? index(v, u) : index(u, v);
      };
      // Cells taken, or beside a taken one: mostly so, it is a wall found
      // already, seen from its other face (a wall a cell or two thick) or
      // along the other axis (a wall near 45 degrees is a staircase both
      // ways); its cells are the wall's all the same.
      size_t shadowed = 0;
      for (const LineRun& run : stair.runs) {
        for (int u = run.u0; u <= run.u1; ++u) {
          const int c = stair.transposed ? run.v : u;
          const int r = stair.transposed ? u : run.v;
          bool near = taken[index(c, r)] == 1;
          for (const auto& [dc, dr] :
               {std::pair<int, int>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            near = near || (inside(c + dc, r + dr) &&
                            taken[index(c + dc, r + dr)] == 1);
          }
          shadowed += near;
        }
      }
      const bool again = 2 * shadowed >= stair.cells;
      for (const LineRun& run : stair.runs) {
        for (int u = run.u0; u <= run.u1; ++u) {
          uint8_t& t = taken[cell(u, run.v)];
          t = again ? std::max<uint8_t>(t, 2) : 1;
        }
      }
      if (again) continue;
      auto to_map = [&](const Eigen::Vector2d& p) {
        return grid.origin * (p * grid.resolution_m);
      };
      walls.Add(to_map(stair.a), to_map(stair.b), file_name);
    }
  }
  auto boundary = [&](int c, int r) {
    auto free = [&](int c2, int r2) {
      return !inside(c2, r2) || !grid.occupied[index(c2, r2)];
    };
    return free(c - 1, r) || free(c + 1, r) || free(c, r - 1) || free(c, r + 1);
  };
  // A run the staircases replace: its end cells taken or beside a taken
  // cell, and its cells between taken or inside a thick wall. So a run
  // along a staircase (its cells seen from the other face) goes, and a run
  // across a thick staircase wall, from one face to the other; a wall
  // running into a staircase stays.
  auto near_taken = [&](int c, int r) {
    return taken[index(c, r)] || (c > 0 && taken[index(c - 1, r)]) ||
           (c + 1 < w && taken[index(c + 1, r)]) ||
           (r > 0 && taken[index(c, r - 1)]) ||
           (r + 1 < h && taken[index(c, r + 1)]);
  };
  auto replaced = [&](const Run& run, int dc, int dr) {
    if (!near_taken(run.c0, run.r0) || !near_taken(run.c1, run.r1)) {
      return false;
    }
    for (int c = run.c0 + dc, r = run.r0 + dr; c != run.c1 || r != run.r1;
         c += dc, r += dr) {
      if (!taken[index(c, r)] && boundary(c, r)) return false;
    }
    return true;
  };

  std::vector<int> horizontal, vertical;
  std::vector<Run> rows, columns;
  find_runs(1, 0, grid.occupied, &horizontal, &rows);
  find_runs(0, 1, grid.occupied, &vertical, &columns);
  // A run of two cells, one of them in a run of three or more across it:
  // a bump of one cell on a wall's face (a SLAM map's walls have many), not
  // a wall across the face. As one, a wall a cell long at right angles to
  // the face, it gave beams ending near the bump the wrong wall to match
  // (grid_sweep on the depot: 90% within 3 stds, 95.5% without). The bump's
  // cell is left out, a cell off the wall's line.
  auto bump = [&](const Run& run, const std::vector<int>& across) {
    return std::abs(run.c1 - run.c0) + std::abs(run.r1 - run.r0) == 1 &&
           (across[index(run.c0, run.r0)] >= 3 ||
            across[index(run.c1, run.r1)] >= 3);
  };
  for (const Run& run : rows) {
    if (keep(run, 1, 0, horizontal, vertical) && !replaced(run, 1, 0) &&
        !bump(run, vertical)) {
      add(run);
    }
  }
  for (const Run& run : columns) {
    if (keep(run, 0, 1, vertical, horizontal) && !replaced(run, 0, 1) &&
        !bump(run, horizontal)) {
      add(run);
    }
  }
  // Cells in no horizontal or vertical run, nor a staircase: diagonal walls.
  std::vector<uint8_t> lone(grid.occupied.size(), 0);
  for (size_t i = 0; i < lone.size(); ++i) {
    lone[i] =
        grid.occupied[i] && !taken[i] && horizontal[i] == 1 && vertical[i] == 1;
  }
  // Freed before the diagonal runs: the peak memory is what a 1e8-cell grid
  // can afford.
  std::vector<int>().swap(horizontal);
  std::vector<int>().swap(vertical);
  std::vector<int> rising, falling;
  std::vector<Run> rises, falls;
  find_runs(1, 1, lone, &rising, &rises);
  find_runs(1, -1, lone, &falling, &falls);
  for (const Run& run : rises) {
    if (keep(run, 1, 1, rising, falling)) add(run);
  }
  for (const Run& run : falls) {
    if (keep(run, 1, -1, falling, rising)) add(run);
  }
  int isolated = 0;
  for (size_t i = 0; i < lone.size(); ++i) {
    isolated += lone[i] && rising[i] == 1 && falling[i] == 1 ? 1 : 0;
  }
  if (isolated > 0) {
    walls.Warn(file_name, std::to_string(isolated) +
                              " isolated occupied cells skipped (no occupied "
                              "neighbour to make a wall with)");
  }
  Map map = walls.Finish(" (no two neighbouring occupied cells)");
  // A wall runs through the centres of its edge cells while its face, where
  // a beam ends, lies anywhere in the cell, half a cell nearer the sensor on
  // average: uniform over one cell about a point half a cell off, an RMS of
  // sqrt(r^2/12 + r^2/4) = r/sqrt(3). A wall fitted through a staircase
  // averages its cells' rounding along it, but where in its cells the face
  // lies is the same unknown for all of them: the std stays r/sqrt(3), a
  // little more than the r/2 of the offset alone.
  map.set_std_m(grid.resolution_m / std::sqrt(3.0));
  return map;
}

Map ParseRosMap(std::istream& yaml_in, const std::string& yaml_path,
                std::vector<std::string>* warnings) {
  const internal::YamlMap yaml(yaml_in, yaml_path);
  yaml.CheckKeys({"image", "resolution", "origin", "negate", "occupied_thresh",
                  "free_thresh", "mode"});
  const std::string image = yaml.Text("image");
  if (image.empty()) yaml.Fail("image", "is empty");
  const double resolution = yaml.Number("resolution");
  if (!(resolution > 0.0 && resolution <= 100.0)) {
    yaml.Fail("resolution", "must be in (0, 100] metres per cell");
  }
  const std::vector<double> origin = yaml.Numbers("origin", 3);
  if (std::abs(origin[0]) > internal::kMaxCoordinateM ||
      std::abs(origin[1]) > internal::kMaxCoordinateM) {
    yaml.Fail("origin", "is beyond 1e6 m");
  }
  if (std::abs(origin[2]) > 100.0) {
    yaml.Fail("origin", "yaw beyond 100 rad: degrees instead of radians?");
  }
  const std::string negate_text = yaml.Text("negate");
  if (negate_text != "0" && negate_text != "1" && negate_text != "true" &&
      negate_text != "false") {
    yaml.Fail("negate", "must be 0 or 1, is '" + negate_text + "'");
  }
  const bool negate = negate_text == "1" || negate_text == "true";
  const double occupied_thresh = yaml.Number("occupied_thresh");
  const double free_thresh = yaml.Number("free_thresh");
  if (!(occupied_thresh >= 0.0 && occupied_thresh < 1.0)) {
    yaml.Fail("occupied_thresh", "must be in [0, 1)");
  }
  if (!(free_thresh >= 0.0 && free_thresh <= occupied_thresh)) {
    yaml.Fail("free_thresh", "must be in [0, occupied_thresh]");
  }
  const std::string mode = yaml.Has("mode") ? yaml.Text("mode") : "trinary";
  if (mode != "trinary" && mode != "scale" && mode != "raw") {
    yaml.Fail("mode", "must be trinary, scale or raw, is '" + mode + "'");
  }

  const std::string image_path =
      image[0] == '/' ? image : Folder(yaml_path) + image;
  const Pgm pgm = ReadPgm(image_path);
  OccupancyGrid grid;
  grid.width = pgm.width;
  grid.height = pgm.height;
  grid.resolution_m = resolution;
  grid.origin = Pose2(origin[0], origin[1], origin[2]);
  grid.occupied.assign(pgm.pixels.size(), 0);
  for (int r = 0; r < pgm.height; ++r) {
    for (int c = 0; c < pgm.width; ++c) {
      // The image's top row is the grid's last.
      const double v = pgm.pixels[static_cast<size_t>(r) * pgm.width + c];
      double p;  // occupancy probability, as map_server computes it
      if (mode == "raw") {
        p = v <= 100 ? v / 100.0 : 0.0;  // above 100: unknown
      } else {
        p = negate ? v / pgm.max_value : (pgm.max_value - v) / pgm.max_value;
      }
      grid.occupied[static_cast<size_t>(pgm.height - 1 - r) * pgm.width + c] =
          p > occupied_thresh ? 1 : 0;
    }
  }
  return WallsFromGrid(grid, image_path, warnings);
}

}  // namespace lrfcal
