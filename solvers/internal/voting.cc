#include "solvers/internal/voting.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "core/map.h"
#include "solvers/internal/parallel.h"

namespace lrfcal {
namespace {

// Beams that vote. The paper back-projects every beam (§3.4); the cost is
// linear in their number and a position is fixed long before 361 beams, so
// an even subsample of the sweep votes (measured: 60 and 90 beams find the
// same poses on both shipped maps; 90 keeps a margin for clutter).
constexpr int kMaxVotingBeams = 90;
// Automatic cell: the map's area per metre of wall (about the spacing of its
// walls, which ICP's basin also scales with) over this. A beam's
// back-projected walls cross the true 2x2 block over at least a cell, and a
// random block over ~2/this of one on average, so the true block stands out
// by about this factor. Measured: 16 loses the true pose more often under
// clutter than 24 does.
constexpr double kCellsPerWallSpacing = 24.0;
// Voting map spacing, in samples per cell: the true position lies at least
// half a cell inside its 2x2 block, so any wall through it crosses the block
// over at least a cell and leaves a vote for every beam that sees it. More
// samples doubled the time and found the same poses.
constexpr double kVotingSamplesPerCell = 1.0;
// Cost caps for the automatic cell on huge or degenerate maps: accumulator
// cells (as MapIndex's grid), and votes over all headings (beams x samples
// x headings, about 1-2 ns each).
constexpr double kMaxCells = 1.0e6;
constexpr double kMaxVotes = 6.0e7;
// The sensor sees walls around it, so it sits inside the map's bounds; the
// margin keeps a 2x2 block around a position on the border inside the grid.
constexpr int kMarginCells = 2;
// Peaks kept per heading, and the early rejection of the merged peaks: only
// blocks with at least this fraction of the best count anywhere are refined
// and scored (the paper kept only the single densest cell).
constexpr int kPeaksPerHeading = 16;
constexpr double kKeepFraction = 0.5;
// Coarse peaks refined and scored, per candidate returned.
constexpr int kRefinedPeaksPerCandidate = 4;
// The second, finer vote around a coarse peak: cells of 1/kFineSubdivision
// of a coarse cell, over a window of kFineWindowCells coarse cells a side,
// at headings 1/kFineSubdivision of a coarse step apart within one step.
constexpr int kFineSubdivision = 4;
constexpr int kFineWindowCells = 3;

// A uniform grid of square cells over the map; cell (x, y) covers
// [origin + cell * (x, y), origin + cell * (x + 1, y + 1)).
struct Grid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 0.0;
  int width = 0;
  int height = 0;
};

Grid GridOver(const Bounds& bounds, double cell, int margin_cells) {
  Grid grid;
  grid.cell = cell;
  grid.origin = bounds.min - Eigen::Vector2d::Constant(margin_cells * cell);
  grid.width =
      static_cast<int>(std::ceil((bounds.max.x() - bounds.min.x()) / cell)) +
      2 * margin_cells + 1;
  grid.height =
      static_cast<int>(std::ceil((bounds.max.y() - bounds.min.y()) / cell)) +
      2 * margin_cells + 1;
  return grid;
}

// A dense 2x2 block of the coarse accumulator at one heading.
struct Peak {
  int count = 0;
  int heading = 0;  // index into the headings
  int x = 0;        // lower-left cell of the block
  int y = 0;
};

// More votes first; ties by heading, then cell, so that the order does not
// depend on which thread found the peak.
bool BetterPeak(const Peak& a, const Peak& b) {
  return std::make_tuple(-a.count, a.heading, a.y, a.x) <
         std::make_tuple(-b.count, b.heading, b.y, b.x);
}

// The automatic accumulator cell for 'map' (see kCellsPerWallSpacing),
// enlarged if needed so that the grid and the vote count stay bounded.
double AutoCellSize(const Map& map, double window_rad, double farthest_m,
                    int num_beams) {
  const Bounds b = map.bounds();
  const double area = (b.max.x() - b.min.x()) * (b.max.y() - b.min.y());
  const double length = map.TotalLength();
  double cell = area / (length * kCellsPerWallSpacing);
  cell = std::max(cell, std::sqrt(area / kMaxCells));
  // Votes = headings * beams * samples, with headings = 2 window / step =
  // window r_max / cell and samples = kVotingSamplesPerCell length / cell.
  cell = std::max(cell, std::sqrt(window_rad * farthest_m * num_beams *
                                  kVotingSamplesPerCell * length / kMaxVotes));
  // Collinear walls have no area, and a scan of zero ranges no step, to
  // derive a cell from: a grid of about kMaxCells cells then.
  if (!(cell > 0.0)) cell = length / std::sqrt(kMaxCells);
  return cell;
}

// The headings voted at: the guess, then steps of 'step' either side up to
// 'window' (the whole turn when the window covers it).
std::vector<double> HeadingsToTry(double guess, double window, double step) {
  std::vector<double> headings;
  if (2.0 * window >= 2.0 * M_PI) {
    const int n = std::max(1, static_cast<int>(std::ceil(2.0 * M_PI / step)));
    for (int k = 0; k < n; ++k) {
      headings.push_back(NormalizeAngle(guess - M_PI + 2.0 * M_PI * k / n));
    }
    return headings;
  }
  const int n = static_cast<int>(std::ceil(window / step));
  for (int k = -n; k <= n; ++k) {
    headings.push_back(
        NormalizeAngle(guess + std::clamp(k * step, -window, window)));
  }
  return headings;
}

// The coarse vote at one heading (paper §3.4): every beam 'beams_cells'
// (sensor frame, in cells), rotated by 'heading', back-projected from every
// map sample 'map_x', 'map_y' (grid frame, in cells) votes for the cell
// holding m - R v. 'votes' is the grid's accumulator, overwritten. Returns
// the best 2x2 blocks that are local maxima: summing 2x2 makes the true
// position count fully even when its votes straddle a cell border.
std::vector<Peak> VoteAtHeading(const std::vector<Eigen::Vector2d>& beams_cells,
                                const std::vector<float>& map_x,
                                const std::vector<float>& map_y, double heading,
                                int heading_index, const Grid& grid,
                                std::vector<int32_t>* votes,
                                std::vector<int32_t>* blocks) {
  const int w = grid.width, h = grid.height;
  std::fill(votes->begin(), votes->end(), 0);
  int32_t* v = votes->data();
  const Eigen::Matrix2d rotation = Pose2(0.0, 0.0, heading).rotation();
  const size_t num_map = map_x.size();
  const float fw = static_cast<float>(w), fh = static_cast<float>(h);
  for (const Eigen::Vector2d& beam : beams_cells) {
    // Rotate once per beam; the inner loop is a subtraction and a lookup.
    const Eigen::Vector2d d = rotation * beam;
    const float dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y());
    for (size_t i = 0; i < num_map; ++i) {
      const float fx = map_x[i] - dx;
      const float fy = map_y[i] - dy;
      if (fx >= 0.0f && fy >= 0.0f && fx < fw && fy < fh) {
        // Non-negative, so truncation is floor.
        ++v[static_cast<int>(fy) * w + static_cast<int>(fx)];
      }
    }
  }

