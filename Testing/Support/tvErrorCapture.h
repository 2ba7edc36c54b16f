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
  bool ErrorContains(const std::string& part) const
  {
    for (const auto& e : this->Errors)
    {
      if (e.find(part) != std::string::npos)
      {
        return true;
      }
    }
    return false;
  }
  bool WarningContains(const std::string& part) const
  {
    for (const auto& e : this->Warnings)
    {
      if (e.find(part) != std::string::npos)
      {
        return true;
      }
    }
    return false;
  }
  std::string AllErrors() const
  {
    std::string s;
    for (const auto& e : this->Errors)
    {
      s += e + "\n";
    }
    return s;
  }
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};
}

#endif
