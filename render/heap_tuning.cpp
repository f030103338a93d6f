// Heap settings for the software renderer (render/gl_context.h).
#include <malloc.h>

#include "render/gl_context.h"

namespace vibrobed::render {

void keepFreedHeapMapped() {
  static const bool once = [] {
    // llvmpipe allocates and frees its vertex and bin buffers on every draw; with glibc's defaults the
    // freed memory goes back to the kernel and the next frame faults it in again, page by page. On the
    // 2-core VM that was half of a 30,000-particle frame (71 -> 28 CPU ms at 1280 x 720,
    // docs/benchmarks.md). Keeping up to 512 MB of freed heap and serving blocks up to 32 MB (glibc's
    // largest mmap threshold) from the heap removes those faults; it only raises the resident size.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)once;
}

}  // namespace vibrobed::render
