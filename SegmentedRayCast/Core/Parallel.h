#pragma once
/// @file Parallel.h
/// @brief A small, deterministic parallel-for over std::thread.

#include <cstddef>
#include <functional>

#include "segrc_core_export.h"

namespace segrc
{

/// Number of worker threads ParallelFor uses; 0 (the default) means one per hardware thread.
SEGRC_CORE_EXPORT void SetThreadCount(unsigned count);
SEGRC_CORE_EXPORT unsigned GetThreadCount();

/// Runs body(i) for every i in [0, count), spread over GetThreadCount() threads.
///
/// Work items are handed out one at a time to whichever thread is free (items of uneven cost
/// balance out), and each item must write only to its own output slot, so the result never
/// depends on how many threads ran or which thread ran an item. An exception thrown by a body
/// stops the handing out and is rethrown on the calling thread after all threads have joined.
SEGRC_CORE_EXPORT void ParallelFor(std::size_t count, const std::function<void(std::size_t)>& body);

} // namespace segrc
