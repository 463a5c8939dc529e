// Execution options as the tests set them: a fault hook, or key frames, alone.
#pragma once

#include "simulation/verifier.h"

namespace nr {

inline ExecutionOptions withFaults(FaultHook* faults) {
  ExecutionOptions o;
  o.faults = faults;
  return o;
}

inline ExecutionHooks withFrames(FrameHook frames) {
  ExecutionHooks h;
  h.frames = std::move(frames);
  return h;
}

}  // namespace nr
