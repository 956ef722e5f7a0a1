#include "engine/common/allocator_tuning.hpp"

#include <malloc.h>

namespace tkasim {

bool keepFreedMemoryInProcess() {
  constexpr int kMmapThreshold_B = 32 * 1024 * 1024;
  constexpr int kTrimThreshold_B = 256 * 1024 * 1024;
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, kMmapThreshold_B) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, kTrimThreshold_B) == 1;
  return mmap_set && trim_set;
}

}  // namespace tkasim
