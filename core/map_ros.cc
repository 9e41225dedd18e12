#include "core/map_ros.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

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
    if (token.size() > 9 ||
        token.find_first_not_of("0123456789") != std::string::npos) {
      Fail(what + " '" + token.substr(0, 20) + "' is not a whole number");
    }
    const int value = std::stoi(token);
    if (value < min || value > max) {
      Fail(what + " " + token + " is outside [" + std::to_string(min) + ", " +
           std::to_string(max) + "]");
    }
    return value;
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
      max_token.find_first_not_of("0123456789") != std::string::npos ||
      max_token.size() > 9) {
    tokens.Fail("maximum grey value '" + max_token.substr(0, 20) +
                "' is not a whole number");
  }
  max_value = std::stod(max_token);
  if (max_value > 255) {
    tokens.Fail("maximum grey value " + max_token +
                " needs 16 bits; only 8-bit PGM is read");
  }
  if (max_value < 1) tokens.Fail("maximum grey value must be 1-255");
  pgm.max_value = static_cast<int>(max_value);
  const size_t cells = static_cast<size_t>(pgm.width) * pgm.height;
  if (magic[1] == '5') {
    // One whitespace byte, then a byte per pixel, read as the data holds
    // them: the header alone (19 bytes claiming 1e8 cells) must not make
    // the reader allocate what the data cannot fill. Bytes after the
    // pixels are not read.
    in.get();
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

  std::vector<int> horizontal, vertical;
  std::vector<Run> rows, columns;
  find_runs(1, 0, grid.occupied, &horizontal, &rows);
  find_runs(0, 1, grid.occupied, &vertical, &columns);
  for (const Run& run : rows) {
    if (keep(run, 1, 0, horizontal, vertical)) add(run);
  }
  for (const Run& run : columns) {
    if (keep(run, 0, 1, vertical, horizontal)) add(run);
  }
  // Cells in no horizontal or vertical run: diagonal walls.
  std::vector<uint8_t> lone(grid.occupied.size(), 0);
  for (size_t i = 0; i < lone.size(); ++i) {
    lone[i] = grid.occupied[i] && horizontal[i] == 1 && vertical[i] == 1;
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
  // sqrt(r^2/12 + r^2/4) = r/sqrt(3).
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
