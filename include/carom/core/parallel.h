// Independent jobs spread over worker threads: parallelFor(n, jobs, fn) calls fn(i) once for
// every i in [0, n), on at most `jobs` threads (the caller's among them), and returns when all
// are done. Jobs are handed out in index order; each writes only its own slot, so the result
// never depends on the number of threads or on their timing. The first exception a job throws is
// rethrown in the caller after every job has stopped. The workers are kept between calls (a fit
// hands out a few shots thousands of times a second); a parallelFor inside a job runs serially.
#pragma once
#include <cstddef>
#include <functional>

namespace carom {

// The machine's cores (at least 1): the default of every --jobs.
int hardwareJobs();

// Calls job(i) for i in [0, n) on up to `jobs` threads.
void parallelFor(size_t n, int jobs, const std::function<void(size_t)>& job);

}  // namespace carom
