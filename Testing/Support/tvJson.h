// SPDX-License-Identifier: BSD-3-Clause
// nlohmann::json for the benchmark and the tests, on every VTK this project builds against.
//
// VTK 9.3 declares nlohmann::json in vtkAbstractArray.h from its own vendored copy, renamed by a
// macro (vtk_nlohmannjson.h: #define nlohmann vtknlohmann) and behind the same include guards
// as Debian's nlohmann-json3-dev. Including the system json.hpp after any VTK header then gets
// VTK's forward declarations and fails to compile. So where VTK's headers already chose a copy
// (VTK_NLOHMANN_JSON is defined), use that one; otherwise (VTK 9.1, 9.2) the system's.
#ifndef tvJson_h
#define tvJson_h

#include "vtkAbstractArray.h" // VTK >= 9.3: includes vtk_nlohmannjson.h

#ifdef VTK_NLOHMANN_JSON
#include VTK_NLOHMANN_JSON(json.hpp)
#else
#include <nlohmann/json.hpp>
#endif

#endif