  // 2x2 block sums; block (x, y) covers cells x..x+1, y..y+1.
  const int bw = w - 1, bh = h - 1;
  int32_t* b = blocks->data();
  for (int y = 0; y < bh; ++y) {
    const int32_t* row = v + y * w;
    const int32_t* next = row + w;
    for (int x = 0; x < bw; ++x) {
      b[y * bw + x] = row[x] + row[x + 1] + next[x] + next[x + 1];
    }
  }

  // The kPeaksPerHeading best local maxima. A block equal to an earlier
  // neighbour (raster order) is not a maximum, so a plateau yields one peak.
  std::vector<Peak> peaks;
  int threshold = 1;  // a peak needs a vote; once full, it must beat the last
  for (int y = 0; y < bh; ++y) {
    for (int x = 0; x < bw; ++x) {
      const int32_t c = b[y * bw + x];
      if (c < threshold) continue;
      bool maximum = true;
      for (int ny = std::max(0, y - 1);
           ny <= std::min(bh - 1, y + 1) && maximum; ++ny) {
        for (int nx = std::max(0, x - 1); nx <= std::min(bw - 1, x + 1); ++nx) {
          const int32_t n = b[ny * bw + nx];
          const bool earlier = ny < y || (ny == y && nx < x);
          if (n > c || (earlier && n == c)) {
            maximum = false;
            break;
          }
        }
      }
      if (!maximum) continue;
      Peak p;
      p.count = c;
      p.heading = heading_index;
      p.x = x;
      p.y = y;
      peaks.insert(std::upper_bound(peaks.begin(), peaks.end(), p, BetterPeak),
                   p);
      if (static_cast<int>(peaks.size()) > kPeaksPerHeading) peaks.pop_back();
      if (static_cast<int>(peaks.size()) == kPeaksPerHeading) {
        threshold = peaks.back().count + 1;
      }
    }
  }
  return peaks;
}

