// SPDX-License-Identifier: BSD-3-Clause
#include "tvXMLDataParser.h"

#include "vtkObjectFactory.h"

#include <dlfcn.h>

namespace tv
{
vtkStandardNewMacro(XMLDataParser);

XMLDataParser::SetReparseDeferral XMLDataParser::FindSetReparseDeferral()
{
  static const SetReparseDeferral set = []() -> SetReparseDeferral
  {
    // The expat that VTK's XML parser module linked (loaded before any reader runs); the
    // global scope may not hold it when VTK was loaded by Python or a plugin.
    void* expat = dlopen("libexpat.so.1", RTLD_NOW | RTLD_NOLOAD);
    void* f = dlsym(expat ? expat : RTLD_DEFAULT, "XML_SetReparseDeferralEnabled");
    if (expat)
    {
      dlclose(expat); // only drops the reference NOLOAD took; the library stays
    }
    return reinterpret_cast<SetReparseDeferral>(f);
  }();
  return set;
}

int XMLDataParser::CreateParser()
{
  const int ok = this->Superclass::CreateParser();
  if (ok && this->Parser)
  {
    if (SetReparseDeferral set = FindSetReparseDeferral())
    {
      set(this->Parser, 0);
    }
  }
  return ok;
}
} // namespace tv
