#include "common/nn/malloc_tuning.h"

#include <malloc.h>

namespace lcerl::nn {

void TuneMallocForTraining() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
}

}  // namespace lcerl::nn