// Map samples bucketed by the coarse cells, for the fine vote's local
// lookups: the samples of bucket k are points[start[k] .. start[k + 1]).
struct BucketedMap {
  Grid grid;
  std::vector<int> start;
  std::vector<Eigen::Vector2d> points;
};

BucketedMap BucketMap(const SampledMap& sampled, const Grid& grid) {
  BucketedMap bucketed;
  bucketed.grid = grid;
  const size_t num_buckets = static_cast<size_t>(grid.width) * grid.height;
  std::vector<int> bucket_of(sampled.points.size());
  bucketed.start.assign(num_buckets + 1, 0);
  for (size_t i = 0; i < sampled.points.size(); ++i) {
    const Eigen::Vector2d g = (sampled.points[i] - grid.origin) / grid.cell;
    const int x =
        std::clamp(static_cast<int>(std::floor(g.x())), 0, grid.width - 1);
    const int y =
        std::clamp(static_cast<int>(std::floor(g.y())), 0, grid.height - 1);
    bucket_of[i] = y * grid.width + x;
    ++bucketed.start[bucket_of[i] + 1];
  }
  for (size_t k = 0; k < num_buckets; ++k) {
    bucketed.start[k + 1] += bucketed.start[k];
  }
  bucketed.points.resize(sampled.points.size());
  std::vector<int> fill(bucketed.start.begin(), bucketed.start.end() - 1);
  for (size_t i = 0; i < sampled.points.size(); ++i) {
    bucketed.points[fill[bucket_of[i]]++] = sampled.points[i];
  }
  return bucketed;
}

// The second vote around 'center' at headings 'heading' +- 'step': the same
// back-projection of 'beams' (sensor frame), into cells kFineSubdivision
// times smaller, looking up only the map samples that can land in the
// window. Returns the pose of the densest fine 2x2 block (the mean of its
// votes), which places the candidate well within a cell and a step.
Pose2 RefinePeak(const std::vector<Eigen::Vector2d>& beams,
                 const BucketedMap& map, const Eigen::Vector2d& center,
                 double heading, double step) {
  const Grid& buckets = map.grid;
  const int g = kFineWindowCells * kFineSubdivision;
  const double fine = buckets.cell / kFineSubdivision;
  const double side = kFineWindowCells * buckets.cell;
  const Eigen::Vector2d window_min =
      center - Eigen::Vector2d::Constant(side / 2);
  std::vector<int> counts(g * g);
  std::vector<Eigen::Vector2d> sums(g * g);

  int best_count = 0;
  Pose2 best(center, heading);
  // The coarse heading first, then outward, so that ties keep the nearest.
  for (int i = 0; i <= 2 * kFineSubdivision; ++i) {
    const int k = (i % 2 == 0 ? 1 : -1) * ((i + 1) / 2);
    const double h = heading + k * step / kFineSubdivision;
    const Eigen::Matrix2d rotation = Pose2(0.0, 0.0, h).rotation();
    std::fill(counts.begin(), counts.end(), 0);
    std::fill(sums.begin(), sums.end(), Eigen::Vector2d::Zero());
    for (const Eigen::Vector2d& p : beams) {
      // Samples m with m - R p inside the window lie in the window moved by
      // R p: a few buckets.
      const Eigen::Vector2d d = rotation * p;
      const Eigen::Vector2d lo =
          (window_min + d - buckets.origin) / buckets.cell;
      const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
      const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
      const int x1 =
          std::min(buckets.width - 1,
                   static_cast<int>(std::floor(lo.x())) + kFineWindowCells);
      const int y1 =
          std::min(buckets.height - 1,
                   static_cast<int>(std::floor(lo.y())) + kFineWindowCells);
      for (int by = y0; by <= y1; ++by) {
        for (int bx = x0; bx <= x1; ++bx) {
          const int bucket = by * buckets.width + bx;
          for (int j = map.start[bucket]; j < map.start[bucket + 1]; ++j) {
            const Eigen::Vector2d q = map.points[j] - d - window_min;
            const double fx = q.x() / fine, fy = q.y() / fine;
            if (fx >= 0.0 && fy >= 0.0 && fx < g && fy < g) {
              const int cell = static_cast<int>(fy) * g + static_cast<int>(fx);
              ++counts[cell];
              sums[cell] += q;
            }
          }
        }
      }
    }
    for (int y = 0; y + 1 < g; ++y) {
      for (int x = 0; x + 1 < g; ++x) {
        const int c = y * g + x;
        const int count =
            counts[c] + counts[c + 1] + counts[c + g] + counts[c + g + 1];
        if (count > best_count) {
          best_count = count;
          const Eigen::Vector2d sum =
              sums[c] + sums[c + 1] + sums[c + g] + sums[c + g + 1];
          best = Pose2(window_min + sum / count, h);
        }
      }
    }
  }
  return best;
}

