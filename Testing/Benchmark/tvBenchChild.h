// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvBenchChild.h
 * @brief Isolation of tetra-bench's work: each piece (one scene and method, or the sorts of
 *        one scene) runs in a child process that cannot take the tool down with it.
 *
 * The child is the tool itself re-executed (SelfExe, /proc/self/exe) with the caller's
 * worker arguments and "--worker-out FILE": it writes one JSON document to FILE and exits.
 * The parent waits at most a timeout; the child has its own process group, so a timeout
 * (SIGKILL) also ends whatever it started. Outcomes: "ok" (a JSON document came back),
 * "timeout", "crashed" (died of a signal, named in the reason), "error" (exited without a
 * document). SIGINT/SIGTERM of the parent kill the running child's group first.
 */
#ifndef tvBenchChild_h
#define tvBenchChild_h

#include "tvJson.h"

#include <string>
#include <vector>

namespace tv
{

struct WorkerOutcome
{
  std::string Status;      // ok, timeout, crashed, error
  std::string Reason;      // why, when not ok
  nlohmann::json Document; // the worker's JSON (ok only)
  int ExitCode = -1;       // when it exited
  double WallS = 0.0;
};

/// Run `exe args... --worker-out TMP` and wait at most timeoutS seconds.
WorkerOutcome RunWorkerProcess(
  const std::string& exe, const std::vector<std::string>& args, double timeoutS);

/// Kill the running worker's process group on SIGINT and SIGTERM (then die of the signal).
void KillWorkersOnSignal();

/// This executable's path (/proc/self/exe; argv0 when it cannot be read).
std::string SelfExe(const char* argv0);

} // namespace tv

#endif
