#include "core/internal/map_ros.h"

#include <glog/logging.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <new>
#include <utility>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/limits.h"
#include "core/internal/wall_builder.h"
#include "core/internal/yaml_reader.h"

namespace lrfcal {
namespace {

// How map_server turns a pixel into a cell: which cells are walls. nav2's
// map_io (and ROS1's image_loader for 8-bit images) compute the pixel's
// shade, the mean of its colour channels each over its maximum (a grey
// pixel is three equal channels), in trinary mode with the alpha channel
// averaged in as a fourth; the occupancy is 1 - shade, or the shade with
// negate. Only the cells map_server marks occupied (100) are walls: free and
// unknown cells, and scale mode's in-between values, are not.
struct CellRule {
  enum class Mode { kTrinary, kScale, kRaw };
  Mode mode = Mode::kTrinary;
  bool negate = false;
  double occupied_thresh = 0.65;

  // 'colour' is 1 (grey) or 3 (red, green, blue) samples, 'alpha' the
  // opacity (max: opaque), all in [0, max].
  bool Wall(const uint32_t* colour, int colours, uint32_t alpha, bool has_alpha,
            uint32_t max) const {
    double sum = colours == 1 ? 3.0 * colour[0]
                              : double(colour[0]) + colour[1] + colour[2];
    double full = 3.0 * max;
    if (mode == Mode::kTrinary && has_alpha) {
      sum += alpha;
      full += max;
    }
    if (mode == Mode::kRaw) {
      // The shade in 0-255 is the cell's occupancy in percent; above 100 it
      // is unknown (nav2 ignores negate here). A wall when the occupancy is
      // above occupied_thresh, as a consumer (costmap_2d) reads it.
      const double value = std::round(sum / full * 255.0);
      return value <= 100.0 && value / 100.0 > occupied_thresh;
    }
    // Scale mode: a pixel not fully opaque is unknown (nav2; ROS1 made it
    // unknown only between the thresholds, so a transparent black pixel was
    // a wall, though a transparent pixel's colour means nothing).
    if (mode == Mode::kScale && has_alpha && alpha != max) return false;
    // As (255 - mean) / 255 (ROS1): the same rational, so the same double.
    const double occupancy = negate ? sum / full : (full - sum) / full;
    return occupancy > occupied_thresh;
  }
};

// 10^8 cells (a 10 km square at 1 m, 500 m at 5 cm) is beyond any building
// map; a header claiming more is corrupt, and must not allocate it.
constexpr double kMaxCells = 1e8;
// The widest and tallest image: 100,000 cells (5 km at 5 cm).
constexpr int kMaxSide = 100000;

// The image's cells, read into 'grid' (width, height and occupied): rows
// are appended as the image has them, top first, then put bottom first.
void FlipRows(OccupancyGrid* grid) {
  const size_t w = static_cast<size_t>(grid->width);
  for (int r = 0, s = grid->height - 1; r < s; ++r, --s) {
    std::swap_ranges(grid->occupied.begin() + r * w,
                     grid->occupied.begin() + (r + 1) * w,
                     grid->occupied.begin() + s * w);
  }
}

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

// A PGM's size and maximum grey value: its header after the magic.
struct PgmHeader {
  int width = 0;
  int height = 0;
  uint32_t max = 0;
  std::string max_token;  // the maximum as written, for the messages

