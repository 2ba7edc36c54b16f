// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvTetGenRun.h
 * @brief Runs TetGen's tetrahedralize() so that its failures cannot take the process down.
 *
 * libtet (Debian's TetGen 1.5.0) stops on bad input in three ways: it throws an int from
 * terminatetetgen (see tvTetGenTerminate.cxx for why that used to crash), it fails one of its
 * 272 assert()s (abort: a flat point set trips one in its predicates), or it runs into a
 * memory error. On POSIX the call therefore runs in a forked child process: the child's
 * console output and its result go to two unlinked temporary files, the parent waits (with a
 * time limit) and reads them back, and a child that dies, or runs past the limit and is
 * killed, is reported as a failure with what TetGen printed. Where fork is not available (or
 * Isolate is false) it runs in this process with the int codes caught and stdout captured.
 */
#ifndef tvTetGenRun_h
#define tvTetGenRun_h

#include <string>
#include <vector>

class tetgenio;

namespace tv
{
/// TetGen's output mesh, copied out of its tetgenio.
struct TetGenMesh
{
  std::vector<double> Points; // 3 per point
  std::vector<int> Tets;      // Corners per tet, 0-based
  int Corners = 4;
  std::vector<double> Attributes; // NumberOfAttributes per tet
  int NumberOfAttributes = 0;
};

struct TetGenRunOptions
{
  bool Isolate = true;  // run in a child process where fork exists
  double TimeLimit = 0; // seconds, 0: none (only with Isolate)
};

/// Runs tetrahedralize(switches, in). Returns false with `failure` set (a sentence) when it
/// fails; `output` gets what TetGen printed either way.
bool RunTetGen(tetgenio& in, const std::string& switches, const TetGenRunOptions& options,
  TetGenMesh& mesh, std::string& failure, std::string& output);
}

#endif
