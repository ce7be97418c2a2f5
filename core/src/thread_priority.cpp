#include "rotafold/thread_priority.h"

#include <sys/resource.h>
#include <unistd.h>

namespace rotafold {

void lowerThisThreadPriority() {
#if defined(__linux__)
    // On Linux the nice value belongs to the thread (setpriority with its thread id), and a new
    // thread copies its creator's: the worker threads of the evaluation inherit it.
    constexpr int kBackgroundNice = 10;
    const int current = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
    if (current < kBackgroundNice) {
        (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kBackgroundNice);
    }
#endif
}

}  // namespace rotafold
