// Work spread over threads: how many this process may use, and a loop
// whose iterations run on that many (each iteration's work must not depend
// on which thread runs it, so that results do not depend on the count).
#pragma once

#include <cstddef>
#include <functional>

namespace faisceau {

// The cores this process may run on: its CPU affinity mask, capped by its
// cgroup's CPU quota (cgroup v2 cpu.max, or v1 cfs_quota_us / period);
// at least 1.
int available_threads();

// Calls body(i) for i in [0, count) on `threads` threads (the caller's
// among them), handing out iterations in order as threads become free.
// The first exception a body throws is rethrown once all have stopped
// (the others take no new iteration).
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

// The same with state per thread: body(i, worker), worker in [0, threads)
// the one thread that runs it (the caller's is 0), so that each may keep
// its own scratch and counts. Returns how many workers ran (at least 1, at
// most `threads` and `count`).
std::size_t parallel_for(std::size_t count, int threads,
                         const std::function<void(std::size_t, std::size_t)>& body);

}  // namespace faisceau
