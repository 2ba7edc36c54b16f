// SPDX-License-Identifier: BSD-3-Clause
// Test support: collects the error and warning messages a vtkObject emits.
#ifndef tvErrorCapture_h
#define tvErrorCapture_h

#include "vtkCommand.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

namespace tv
{
/// Messages one per line (for a failure's report).
inline std::string Text(const std::vector<std::string>& messages)
{
  std::string s;
  for (const auto& m : messages)
  {
    s += m + "\n";
  }
  return s;
}

/// True when some message contains `part`.
inline bool Contains(const std::vector<std::string>& messages, const std::string& part)
{
  for (const auto& m : messages)
  {
    if (m.find(part) != std::string::npos)
    {
      return true;
    }
  }
  return false;
}

class ErrorCapture : public vtkCommand
{
public:
  static ErrorCapture* New() { return new ErrorCapture; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    const std::string text = data ? static_cast<const char*>(data) : "";
    (event == vtkCommand::ErrorEvent ? this->Errors : this->Warnings).push_back(text);
  }
  /// Watch `object` for errors and warnings.
  void Watch(vtkObject* object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }
  /// True when some error message contains `part`.
  bool ErrorContains(const std::string& part) const { return Contains(this->Errors, part); }
  bool WarningContains(const std::string& part) const { return Contains(this->Warnings, part); }
  std::string AllErrors() const { return Text(this->Errors); }
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};
}

#endif
