#include "rotafold/parallel.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rotafold {

bool parallelFor(int count, int threads, const std::atomic<bool>* cancel,
                 const std::function<void(int, int)>& job) {
    std::atomic<int> next{0}, completed{0};
    std::atomic<bool> stop{false};
    std::exception_ptr failure;
    std::mutex failureMutex;
    auto work = [&](int worker) {
        for (;;) {
            if (stop.load(std::memory_order_relaxed) ||
                (cancel != nullptr && cancel->load(std::memory_order_relaxed))) {
                return;
            }
            const int index = next.fetch_add(1, std::memory_order_relaxed);
            if (index >= count) {
                return;
            }
            try {
                job(index, worker);
                completed.fetch_add(1, std::memory_order_relaxed);
            } catch (...) {
                const std::lock_guard lock(failureMutex);
                if (!failure) {
                    failure = std::current_exception();
                }
                stop = true;
            }
        }
    };
    const int workers = std::max(1, std::min(threads, count));
    {
        std::vector<std::jthread> pool;
        for (int w = 1; w < workers; ++w) {
            pool.emplace_back(work, w);
        }
        work(0);
    }  // joins
    if (failure) {
        std::rethrow_exception(failure);
    }
    return completed.load() == count;
}

int threadCount(int requested) {
    if (requested > 0) {
        return requested;
    }
    return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace rotafold
