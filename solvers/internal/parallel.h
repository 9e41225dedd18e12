#ifndef LRFCAL_SOLVERS_INTERNAL_PARALLEL_H_
#define LRFCAL_SOLVERS_INTERNAL_PARALLEL_H_

#include <functional>

namespace lrfcal {

// The number of threads to use for 'requested' (0: every core).
int ResolveThreads(int requested);

// Runs 'task(i)' once for every i in [0, n), on up to 'num_threads' threads
// (0: every core), and returns when all are done. Indices are handed out
// dynamically; a task must write only outputs of its own index, which keeps
// results identical for any thread count.
void ParallelFor(int n, int num_threads, const std::function<void(int)>& task);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_PARALLEL_H_
