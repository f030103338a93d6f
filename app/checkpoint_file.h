// The checkpoint file of `vibrobed run --checkpoint-every S` / `--resume` (DIR/checkpoint.bin) and
// of the GUI's Save state / Load state: a header (magic, scene fingerprint, payload size), the
// payload (an archive: the run's progress or the GUI's controls, the simulation of sim/checkpoint.h,
// a run's analyses) and its checksum; written atomically.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace vibrobed::app {

// The payload of a `vibrobed run` checkpoint starts with the section "RUNP" holding this: what the
// run loop needs beside the simulation (sim/checkpoint.h) and the analyses that follow it. The GUI's
// saved states start with "GUIS" and the sim::Controls of the session instead (app/gui_session.h).
struct RunProgress {
  double runStart = 0;         // [s] state time the first segment started at (frame schedule)
  double nextOutput = 0;       // [s] next stats.csv row
  double checkpointEvery = 0;  // [s] simulated time between checkpoints
  int statsRows = 0;
  int framesWritten = 0;
};

// FNV-1a of the parsed scene with the --set overrides applied, without time.end (a resumed run may
// run longer): a checkpoint only resumes the scene that wrote it, while comments and layout of the
// scene file may change. Throws SceneError if the scene cannot be read.
std::uint64_t sceneFingerprint(const std::string& scenePath, const std::vector<std::string>& sets);

// temp file + rename: an interrupted write leaves the previous checkpoint intact
void writeCheckpointFile(const std::string& path, std::uint64_t fingerprint, const std::string& payload);

// The payload. Throws std::runtime_error "CONTEXT: PATH: what is wrong": missing, truncated,
// corrupt, another scene.
std::string readCheckpointFile(const std::string& path, std::uint64_t fingerprint, const std::string& context);

// The simulated time [s] of a `vibrobed run` checkpoint's payload: where --resume starts from.
// Throws sim::CheckpointError when the payload is not a run's.
double runCheckpointTime(const std::string& payload);

}  // namespace vibrobed::app