  size_t cells() const { return static_cast<size_t>(width) * height; }
};

PgmHeader ReadPgmHeader(PgmTokens* tokens) {
  PgmHeader header;
  header.width = tokens->Integer("width", 1, kMaxSide);
  header.height = tokens->Integer("height", 1, kMaxSide);
  if (static_cast<double>(header.width) * header.height > kMaxCells) {
    tokens->Fail(std::to_string(header.width) + " x " +
                 std::to_string(header.height) + " cells is more than 1e8");
  }
  const std::string max_token = tokens->Next();
  if (max_token.empty() ||
      max_token.find_first_not_of("0123456789") != std::string::npos) {
    tokens->Fail("maximum grey value '" + max_token.substr(0, 20) +
                 "' is not a whole number");
  }
  // Past 9 digits it is beyond 16 bits too (and beyond what stol takes).
  const long max_value =
      max_token.size() > 9 ? 1000000000L : std::stol(max_token);
  if (max_value < 1 || max_value > 65535) {
    tokens->Fail("maximum grey value " + max_token +
                 " is outside [1, 65535] (8 or 16 bits)");
  }
  header.max = static_cast<uint32_t>(max_value);
  header.max_token = max_token;
  return header;
}

// Appends the cell of a pixel of grey 'value' to the grid.
void AddGreyCell(const CellRule& rule, uint32_t value, uint32_t max,
                 OccupancyGrid* grid) {
  grid->occupied.push_back(rule.Wall(&value, 1, max, false, max) ? 1 : 0);
}

// More bytes than pixels is a size that does not match the data: the
// image would be read shifted, or another image's first pixels as this
// one's. Counted, not held.
void CheckNoBytesAfterPixels(const std::string& path, std::istream& in,
                             const PgmHeader& header, int separator,
                             int first_byte, size_t bytes_per_sample) {
  in.ignore(std::numeric_limits<std::streamsize>::max());
  const std::streamsize extra = in.gcount();
  if (extra > 0) {
    const bool crlf = separator == '\r' && first_byte == '\n' &&
                      extra == static_cast<std::streamsize>(bytes_per_sample);
    throw InputError(
        path, 0,
        std::to_string(extra) + (extra == 1 ? " byte" : " bytes") +
            " after the " + std::to_string(header.width) + " x " +
            std::to_string(header.height) + " pixels: " +
            (crlf ? "the header ends in CRLF, and a PGM has one "
                    "whitespace byte after the maximum grey value, so its "
                    "LF would be the first pixel: save the image with LF "
                    "line ends"
                  : "wrong width or height, or more than one image?"));
  }
}

// A P5 (binary) PGM's pixels, after its header.
void ReadP5Pixels(const std::string& path, std::istream& in,
                  const PgmTokens& tokens, const PgmHeader& header,
                  const CellRule& rule, OccupancyGrid* grid) {
  const int width = header.width, height = header.height;
  const uint32_t max = header.max;
  // One whitespace byte, as the format has it (so a header ending in CRLF
  // leaves its LF as the first pixel, found below by the byte left
  // over), then a sample per pixel.
  const int separator = in.get();
  if (separator == std::char_traits<char>::eof() || !std::isspace(separator)) {
    tokens.Fail("the maximum grey value " + header.max_token +
                " must be followed by one whitespace byte (a newline)");
  }
  const size_t bytes_per_sample = max > 255 ? 2 : 1;
  const size_t row_bytes = bytes_per_sample * width;
  std::vector<unsigned char> row(row_bytes);
  int first_byte = -1;
  for (int r = 0; r < height; ++r) {
    in.read(reinterpret_cast<char*>(row.data()),
            static_cast<std::streamsize>(row_bytes));
    const size_t got = static_cast<size_t>(in.gcount());
    if (r == 0 && got > 0) first_byte = row[0];
    if (got < row_bytes) {
      throw InputError(path, 0,
                       "image data has " + std::to_string(r * row_bytes + got) +
                           " bytes, " + std::to_string(width) + " x " +
                           std::to_string(height) + " needs " +
                           std::to_string(header.cells() * bytes_per_sample) +
                           (bytes_per_sample == 2 ? " (2 bytes a pixel)" : "") +
                           ": truncated?");
    }
    for (int c = 0; c < width; ++c) {
      const uint32_t value = bytes_per_sample == 1
                                 ? row[c]
                                 : (uint32_t{row[2 * c]} << 8) | row[2 * c + 1];
      if (value > max) {
        throw InputError(
            path, 0,
            "pixel " + std::to_string(static_cast<size_t>(r) * width + c) +
                " is " + std::to_string(value) + ", above the maximum " +
                std::to_string(max));
      }
      AddGreyCell(rule, value, max, grid);
    }
  }
  CheckNoBytesAfterPixels(path, in, header, separator, first_byte,
                          bytes_per_sample);
}

// A P2 (text) PGM's pixels, after its header.
void ReadP2Pixels(PgmTokens* tokens, const PgmHeader& header,
                  const CellRule& rule, OccupancyGrid* grid) {
  for (size_t i = 0; i < header.cells(); ++i) {
    AddGreyCell(
        rule,
        static_cast<uint32_t>(tokens->Integer("pixel " + std::to_string(i), 0,
                                              static_cast<int>(header.max))),
        header.max, grid);
  }
  if (!tokens->Next().empty()) {
    tokens->Fail("more pixels than " + std::to_string(header.width) + " x " +
                 std::to_string(header.height));
  }
}

// A PGM (P5 binary or P2 text, 'format' the magic's digit) after its magic:
// 8-bit (maximum grey value up to 255) or 16-bit (up to 65535, two bytes a
// sample, the most significant first, as the format has it). 16-bit grey
// is read at full precision, as nav2's map_server (GraphicsMagick) reads
// it: the shade is value / maximum. (ROS1's SDL_image refuses 16-bit PGM,
// and scales a maximum below 255 to 8 bits by value * 255 / max, in
// integers: a pixel within 1/255 of a threshold may read differently.)
void ReadPgmCells(const std::string& path, char format, std::istream& in,
                  const CellRule& rule, OccupancyGrid* grid) {
  PgmTokens tokens(in, path);
  const PgmHeader header = ReadPgmHeader(&tokens);
  grid->width = header.width;
  grid->height = header.height;
  grid->occupied.clear();
  // Filled a row at a time as the data comes: the header alone (19 bytes
  // claiming 1e8 cells) must not make the reader allocate what the data
  // cannot fill.
  if (format == '5') {
    ReadP5Pixels(path, in, tokens, header, rule, grid);
  } else {
    ReadP2Pixels(&tokens, header, rule, grid);
  }
  FlipRows(grid);
}

// A PNG read with libpng, whose errors come back by longjmp: the state the
// callbacks and the decoder share lives here, outside the frame that calls
// setjmp, so that no object with a destructor is skipped or left
// indeterminate by the jump.
struct PngDecoder {
  std::istream* in = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<png_byte> row;
  std::string problem;  // why decoding stopped
  std::string warning;  // libpng's last warning

