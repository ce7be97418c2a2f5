#pragma once
// A minimal fork–join loop over the cores for the core's independent jobs (the frames of a
// motion, the starts of a shape search).

#include <atomic>
#include <functional>

namespace rotafold {

// Runs job(index, worker) for index = 0 … count − 1 on `threads` threads (worker 0 is the
// caller's); stops handing out jobs when `cancel` is set. Returns whether every job ran (false
// when cancelled). The first exception is rethrown after all workers stopped.
bool parallelFor(int count, int threads, const std::atomic<bool>* cancel,
                 const std::function<void(int index, int worker)>& job);

// `requested` when positive, else one per core.
int threadCount(int requested);

}  // namespace rotafold
