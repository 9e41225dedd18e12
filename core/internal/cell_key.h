#ifndef LRFCAL_CORE_INTERNAL_CELL_KEY_H_
#define LRFCAL_CORE_INTERNAL_CELL_KEY_H_

#include <cstdint>

namespace lrfcal {
namespace internal {

// A sparse grid's cell (ix, iy) as one hash key. Unsigned, as shifting a
// negative index is undefined (UBSan caught it, three times, in three
// copies of this line); cells of a map within kMaxCoordinateM at any
// useful cell size fit 32 bits each.
inline uint64_t CellKey(int64_t ix, int64_t iy) {
  return (static_cast<uint64_t>(ix) << 32) ^
         static_cast<uint32_t>(static_cast<uint64_t>(iy));
}

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_CELL_KEY_H_