  ~PngDecoder() {
    if (png != nullptr) png_destroy_read_struct(&png, &info, nullptr);
  }
};

void PngFail(png_structp png, png_const_charp message) {
  PngDecoder* d = static_cast<PngDecoder*>(png_get_error_ptr(png));
  d->problem = message;
  // libpng says what is wrong in the warning before a general error
  // ("Image width exceeds user limit in IHDR", then "Invalid IHDR data").
  if (!d->warning.empty()) d->problem += " (" + d->warning + ")";
  png_longjmp(png, 1);
}

// libpng's warnings (an ancillary chunk's bad CRC, a known-incorrect sRGB
// profile) say nothing of the pixels, which errors would; the last is kept
// for the error that may follow.
void PngWarn(png_structp png, png_const_charp message) {
  static_cast<PngDecoder*>(png_get_error_ptr(png))->warning = message;
}

void PngRead(png_structp png, png_bytep data, size_t length) {
  std::istream* in = static_cast<PngDecoder*>(png_get_io_ptr(png))->in;
  in->read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(length));
  if (static_cast<size_t>(in->gcount()) != length) {
    png_error(png, "the file ends inside the image: truncated?");
  }
}

// Sets up 'png' to read from 'd' within the limits, skipping the chunks no
// map needs.
void StartPngRead(png_structp png, PngDecoder* d) {
  png_set_user_limits(png, kMaxSide, kMaxSide);
  // The chunks no map needs, with data of any length: text, the ICC
  // profile, suggested palettes, Exif, and every chunk libpng does not
  // know. Read, libpng allocates a chunk whole before reading it (a tEXt
  // chunk claiming 2 GB in a 188-byte file took 2 GB and 5 s; CI's
  // fuzzer), and inflates the compressed ones; ignored, it skips them a
  // kilobyte at a time, so a short file fails at its end. The pixels need
  // PLTE, tRNS and the image data only.
  static const png_byte kIgnored[] = {
      't', 'E', 'X', 't', '\0', 'z', 'T', 'X', 't', '\0',
      'i', 'T', 'X', 't', '\0', 'i', 'C', 'C', 'P', '\0',
      's', 'P', 'L', 'T', '\0', 'e', 'X', 'I', 'f', '\0'};
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, 0);
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, kIgnored,
                              sizeof(kIgnored) / 5);
  png_set_read_fn(png, d, PngRead);
}

// How the rows libpng gives hold a pixel's samples.
struct PngSamples {
  int channels;    // 1 to 4: grey, grey and alpha, RGB or RGBA
  bool wide;       // 16 bits a sample (two bytes, most significant first)
  bool has_alpha;  // the last channel
  int colours;     // 1 (grey) or 3 (RGB)
  uint32_t max;    // a sample's maximum
};

// Asks libpng for rows of 8 or 16-bit grey or RGB samples, with alpha when
// the image has any (from a tRNS chunk too); their layout.
PngSamples ExpandPngSamples(png_structp png, png_infop info) {
  const int colour_type = png_get_color_type(png, info);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_read_update_info(png, info);
  PngSamples samples;
  samples.channels = png_get_channels(png, info);
  samples.wide = png_get_bit_depth(png, info) == 16;
  samples.has_alpha = samples.channels == 2 || samples.channels == 4;
  samples.colours = samples.channels <= 2 ? 1 : 3;
  samples.max = samples.wide ? 65535 : 255;
  return samples;
}

// Whether pixel x of the row read into d->row is a wall: 1 or 0.
uint8_t PngWall(const PngDecoder& d, const PngSamples& samples,
                const CellRule& rule, png_uint_32 x) {
  const int channels = samples.channels;
  uint32_t s[4];
  for (int k = 0; k < channels; ++k) {
    const size_t i = static_cast<size_t>(x) * channels + k;
    s[k] = samples.wide ? (uint32_t{d.row[2 * i]} << 8) | d.row[2 * i + 1]
                        : d.row[i];
  }
  return static_cast<uint8_t>(
      rule.Wall(s, samples.colours,
                samples.has_alpha ? s[channels - 1] : samples.max,
                samples.has_alpha, samples.max)
          ? 1
          : 0);
}

// A row at a time, as the data comes: a short file fails before the
// grid its header claims is allocated.
void ReadPngRows(PngDecoder* d, const PngSamples& samples, const CellRule& rule,
                 png_uint_32 width, png_uint_32 height, OccupancyGrid* grid) {
  for (png_uint_32 y = 0; y < height; ++y) {
    png_read_row(d->png, d->row.data(), nullptr);
    for (png_uint_32 x = 0; x < width; ++x) {
      grid->occupied.push_back(PngWall(*d, samples, rule, x));
    }
  }
}

