// SPDX-License-Identifier: BSD-3-Clause
#include "tvBenchChild.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace tv
{
namespace
{
/// The worker running now: killed with its group when the parent is interrupted.
volatile sig_atomic_t CurrentChild = 0;

void OnSignal(int sig)
{
  if (CurrentChild > 0)
  {
    kill(-static_cast<pid_t>(CurrentChild), SIGKILL);
  }
  signal(sig, SIG_DFL);
  raise(sig);
}
} // namespace

void KillWorkersOnSignal()
{
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
}

std::string SelfExe(const char* argv0)
{
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0)
  {
    buf[n] = 0;
    return buf;
  }
  return argv0 ? argv0 : "";
}

WorkerOutcome RunWorkerProcess(
  const std::string& exe, const std::vector<std::string>& workerArgs, double timeoutS)
{
  WorkerOutcome o;
  char tmpl[] = "/tmp/tetra-bench-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0)
  {
    o.Status = "error";
    o.Reason = "cannot create a temporary file";
    return o;
  }
  close(fd);
  const std::string out = tmpl;
  std::vector<std::string> args = { exe };
  args.insert(args.end(), workerArgs.begin(), workerArgs.end());
  args.insert(args.end(), { "--worker-out", out });
  std::vector<char*> argv;
  for (auto& s : args)
  {
    argv.push_back(const_cast<char*>(s.c_str()));
  }
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0)
  {
    std::remove(out.c_str());
    o.Status = "error";
    o.Reason = "fork failed";
    return o;
  }
  if (pid == 0)
  {
    setpgid(0, 0); // its own group: a timeout kills whatever it started too
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  CurrentChild = pid;
  int status = 0;
  bool timedOut = false;
  for (;;)
  {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid)
    {
      break;
    }
    const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeoutS)
    {
      timedOut = true;
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  CurrentChild = 0;
  o.WallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (timedOut)
  {
    o.Status = "timeout";
    o.Reason = "no result within --timeout-s " + std::to_string(static_cast<int>(timeoutS)) + " s";
  }
  else if (WIFSIGNALED(status))
  {
    const int sig = WTERMSIG(status);
    o.Status = "crashed";
    o.Reason =
      std::string("worker died of signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  else
  {
    o.ExitCode = WEXITSTATUS(status);
    try
    {
      std::ifstream f(out);
      o.Document = nlohmann::json::parse(f);
      o.Status = "ok";
    }
    catch (const std::exception&)
    {
      o.Status = "error";
      o.Reason = "worker exited with status " + std::to_string(o.ExitCode) + " and no result";
    }
  }
  std::remove(out.c_str());
  return o;
}

} // namespace tv
