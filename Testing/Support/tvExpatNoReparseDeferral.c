// SPDX-License-Identifier: BSD-3-Clause
// LD_PRELOAD library: every expat parser of the process is created with reparse deferral off.
//
// Debian 12's libexpat1 2.5.0-1+deb12u2 backports expat 2.6's reparse deferral, and VTK 9.2's
// XML parser then fails on raw appended data ("not well-formed (invalid token)", VTK issue
// 19258). ParaView 5.11 exchanges datasets between ranks as XML with raw appended data
// (vtkDIYUtilities, used by vtkRedistributeDataSetFilter), so its parallel redistribution loses
// every piece there, for its own Volume representation as for Tetra Volume. A library that
// ParaView loads later (a plugin) cannot change how VTK's parsers are made; one preloaded ahead
// of libexpat can:
//   LD_PRELOAD=build/lib/libtvExpatNoReparseDeferral.so mpirun -np 2 pvbatch script.py
// An expat without XML_SetReparseDeferralEnabled is left as it is.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stddef.h>

typedef void* tvXMLParser;
typedef char tvXMLChar;

static tvXMLParser tvDeferralOff(tvXMLParser p)
{
  static unsigned char (*set)(tvXMLParser, unsigned char) = NULL;
  static int looked = 0;
  if (!looked)
  {
    *(void**)(&set) = dlsym(RTLD_NEXT, "XML_SetReparseDeferralEnabled");
    looked = 1;
  }
  if (p && set)
  {
    set(p, 0);
  }
  return p;
}

tvXMLParser XML_ParserCreate(const tvXMLChar* encoding)
{
  static tvXMLParser (*real)(const tvXMLChar*) = NULL;
  if (!real)
  {
    *(void**)(&real) = dlsym(RTLD_NEXT, "XML_ParserCreate");
  }
  return real ? tvDeferralOff(real(encoding)) : NULL;
}

tvXMLParser XML_ParserCreateNS(const tvXMLChar* encoding, tvXMLChar separator)
{
  static tvXMLParser (*real)(const tvXMLChar*, tvXMLChar) = NULL;
  if (!real)
  {
    *(void**)(&real) = dlsym(RTLD_NEXT, "XML_ParserCreateNS");
  }
  return real ? tvDeferralOff(real(encoding, separator)) : NULL;
}

tvXMLParser XML_ParserCreate_MM(
  const tvXMLChar* encoding, const void* memsuite, const tvXMLChar* separator)
{
  static tvXMLParser (*real)(const tvXMLChar*, const void*, const tvXMLChar*) = NULL;
  if (!real)
  {
    *(void**)(&real) = dlsym(RTLD_NEXT, "XML_ParserCreate_MM");
  }
  return real ? tvDeferralOff(real(encoding, memsuite, separator)) : NULL;
}