// No png_set_interlace_handling: an interlaced image's passes come as
// rows of their own, each pixel put where Adam7 has it, so that no more
// than a row of samples is held. The first pass holds every eighth row:
// the grid is needed whole.
void ReadInterlacedPngRows(PngDecoder* d, const PngSamples& samples,
                           const CellRule& rule, png_uint_32 width,
                           png_uint_32 height, OccupancyGrid* grid) {
  grid->occupied.assign(static_cast<size_t>(width) * height, 0);
  for (int pass = 0; pass < 7; ++pass) {
    const png_uint_32 columns = PNG_PASS_COLS(width, pass);
    const png_uint_32 rows = PNG_PASS_ROWS(height, pass);
    if (columns == 0 || rows == 0) continue;  // libpng skips it too
    for (png_uint_32 y = 0; y < rows; ++y) {
      png_read_row(d->png, d->row.data(), nullptr);
      const size_t r = PNG_ROW_FROM_PASS_ROW(y, pass);
      for (png_uint_32 x = 0; x < columns; ++x) {
        grid->occupied[r * width + PNG_COL_FROM_PASS_COL(x, pass)] =
            PngWall(*d, samples, rule, x);
      }
    }
  }
}

// Decodes the PNG 'd->in' holds into 'grid'; false with d->problem set when
// it cannot. Any PNG: grey, grey and alpha, RGB, RGBA or palette (whose
// colours are read, as nav2 reads them; ROS1's SDL_image gave the palette
// index as grey), 1 to 16 bits a sample, a tRNS chunk as alpha, interlaced
// or not. 16-bit samples keep their precision (shade = value / 65535), as
// nav2 reads them. The steps it calls hold no object with a destructor
// either: libpng's errors jump back here through them.
bool DecodePng(PngDecoder* d, const CellRule& rule, OccupancyGrid* grid) {
  d->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, d, PngFail, PngWarn);
  if (d->png == nullptr) throw std::bad_alloc();
  d->info = png_create_info_struct(d->png);
  if (d->info == nullptr) throw std::bad_alloc();
  if (setjmp(png_jmpbuf(d->png))) return false;
  png_structp png = d->png;
  png_infop info = d->info;
  StartPngRead(png, d);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  if (static_cast<double>(width) * height > kMaxCells) {
    d->problem = std::to_string(width) + " x " + std::to_string(height) +
                 " cells is more than 1e8";
    return false;
  }
  const bool interlaced =
      png_get_interlace_type(png, info) != PNG_INTERLACE_NONE;
  const PngSamples samples = ExpandPngSamples(png, info);
  d->row.resize(png_get_rowbytes(png, info));
  grid->width = static_cast<int>(width);
  grid->height = static_cast<int>(height);
  grid->occupied.clear();
  if (!interlaced) {
    ReadPngRows(d, samples, rule, width, height, grid);
  } else {
    ReadInterlacedPngRows(d, samples, rule, width, height, grid);
  }
  // The chunks after the image data, to IEND, with their CRCs.
  png_read_end(png, nullptr);
  return true;
}

