// The checkpoint file of `vibrobed run --checkpoint-every S` / `--resume` (DIR/checkpoint.bin):
// a header (magic, scene fingerprint, payload size), the payload (sim/checkpoint.h archive of the
// run's progress, the simulation and the analyses) and its checksum; written atomically.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace vibrobed::app {

// FNV-1a of the scene file's bytes and the --set overrides except time.end (a resumed run may run
// longer): a checkpoint only resumes the scene that wrote it.
std::uint64_t sceneFingerprint(const std::string& scenePath, const std::vector<std::string>& sets);

// temp file + rename: an interrupted write leaves the previous checkpoint intact
void writeCheckpointFile(const std::string& path, std::uint64_t fingerprint, const std::string& payload);

// Throws std::runtime_error naming what is wrong: missing, truncated, corrupt, another scene.
std::string readCheckpointFile(const std::string& path, std::uint64_t fingerprint);

}  // namespace vibrobed::app