// What VoteForPose and VotesAtHeading share: the voting beams, the
// accumulator grid and the coarse map samples, in cells.
struct VotingSetup {
  std::vector<Eigen::Vector2d> beams;  // sensor frame, metres
  double farthest = 0.0;               // range of the farthest beam
  Grid grid;
  std::vector<float> map_x, map_y;           // coarse samples, grid cells
  std::vector<Eigen::Vector2d> beams_cells;  // 'beams' in cells
};

VotingSetup PrepareVoting(const std::vector<Eigen::Vector2d>& points_sensor,
                          const Map& map, const VotingOptions& options) {
  VotingSetup setup;
  setup.beams = Subsample(points_sensor, kMaxVotingBeams);
  for (const Eigen::Vector2d& p : setup.beams)
    setup.farthest = std::max(setup.farthest, p.norm());

  const double cell =
      options.cell_size_m > 0.0
          ? options.cell_size_m
          : AutoCellSize(map, options.heading_window_rad, setup.farthest,
                         static_cast<int>(setup.beams.size()));
  setup.grid = GridOver(map.bounds(), cell, kMarginCells);
  // A coarse map for voting: the vote count is beams x samples per heading,
  // so one sample per cell rather than the index's 50 per metre (the paper
  // had to drop to 5 per metre to finish in 212-1143 s, §5.2, Table 1).
  const SampledMap coarse = map.Sample(kVotingSamplesPerCell / cell);
  setup.map_x.reserve(coarse.points.size());
  setup.map_y.reserve(coarse.points.size());
  for (const Eigen::Vector2d& m : coarse.points) {
    const Eigen::Vector2d g = (m - setup.grid.origin) / cell;
    setup.map_x.push_back(static_cast<float>(g.x()));
    setup.map_y.push_back(static_cast<float>(g.y()));
  }
  setup.beams_cells.reserve(setup.beams.size());
  for (const Eigen::Vector2d& p : setup.beams)
    setup.beams_cells.push_back(p / cell);
  return setup;
}

// The peaks of the vote at each of 'headings', by heading.
std::vector<std::vector<Peak>> VoteAtHeadings(
    const VotingSetup& setup, const std::vector<double>& headings,
    int num_threads) {
  const Grid& grid = setup.grid;
  const int num_headings = static_cast<int>(headings.size());
  // Headings in contiguous chunks, one accumulator per chunk reused across
  // its headings; each heading writes only its own peaks.
  const int threads = ResolveThreads(num_threads);
  const int num_chunks = std::min(num_headings, 4 * threads);
  std::vector<std::vector<Peak>> peaks_at(num_headings);
  const size_t num_cells = static_cast<size_t>(grid.width) * grid.height;
  const size_t num_blocks =
      static_cast<size_t>(grid.width - 1) * (grid.height - 1);
  ParallelFor(num_chunks, num_threads, [&](int chunk) {
    std::vector<int32_t> votes(num_cells), blocks(num_blocks);
    const int begin = static_cast<int>(static_cast<int64_t>(chunk) *
                                       num_headings / num_chunks);
    const int end = static_cast<int>(static_cast<int64_t>(chunk + 1) *
                                     num_headings / num_chunks);
    for (int k = begin; k < end; ++k) {
      peaks_at[k] = VoteAtHeading(setup.beams_cells, setup.map_x, setup.map_y,
                                  headings[k], k, grid, &votes, &blocks);
    }
  });
  return peaks_at;
}

// Early rejection: only peaks within kKeepFraction of the densest block
// anywhere; then one per pose (the same pose peaks again within a couple
// of cells and steps), best first, up to the refinement budget. 'peaks'
// sorted by BetterPeak, not empty.
std::vector<Peak> KeepPeaks(const std::vector<Peak>& peaks,
                            int max_candidates) {
  const int min_count = static_cast<int>(
      std::ceil(kKeepFraction * static_cast<double>(peaks.front().count)));
  const size_t max_refined =
      static_cast<size_t>(kRefinedPeaksPerCandidate) * max_candidates;
  std::vector<Peak> kept;
  for (const Peak& p : peaks) {
    if (p.count < min_count || kept.size() >= max_refined) break;
    const bool duplicate =
        std::any_of(kept.begin(), kept.end(), [&](const Peak& k) {
          return std::abs(k.heading - p.heading) <= 2 &&
                 std::abs(k.x - p.x) <= 2 && std::abs(k.y - p.y) <= 2;
        });
    if (!duplicate) kept.push_back(p);
  }
  return kept;
}

}  // namespace

