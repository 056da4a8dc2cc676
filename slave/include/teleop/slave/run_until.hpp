#pragma once
/// @file
/// How the slave's executables end a run: after its duration, or earlier on SIGINT / SIGTERM,
/// always through the same orderly shutdown (stop the loop, flush the log, print the summary).

namespace teleop::slave {

/// Blocks SIGINT and SIGTERM in the calling thread and in every thread it starts afterwards,
/// so that WaitForEndOfRun() receives them. Call first in main(), before any thread starts.
void BlockTerminationSignals() noexcept;

/// Waits until `duration_s` has passed on CLOCK_MONOTONIC or SIGINT / SIGTERM arrives.
/// `duration_s` = +infinity waits for a signal only. Returns true when a signal ended the wait.
/// Not real-time: for the main thread.
bool WaitForEndOfRun(double duration_s) noexcept;

}  // namespace teleop::slave
