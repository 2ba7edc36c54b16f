// SPDX-License-Identifier: BSD-3-Clause
#include "tvTetGenRun.h"

#include "tetgen.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <new>
#include <thread>

#ifndef _WIN32
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#define TV_TETGEN_FORK 1
#endif

namespace tv
{
namespace
{
// TetGen keeps global state (its exact predicates) and prints to stdout: one run at a time.
std::mutex TetGenMutex;

const char* FailureName(int code)
{
  switch (code)
  {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "the surface intersects itself";
    case 4:
      return "a very small input feature size (see switch T)";
    case 5:
      return "two very close input facets";
    case 10:
      return "an input error";
    default:
      return "an unknown failure";
  }
}

/// Calls TetGen; 0 on success, TetGen's code (or -1 for the switches, -2 for memory, -3 for
/// another exception) on failure.
int Call(tetgenio& in, const std::string& switches, tetgenio& out)
{
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  try
  {
    tetgenbehavior b;
    if (!b.parse_commandline(sw.data()))
    {
      return -1;
    }
    tetrahedralize(&b, &in, &out);
  }
  catch (int code)
  {
    return code > 0 ? code : 2;
  }
  catch (const std::bad_alloc&)
  {
    return -2;
  }
  catch (...)
  {
    return -3;
  }
  return 0;
}

std::string Describe(int code, const std::string& switches)
{
  switch (code)
  {
    case -1:
      return "TetGen rejected the switches '" + switches + "'";
    case -2:
      return "TetGen ran out of memory";
    case -3:
      return "TetGen failed with an exception";
    default:
      return "TetGen failed (code " + std::to_string(code) + ": " + FailureName(code) + ")";
  }
}

void CopyOut(const tetgenio& out, TetGenMesh& mesh)
{
  const int base = out.firstnumber;
  mesh.Corners = out.numberofcorners > 0 ? out.numberofcorners : 4;
  mesh.Points.assign(out.pointlist, out.pointlist + 3 * static_cast<size_t>(out.numberofpoints));
  const size_t nt = static_cast<size_t>(out.numberoftetrahedra > 0 ? out.numberoftetrahedra : 0);
  mesh.Tets.resize(nt * mesh.Corners);
  for (size_t i = 0; i < mesh.Tets.size(); ++i)
  {
    mesh.Tets[i] = out.tetrahedronlist[i] - base;
  }
  mesh.NumberOfAttributes = out.tetrahedronattributelist ? out.numberoftetrahedronattributes : 0;
  if (mesh.NumberOfAttributes > 0)
  {
    mesh.Attributes.assign(out.tetrahedronattributelist,
      out.tetrahedronattributelist + nt * static_cast<size_t>(mesh.NumberOfAttributes));
  }
}

std::string ReadAll(int fd)
{
  std::string text;
#ifdef TV_TETGEN_FORK
  char buf[65536];
  off_t at = 0;
  ssize_t n;
  while ((n = pread(fd, buf, sizeof(buf), at)) > 0)
  {
    text.append(buf, static_cast<size_t>(n));
    at += n;
  }
#else
  (void)fd;
#endif
  return text;
}

#ifdef TV_TETGEN_FORK
bool WriteAll(int fd, const void* data, size_t size)
{
  const char* p = static_cast<const char*>(data);
  while (size > 0)
  {
    const ssize_t n = write(fd, p, size);
    if (n < 0)
    {
      return false;
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

/// The child: run TetGen with its output in `outFd`, write the result to `resFd`, _exit.
[[noreturn]] void Child(tetgenio& in, const std::string& switches, int outFd, int resFd)
{
  dup2(outFd, STDOUT_FILENO);
  dup2(outFd, STDERR_FILENO);
  const rlimit noCore = { 0, 0 }; // an abort here is reported, not dumped
  setrlimit(RLIMIT_CORE, &noCore);
  tetgenio out;
  int header[5] = { Call(in, switches, out), 0, 0, 0, 0 };
  TetGenMesh mesh;
  if (header[0] == 0)
  {
    CopyOut(out, mesh);
    header[1] = static_cast<int>(mesh.Points.size() / 3);
    header[2] = static_cast<int>(mesh.Tets.size() / static_cast<size_t>(mesh.Corners));
    header[3] = mesh.Corners;
    header[4] = mesh.NumberOfAttributes;
  }
  std::fflush(stdout);
  const bool ok = WriteAll(resFd, header, sizeof(header)) &&
    WriteAll(resFd, mesh.Points.data(), mesh.Points.size() * sizeof(double)) &&
    WriteAll(resFd, mesh.Tets.data(), mesh.Tets.size() * sizeof(int)) &&
    WriteAll(resFd, mesh.Attributes.data(), mesh.Attributes.size() * sizeof(double));
  _exit(ok ? 0 : 3);
}

/// Reads what the child wrote; false when it is not a complete result.
bool ReadResult(int fd, int& code, TetGenMesh& mesh)
{
  const std::string data = ReadAll(fd);
  int header[5];
  if (data.size() < sizeof(header))
  {
    return false;
  }
  std::memcpy(header, data.data(), sizeof(header));
  code = header[0];
  if (code != 0)
  {
    return data.size() == sizeof(header);
  }
  if (header[1] < 0 || header[2] < 0 || header[3] < 4 || header[4] < 0)
  {
    return false;
  }
  const size_t np = static_cast<size_t>(header[1]), nt = static_cast<size_t>(header[2]);
  const size_t nc = static_cast<size_t>(header[3]), na = static_cast<size_t>(header[4]);
  const size_t need =
    sizeof(header) + 3 * np * sizeof(double) + nt * nc * sizeof(int) + nt * na * sizeof(double);
  if (data.size() != need)
  {
    return false;
  }
  const char* p = data.data() + sizeof(header);
  mesh.Points.resize(3 * np);
  std::memcpy(mesh.Points.data(), p, 3 * np * sizeof(double));
  p += 3 * np * sizeof(double);
  mesh.Tets.resize(nt * nc);
  std::memcpy(mesh.Tets.data(), p, nt * nc * sizeof(int));
  p += nt * nc * sizeof(int);
  mesh.Attributes.resize(nt * na);
  std::memcpy(mesh.Attributes.data(), p, nt * na * sizeof(double));
  mesh.Corners = static_cast<int>(nc);
  mesh.NumberOfAttributes = static_cast<int>(na);
  return true;
}

/// 1: ran (code set), 0: failure set, -1: could not start a child (run in process instead).
int RunIsolated(tetgenio& in, const std::string& switches, double timeLimit, TetGenMesh& mesh,
  int& code, std::string& failure, std::string& output)
{
  FILE* outFile = std::tmpfile();
  FILE* resFile = std::tmpfile();
  if (!outFile || !resFile)
  {
    if (outFile)
      std::fclose(outFile);
    if (resFile)
      std::fclose(resFile);
    return -1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0)
  {
    std::fclose(outFile);
    std::fclose(resFile);
    return -1;
  }
  if (pid == 0)
  {
    Child(in, switches, fileno(outFile), fileno(resFile));
  }
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  bool killed = false;
  for (;;)
  {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR))
    {
      break;
    }
    const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (timeLimit > 0 && elapsed > timeLimit && !killed)
    {
      kill(pid, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(elapsed < 0.1 ? 1 : 10));
  }
  output = ReadAll(fileno(outFile));
  int result = 1;
  if (killed)
  {
    failure = "TetGen did not finish within " + std::to_string(timeLimit) + " s and was stopped";
    result = 0;
  }
  else if (WIFSIGNALED(status))
  {
    const int sig = WTERMSIG(status);
    failure = "TetGen crashed (signal " + std::to_string(sig) + ": " + strsignal(sig) +
      (sig == SIGABRT ? ", an internal assertion failed" : "") + ")";
    result = 0;
  }
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
    !ReadResult(fileno(resFile), code, mesh))
  {
    failure = "TetGen's process ended without a complete result";
    result = 0;
  }
  std::fclose(outFile);
  std::fclose(resFile);
  return result;
}
#endif

/// Sends stdout to a temporary file while alive (in-process runs).
class StdoutCapture
{
public:
  StdoutCapture()
  {
#ifdef TV_TETGEN_FORK
    std::fflush(stdout);
    this->Tmp = std::tmpfile();
    if (this->Tmp)
    {
      this->Saved = dup(fileno(stdout));
      if (this->Saved < 0 || dup2(fileno(this->Tmp), fileno(stdout)) < 0)
      {
        this->Restore();
      }
    }
#endif
  }
  ~StdoutCapture()
  {
    this->Finish();
  }
  std::string Finish()
  {
    this->Restore();
    std::string text;
    if (this->Tmp)
    {
      text = ReadAll(fileno(this->Tmp));
      std::fclose(this->Tmp);
      this->Tmp = nullptr;
    }
    return text;
  }

private:
  void Restore()
  {
#ifdef TV_TETGEN_FORK
    if (this->Saved >= 0)
    {
      std::fflush(stdout);
      dup2(this->Saved, fileno(stdout));
      close(this->Saved);
      this->Saved = -1;
    }
#endif
  }
  FILE* Tmp = nullptr;
  int Saved = -1;
};
} // namespace

bool RunTetGen(tetgenio& in, const std::string& switches, const TetGenRunOptions& options,
  TetGenMesh& mesh, std::string& failure, std::string& output)
{
  std::lock_guard<std::mutex> lock(TetGenMutex);
  failure.clear();
  output.clear();
  int code = 0;
#ifdef TV_TETGEN_FORK
  if (options.Isolate)
  {
    const int r = RunIsolated(in, switches, options.TimeLimit, mesh, code, failure, output);
    if (r == 0)
    {
      return false;
    }
    if (r == 1)
    {
      if (code != 0)
      {
        failure = Describe(code, switches);
        return false;
      }
      return true;
    }
    // r < 0: no child process; run here.
  }
#endif
  StdoutCapture capture;
  tetgenio out;
  code = Call(in, switches, out);
  output = capture.Finish();
  if (code != 0)
  {
    failure = Describe(code, switches);
    return false;
  }
  CopyOut(out, mesh);
  return true;
}
} // namespace tv