bool VotingOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(heading_window_rad >= 0.0 && heading_window_rad <= M_PI)) {
    return fail("heading_window_rad must be in [0, pi]");
  }
  if (!(cell_size_m >= 0.0 && std::isfinite(cell_size_m))) {
    return fail("cell_size_m must be >= 0 (0: automatic)");
  }
  if (max_candidates < 1) return fail("max_candidates must be >= 1");
  if (num_threads < 0) return fail("num_threads must be >= 0 (0: every core)");
  if (!(truncation_m > 0.0 && std::isfinite(truncation_m))) {
    return fail("truncation_m must be positive");
  }
  return true;
}

std::vector<Candidate> VoteForPose(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    double heading_guess_rad, const VotingOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(std::isfinite(heading_guess_rad));
  if (points_sensor.empty()) return {};
  const Map& map = index.map();

  const VotingSetup setup = PrepareVoting(points_sensor, map, options);
  const std::vector<Eigen::Vector2d>& beams = setup.beams;
  const double farthest = setup.farthest;
  const Grid& grid = setup.grid;
  const double cell = grid.cell;
  // Headings over the whole window: the paper voted at the guess alone
  // (§3.4) and missed by 6-9 m with guesses 10-17 degrees off (Table 1).
  // Half a step of heading error moves the farthest end point by one cell,
  // which the 2x2 blocks absorb for most beams; the fine vote then resolves
  // the heading within the step.
  const double step = farthest > 0.0 ? 2.0 * cell / farthest : 2.0 * M_PI;
  const std::vector<double> headings =
      HeadingsToTry(heading_guess_rad, options.heading_window_rad, step);
  const std::vector<std::vector<Peak>> peaks_at =
      VoteAtHeadings(setup, headings, options.num_threads);

  std::vector<Peak> peaks;
  for (const std::vector<Peak>& at : peaks_at) {
    peaks.insert(peaks.end(), at.begin(), at.end());
  }
  if (peaks.empty()) return {};
  std::sort(peaks.begin(), peaks.end(), BetterPeak);
  const std::vector<Peak> kept = KeepPeaks(peaks, options.max_candidates);

  // Each kept peak: a finer vote for its position and heading within a cell
  // and a step, then the score on the whole scan. Two map samples per fine
  // cell, bucketed by coarse cell.
  const BucketedMap fine_map =
      BucketMap(map.Sample(2.0 * kFineSubdivision / cell), grid);
  std::vector<Candidate> candidates(kept.size());
  ParallelFor(static_cast<int>(kept.size()), options.num_threads, [&](int i) {
    const Peak& p = kept[i];
    // The centre of the block: the corner shared by its four cells.
    const Eigen::Vector2d center =
        grid.origin + cell * Eigen::Vector2d(p.x + 1, p.y + 1);
    Candidate& c = candidates[i];
    c.pose = RefinePeak(beams, fine_map, center, headings[p.heading], step);
    c.score = TruncatedMeanSquaredError(points_sensor, c.pose, index,
                                        options.truncation_m);
    c.method = "voting";
  });
  return SelectDistinct(std::move(candidates), options.max_candidates,
                        Separation());
}

VoteGrid VotesAtHeading(const std::vector<Eigen::Vector2d>& points_sensor,
                        const MapIndex& index, double heading_rad,
                        const VotingOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(std::isfinite(heading_rad));
  VoteGrid result;
  result.heading_rad = heading_rad;
  if (points_sensor.empty()) return result;
  const VotingSetup setup = PrepareVoting(points_sensor, index.map(), options);
  const Grid& grid = setup.grid;
  result.origin = grid.origin;
  result.cell_m = grid.cell;
  result.width = grid.width;
  result.height = grid.height;
  result.votes.assign(static_cast<size_t>(grid.width) * grid.height, 0);
  std::vector<int32_t> blocks(static_cast<size_t>(grid.width - 1) *
                              (grid.height - 1));
  VoteAtHeading(setup.beams_cells, setup.map_x, setup.map_y, heading_rad, 0,
                grid, &result.votes, &blocks);
  return result;
}

}  // namespace lrfcal
