#pragma once
// `vibrobed analyze RUN_DIR`: the paper's measures of structured bubbling from the
// depth-averaged void fraction frames a run recorded (probe/void_fraction_map): the correlation
// coefficient CC (paper eq. 12, section 2.5), bubble size and horizontal spacing, a strip of
// frames over two periods. Results go to RUN_DIR/analysis/{summary.txt, analysis.h5, strip.png}.
#include <iosfwd>
#include <string>

#include "components/analysis/bubbles.hpp"
#include "components/analysis/correlation.hpp"

namespace vb::analysis {

struct AnalyzeOptions {
  std::string run_dir;
  std::string probe;  // group in probes.h5; empty: the first one holding void_fraction frames
  CcProtocol cc;      // lag, window, segments, region of interest
  BubbleOptions bubbles;
  int strip_frames = 8;  // frames in the strip, spread over one lag (two periods)
};

// Exit code: 0 done, 2 the run has no frames or cannot be read (message on `log`).
int analyze_run(const AnalyzeOptions& options, std::ostream& log);

}  // namespace vb::analysis
