// `vibrobed run`: a headless run of a scene writing stats.csv and summary.json.
#pragma once
#include <string>
#include <vector>

#include "app/frame_output.h"
#include "app/piv_output.h"

namespace vibrobed::app {

struct RunOptions {
  std::string scene;                 // preset name or path
  std::vector<std::string> sets;     // --set key=value
  double time = -1;                  // --time, overrides time.end when >= 0
  std::string out;                   // --out, default out/<scene stem>
  int threads = 2;                   // --threads
  bool quiet = false;                // no progress line
  double progressEvery = -1;         // --progress-every [s] of wall time; < 0: 1 on a terminal, 30 into a file
  double checkpointEvery = 0;        // --checkpoint-every [s] simulated; 0 = no checkpoints
  bool resume = false;               // --resume from <out>/checkpoint.bin
  bool reanalyse = false;            // --reanalyse: summary.json and analyses from <out>/checkpoint.bin
  FrameOptions frames;               // --frames/--fps/--size/--movie/--phase-locked (app/frame_output.h)
  PivRunOptions piv;                 // --piv, --piv-cycles, ... (app/piv_output.h)
};

// Returns the process exit code: 0 done, 3 unstable (files complete, diagnosis printed),
// 128 + signal when SIGINT / SIGTERM stopped a checkpointing run (checkpoint written).
int runHeadless(const RunOptions& options);

// A line for stderr during a run ("vibrobed: notice: ..."): ends the progress line first if one
// is open, so the notice starts on its own line and the progress goes on below it.
void printRunNotice(const std::string& line);

}  // namespace vibrobed::app
