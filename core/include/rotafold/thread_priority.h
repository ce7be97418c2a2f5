#pragma once
// Background work must not take the processor from the user interface: on a 2-core machine two
// evaluation threads at the same priority as the GUI thread starve it for 30–75 ms at a time.

namespace rotafold {

// Lowers the scheduling priority of the calling thread (Linux: nice +10 for this thread only).
// Threads it starts afterwards inherit the lower priority. Best effort: does nothing where the
// system does not allow it.
void lowerThisThreadPriority();

}  // namespace rotafold
