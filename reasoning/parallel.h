// The one thread pool: a parallel for over independent items, used by
// `motive reason` (demos) and `motive eval` (split × method pairs).
#pragma once

#include <cstddef>
#include <functional>

namespace motive {

/// Runs body(i) for every i in [0, n) on at most `jobs` threads (the calling
/// thread is one of them), each taking the next index not yet taken. Every
/// index is run even after a body threw; the first exception is then
/// rethrown on the calling thread.
void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& body);

/// `jobs` when it is positive, else the machine's cores (at least one): the
/// default of every command's --jobs.
int JobsOrAllCores(int jobs);

}  // namespace motive