// The map image's cells: PGM or PNG, told by their first bytes, as
// map_server does (a PNG named .pgm is a PNG).
OccupancyGrid ReadImageCells(const std::string& path, const CellRule& rule) {
  std::ifstream in;
  OpenForReading(path, "map image", &in);
  static constexpr unsigned char kPngSignature[8] = {0x89, 'P',  'N',  'G',
                                                     '\r', '\n', 0x1a, '\n'};
  char magic[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  in.read(magic, 8);
  const std::streamsize got = in.gcount();
  in.clear();
  in.seekg(0);
  OccupancyGrid grid;
  if (got == 8 &&
      std::equal(magic, magic + 8, kPngSignature, [](char a, unsigned char b) {
        return static_cast<unsigned char>(a) == b;
      })) {
    PngDecoder decoder;
    decoder.in = &in;
    if (!DecodePng(&decoder, rule, &grid)) {
      throw InputError(path, 0, "bad PNG image: " + decoder.problem);
    }
    FlipRows(&grid);
    return grid;
  }
  if (got >= 2 && magic[0] == 'P' && (magic[1] == '5' || magic[1] == '2')) {
    in.seekg(2);
    ReadPgmCells(path, magic[1], in, rule, &grid);
    return grid;
  }
  std::string extension = path.substr(std::min(path.size(), path.rfind('.')));
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  throw InputError(
      path, 1,
      extension == ".png"
          ? "not a PNG image: its first bytes are not the PNG signature "
            "(another format renamed?)"
          : "not a PGM image (P5 or P2) nor a PNG: convert the map image to "
            "PGM or PNG");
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

// One face of the grid in a staircase's coordinates (see above): u along
// the runs (a row's cells, or a column's when transposed), v across them;
// its cells are the occupied ones whose neighbour at v + side is free.
struct StairFace {
  const OccupancyGrid& grid;
  bool transposed;  // u is the row, v the column
  int side;

  int nu() const { return transposed ? grid.height : grid.width; }
  int nv() const { return transposed ? grid.width : grid.height; }
  bool Occupied(int u, int v) const {
    const int c = transposed ? v : u, r = transposed ? u : v;
    return c >= 0 && c < grid.width && r >= 0 && r < grid.height &&
           grid.Occupied(c, r);
  }
  bool On(int u, int v) const {
    return Occupied(u, v) && !Occupied(u, v + side);
  }
};

// The face's runs along u, line by line: line v's are runs[line_begin[v]]
// up to runs[line_begin[v + 1]], in order along u.
void FindFaceRuns(const StairFace& face, std::vector<LineRun>* runs,
                  std::vector<size_t>* line_begin) {
  const int nu = face.nu(), nv = face.nv();
  runs->clear();
  line_begin->assign(static_cast<size_t>(nv) + 1, 0);
  for (int v = 0; v < nv; ++v) {
    (*line_begin)[v] = runs->size();
    for (int u = 0; u < nu; ++u) {
      if (!face.On(u, v)) continue;
      const int u0 = u;
      while (u + 1 < nu && face.On(u + 1, v)) ++u;
      runs->push_back({v, u0, u});
    }
  }
  (*line_begin)[nv] = runs->size();
}

// Links each run to its successor in line v + step ('next', -1 when it has
// none) and marks the runs that are a successor ('has_previous').
void LinkRuns(const std::vector<LineRun>& runs,
              const std::vector<size_t>& line_begin, int nv, int step,
              std::vector<long>* next, std::vector<uint8_t>* has_previous) {
  has_previous->assign(runs.size(), 0);
  next->assign(runs.size(), -1);
  for (int v = std::max(0, -step); v < nv - std::max(0, step); ++v) {
    // Each run's successor in line v + step: the run starting just
    // after its end, or, for a run of two or more, at its last cell
    // (a run of one so continued would be a line along v). The runs
    // of a line are in order and apart, so one cursor walks both
    // lines once (a binary search a run made a checkerboard's 30
    // million cells take seconds).
    size_t j = line_begin[v + step];
    const size_t end = line_begin[v + step + 1];
    for (size_t i = line_begin[v]; i < line_begin[v + 1]; ++i) {
      const LineRun& run = runs[i];
      while (j < end && runs[j].u0 < run.u1) ++j;
      if (j == end) break;
      if (runs[j].u0 == run.u1 + 1 ||
          (runs[j].u0 == run.u1 && run.u1 > run.u0)) {
        (*next)[i] = static_cast<long>(j);
        (*has_previous)[j] = 1;
      }
    }
  }
}

// Cuts one chain of runs, a staircase stepping by 'step' along v, into the
// walls it holds (see above): pieces whose cells fit in the strip.
class ChainCutter {
 public:
  ChainCutter(const StairFace& face, const std::vector<LineRun>& runs,
              const std::vector<size_t>& chain, int step)
      : face_(face),
        runs_(runs),
        chain_(chain),
        step_(step),
        u_ref_(runs[chain[0]].u0),
        v_ref_(runs[chain[0]].v) {}

  // Greedy pieces: grow while the cells fit in the strip; a new
  // piece starts at the last run of the one before (walls meeting
  // at a corner share its cells) when the two fit, else after it.
  void Cut(std::vector<StairWall>* found) {
    size_t s = 0;
    CellSums sums;
    Restart(0, 0, &sums);
    for (size_t j = 1;; ++j) {
      if (j < chain_.size()) {
        const StripHull before = hull_;
        hull_.Add(End(j, false));
        hull_.Add(End(j, true));
        if (hull_.Width() <= 2 * kToleranceCells) {
          sums.Add(runs_[chain_[j]], u_ref_, v_ref_);
          continue;
        }
        hull_ = before;
      }
      Emit(s, j - 1, sums, found);
      if (j == chain_.size()) break;
      s = j - 1;
      if (!Restart(s, j, &sums)) Restart(s = j, j, &sums);
    }
  }

 private:
  // Run ends relative to the chain's first cell, v along the steps
  // (so that the ends come in increasing (u, v) order).
  Eigen::Vector2d End(size_t k, bool last) const {
    const LineRun& run = runs_[chain_[k]];
    return Eigen::Vector2d((last ? run.u1 : run.u0) - u_ref_,
                           step_ * (run.v - v_ref_));
  }

  // The hull and the sums of runs s to e alone; whether they fit the strip.
  bool Restart(size_t s, size_t e, CellSums* sums) {
    hull_.Clear();
    *sums = CellSums();
    for (size_t k = s; k <= e; ++k) {
      hull_.Add(End(k, false));
      hull_.Add(End(k, true));
      sums->Add(runs_[chain_[k]], u_ref_, v_ref_);
    }
    return hull_.Width() <= 2 * kToleranceCells;
  }

  // Runs s to e (the hull's, whose cells 'sums' adds up) as a wall, when
  // they are three or more.
  void Emit(size_t s, size_t e, const CellSums& sums,
            std::vector<StairWall>* found) const {
    if (e - s + 1 < 3) return;
    // Cells exactly on a line are a 45-degree diagonal, which the
    // diagonal runs give exactly.
    if (hull_.Width() < 1e-9) return;
    const FittedLine line = Fit(sums);
    StairWall wall;
    wall.transposed = face_.transposed;
    wall.side = face_.side;
    for (size_t k = s; k <= e; ++k) wall.runs.push_back(runs_[chain_[k]]);
    wall.cells = static_cast<size_t>(sums.n);
    wall.a = Project(line, runs_[chain_[s]].u0, runs_[chain_[s]].v);
    wall.b = Project(line, runs_[chain_[e]].u1, runs_[chain_[e]].v);
    found->push_back(std::move(wall));
  }

  // Cell (u, v) projected on 'line', in grid cell units.
  Eigen::Vector2d Project(const FittedLine& line, int u, int v) const {
    const Eigen::Vector2d p(u - u_ref_, v - v_ref_);
    const Eigen::Vector2d q =
        line.centre + line.direction.dot(p - line.centre) * line.direction +
        Eigen::Vector2d(u_ref_ + 0.5, v_ref_ + 0.5);
    return face_.transposed ? Eigen::Vector2d(q.y(), q.x()) : q;
  }

  const StairFace& face_;
  const std::vector<LineRun>& runs_;
  const std::vector<size_t>& chain_;
  const int step_;
  const int u_ref_, v_ref_;  // the chain's first cell
  StripHull hull_;           // of the piece being grown
};

// The walls of each chain of runs ('next', from LinkRuns) that may be a
// staircase: three runs or more, not a 45-degree diagonal.
void CutChains(const StairFace& face, const std::vector<LineRun>& runs,
               const std::vector<long>& next,
               const std::vector<uint8_t>& has_previous, int step,
               std::vector<StairWall>* found) {
  std::vector<size_t> chain;
  for (size_t first = 0; first < runs.size(); ++first) {
    if (has_previous[first] || next[first] < 0) continue;
    chain.clear();
    for (long i = first; i >= 0; i = next[i]) chain.push_back(i);
    if (chain.size() < 3) continue;
    // Runs of one cell each, each just after the one before: a
    // 45-degree diagonal, which the diagonal runs give exactly (as
    // ChainCutter::Emit would find, at a hull test a run: a checkerboard's
    // millions of them took seconds).
    if (std::all_of(chain.begin(), chain.end(),
                    [&](size_t k) { return runs[k].u0 == runs[k].u1; })) {
      continue;
    }
    ChainCutter(face, runs, chain, step).Cut(found);
  }
}

// The staircase walls of 'grid' (see above), largest first.
std::vector<StairWall> FindStairWalls(const OccupancyGrid& grid) {
  std::vector<StairWall> found;
  std::vector<LineRun> runs;
  std::vector<size_t> line_begin;
  std::vector<long> next;
  std::vector<uint8_t> has_previous;
  for (const bool transposed : {false, true}) {
    for (const int side : {1, -1}) {
      const StairFace face{grid, transposed, side};
      FindFaceRuns(face, &runs, &line_begin);
      for (const int step : {1, -1}) {
        LinkRuns(runs, line_begin, face.nv(), step, &next, &has_previous);
        CutChains(face, runs, next, has_previous, step, &found);
      }
    }
  }
  std::stable_sort(
      found.begin(), found.end(),
      [](const StairWall& x, const StairWall& y) { return x.cells > y.cells; });
  return found;
}

// Cells (c0, r0) to (c1, r1) in a line along one direction.
struct Run {
  int c0, r0, c1, r1;
};

// A grid's cells by column and row: the index of cell (c, r) in its
// vectors (row by row), and whether (c, r) is a cell of it.
struct CellIndex {
  int w, h;
  size_t operator()(int c, int r) const {
    return static_cast<size_t>(r) * w + c;
  }
  bool Inside(int c, int r) const { return c >= 0 && c < w && r >= 0 && r < h; }
};

// Runs along direction (dc, dr) among the cells 'member' accepts: the
// length of each cell's run, and the runs as (first, last) cells.
void FindRuns(const CellIndex& index, int dc, int dr,
              const std::vector<uint8_t>& member, std::vector<int>* length,
              std::vector<Run>* runs) {
  length->assign(member.size(), 0);
  for (int r = 0; r < index.h; ++r) {
    for (int c = 0; c < index.w; ++c) {
      // A run starts at a member whose predecessor is not one.
      if (!member[index(c, r)] ||
          (index.Inside(c - dc, r - dr) && member[index(c - dc, r - dr)])) {
        continue;
      }
      int n = 0;
      while (index.Inside(c + n * dc, r + n * dr) &&
             member[index(c + n * dc, r + n * dr)]) {
        ++n;
      }
      for (int k = 0; k < n; ++k) (*length)[index(c + k * dc, r + k * dr)] = n;
      // A run of one cell is never a wall (see Keep): not held, so that
      // a grid of lone cells (a checkerboard, noise) costs no run a cell.
      if (n >= 2) runs->push_back({c, r, c + (n - 1) * dc, r + (n - 1) * dr});
    }
  }
}

// A run is kept when it is at least two cells long and one of its cells
// has no longer run across it.
bool Keep(const CellIndex& index, const Run& run, int dc, int dr,
          const std::vector<int>& along, const std::vector<int>& across) {
  const int n = along[index(run.c0, run.r0)];
  if (n < 2) return false;
  for (int k = 0; k < n; ++k) {
    const size_t i = index(run.c0 + k * dc, run.r0 + k * dr);
    if (along[i] >= across[i]) return true;
  }
  return false;
}

// The grid's corners must be within the map's coordinate limit.
void CheckGridWithinLimit(const OccupancyGrid& grid,
                          const std::string& file_name) {
  for (double cx : {0.0, static_cast<double>(grid.width)}) {
    for (double cy : {0.0, static_cast<double>(grid.height)}) {
      const Eigen::Vector2d p =
          grid.origin *
          Eigen::Vector2d(cx * grid.resolution_m, cy * grid.resolution_m);
      if (!(p.cwiseAbs().maxCoeff() <= internal::kMaxCoordinateM)) {
        throw InputError(file_name, 0,
                         "the grid reaches beyond 1e8 m: wrong resolution or "
                         "origin?");
      }
    }
  }
}

// The wall through the centres of the run's end cells.
void AddRunWall(const OccupancyGrid& grid, const Run& run,
                const std::string& file_name, internal::WallBuilder* walls) {
  auto centre = [&](int c, int r) {
    return grid.origin * Eigen::Vector2d((c + 0.5) * grid.resolution_m,
                                         (r + 0.5) * grid.resolution_m);
  };
  walls->Add(centre(run.c0, run.r0), centre(run.c1, run.r1), file_name);
}

// How many of the staircase's cells are taken, or beside a taken one.
size_t ShadowedCells(const StairWall& stair, const CellIndex& index,
                     const std::vector<uint8_t>& taken) {
  size_t shadowed = 0;
  for (const LineRun& run : stair.runs) {
    for (int u = run.u0; u <= run.u1; ++u) {
      const int c = stair.transposed ? run.v : u;
      const int r = stair.transposed ? u : run.v;
      bool near = taken[index(c, r)] == 1;
      for (const auto& [dc, dr] :
           {std::pair<int, int>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        near = near || (index.Inside(c + dc, r + dr) &&
                        taken[index(c + dc, r + dr)] == 1);
      }
      shadowed += near;
    }
  }
  return shadowed;
}

// Staircases first: each becomes one wall, and its cells are taken (1, or
// at least 2 when it is a wall found already). Returns which are taken.
std::vector<uint8_t> AddStairWalls(const OccupancyGrid& grid,
                                   const std::string& file_name,
                                   internal::WallBuilder* walls) {
  const CellIndex index{grid.width, grid.height};
  std::vector<uint8_t> taken(grid.occupied.size(), 0);
  for (const StairWall& stair : FindStairWalls(grid)) {
    auto cell = [&](int u, int v) {
      return stair.transposed ? index(v, u) : index(u, v);
    };
    // Cells taken, or beside a taken one: mostly so, it is a wall found
    // already, seen from its other face (a wall a cell or two thick) or
    // along the other axis (a wall near 45 degrees is a staircase both
    // ways); its cells are the wall's all the same.
    const size_t shadowed = ShadowedCells(stair, index, taken);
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
    walls->Add(to_map(stair.a), to_map(stair.b), file_name);
  }
  return taken;
}

// Whether cell (c, r) has a free neighbour (or the grid's edge) beside it.
bool OnBoundary(const OccupancyGrid& grid, const CellIndex& index, int c,
                int r) {
  auto free = [&](int c2, int r2) {
    return !index.Inside(c2, r2) || !grid.occupied[index(c2, r2)];
  };
  return free(c - 1, r) || free(c + 1, r) || free(c, r - 1) || free(c, r + 1);
}

// Whether cell (c, r), or one beside it, is taken.
bool NearTaken(const CellIndex& index, const std::vector<uint8_t>& taken, int c,
               int r) {
  return taken[index(c, r)] || (c > 0 && taken[index(c - 1, r)]) ||
         (c + 1 < index.w && taken[index(c + 1, r)]) ||
         (r > 0 && taken[index(c, r - 1)]) ||
         (r + 1 < index.h && taken[index(c, r + 1)]);
}

// A run the staircases replace: its end cells taken or beside a taken
// cell, and its cells between taken or inside a thick wall. So a run
// along a staircase (its cells seen from the other face) goes, and a run
// across a thick staircase wall, from one face to the other; a wall
// running into a staircase stays.
bool Replaced(const OccupancyGrid& grid, const std::vector<uint8_t>& taken,
              const Run& run, int dc, int dr) {
  const CellIndex index{grid.width, grid.height};
  if (!NearTaken(index, taken, run.c0, run.r0) ||
      !NearTaken(index, taken, run.c1, run.r1)) {
    return false;
  }
  for (int c = run.c0 + dc, r = run.r0 + dr; c != run.c1 || r != run.r1;
       c += dc, r += dr) {
    if (!taken[index(c, r)] && OnBoundary(grid, index, c, r)) return false;
  }
  return true;
}

// A run of two cells, one of them in a run of three or more across it:
// a bump of one cell on a wall's face (a SLAM map's walls have many), not
// a wall across the face. As one, a wall a cell long at right angles to
// the face, it gave beams ending near the bump the wrong wall to match
// (grid_sweep on the depot: 90% within 3 stds, 95.5% without). The bump's
// cell is left out, a cell off the wall's line.
bool Bump(const CellIndex& index, const Run& run,
          const std::vector<int>& across) {
  return std::abs(run.c1 - run.c0) + std::abs(run.r1 - run.r0) == 1 &&
         (across[index(run.c0, run.r0)] >= 3 ||
          across[index(run.c1, run.r1)] >= 3);
}

// The horizontal and vertical runs that are walls, added; returns the
// cells in no horizontal or vertical run, nor a staircase, for the
// diagonal walls. The run lengths are freed on return, before the
// diagonal runs: the peak memory is what a 1e8-cell grid can afford.
std::vector<uint8_t> AddAxisWalls(const OccupancyGrid& grid,
                                  const std::vector<uint8_t>& taken,
                                  const std::string& file_name,
                                  internal::WallBuilder* walls) {
  const CellIndex index{grid.width, grid.height};
  std::vector<int> horizontal, vertical;
  std::vector<Run> rows, columns;
  FindRuns(index, 1, 0, grid.occupied, &horizontal, &rows);
  FindRuns(index, 0, 1, grid.occupied, &vertical, &columns);
  for (const Run& run : rows) {
    if (Keep(index, run, 1, 0, horizontal, vertical) &&
        !Replaced(grid, taken, run, 1, 0) && !Bump(index, run, vertical)) {
      AddRunWall(grid, run, file_name, walls);
    }
  }
  for (const Run& run : columns) {
    if (Keep(index, run, 0, 1, vertical, horizontal) &&
        !Replaced(grid, taken, run, 0, 1) && !Bump(index, run, horizontal)) {
      AddRunWall(grid, run, file_name, walls);
    }
  }
  std::vector<uint8_t> lone(grid.occupied.size(), 0);
  for (size_t i = 0; i < lone.size(); ++i) {
    lone[i] =
        grid.occupied[i] && !taken[i] && horizontal[i] == 1 && vertical[i] == 1;
  }
  return lone;
}

// The diagonal runs of the 'lone' cells that are walls, added; returns how
// many lone cells are in no diagonal run either.
int AddDiagonalWalls(const OccupancyGrid& grid,
                     const std::vector<uint8_t>& lone,
                     const std::string& file_name,
                     internal::WallBuilder* walls) {
  const CellIndex index{grid.width, grid.height};
  std::vector<int> rising, falling;
  std::vector<Run> rises, falls;
  FindRuns(index, 1, 1, lone, &rising, &rises);
  FindRuns(index, 1, -1, lone, &falling, &falls);
  for (const Run& run : rises) {
    if (Keep(index, run, 1, 1, rising, falling)) {
      AddRunWall(grid, run, file_name, walls);
    }
  }
  for (const Run& run : falls) {
    if (Keep(index, run, 1, -1, falling, rising)) {
      AddRunWall(grid, run, file_name, walls);
    }
  }
  int isolated = 0;
  for (size_t i = 0; i < lone.size(); ++i) {
    isolated += lone[i] && rising[i] == 1 && falling[i] == 1 ? 1 : 0;
  }
  return isolated;
}

}  // namespace

// Walls from the grid's staircases, then from its horizontal and vertical
// runs, then from the diagonal runs of the cells left.
Map WallsFromGrid(const OccupancyGrid& grid, const std::string& file_name,
                  std::vector<std::string>* warnings) {
  CHECK_GT(grid.width, 0);
  CHECK_GT(grid.height, 0);
  CHECK_GT(grid.resolution_m, 0.0);
  CHECK_EQ(grid.occupied.size(), static_cast<size_t>(grid.width) * grid.height);
  CheckGridWithinLimit(grid, file_name);
  internal::WallBuilder walls(file_name, warnings);
  const std::vector<uint8_t> taken = AddStairWalls(grid, file_name, &walls);
  const std::vector<uint8_t> lone =
      AddAxisWalls(grid, taken, file_name, &walls);
  const int isolated = AddDiagonalWalls(grid, lone, file_name, &walls);
  if (isolated > 0) {
    walls.Warn(file_name, std::to_string(isolated) +
                              " isolated occupied cells skipped (no occupied "
                              "neighbour to make a wall with)");
  }
  Map map = walls.Finish(" (no two neighbouring occupied cells)",
                         " Is the resolution in metres per cell?");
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
    yaml.Fail("origin", "is beyond 1e8 m");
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
  CellRule rule;
  rule.mode = mode == "raw"     ? CellRule::Mode::kRaw
              : mode == "scale" ? CellRule::Mode::kScale
                                : CellRule::Mode::kTrinary;
  rule.negate = negate;
  rule.occupied_thresh = occupied_thresh;
  OccupancyGrid grid = ReadImageCells(image_path, rule);
  grid.resolution_m = resolution;
  // Cell (i, j) (column i, row j from the bottom) has its centre at
  // origin.xy + R(yaw) ((i + 0.5) r, (j + 0.5) r): the origin is the pose
  // of the grid's bottom-left corner, as nav_msgs/MapMetaData has it.
  grid.origin = Pose2(origin[0], origin[1], origin[2]);
  return WallsFromGrid(grid, image_path, warnings);
}

}  // namespace lrfcal
