// Byte archive of checkpoints (sim/archive.h).
#include "sim/archive.h"

namespace vibrobed::sim {

void ArchiveReader::tag(const char (&name)[5]) {
  need(4);
  if (std::memcmp(bytes_.data() + pos_, name, 4) != 0)
    throw CheckpointError(std::string("checkpoint: section '") + name + "' not found where expected (a file from another vibrobed version?)");
  pos_ += 4;
}

std::uint64_t fnv1a(const void* data, size_t bytes, std::uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

}  // namespace vibrobed::sim
