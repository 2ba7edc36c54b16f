/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Preloaded by `./run test-asan` only: dlclose() does nothing, so the shared objects a test
 * loads at run time stay mapped until the process exits.
 *
 * Why: Mesa's GLX loader dlopen()s the DRI driver (swrast_dri.so / libgallium) for a context
 * and dlclose()s it when the display closes. LeakSanitizer runs at exit, after that: the
 * driver's globals, which still point at its allocations, are gone from the address space,
 * so those allocations look leaked, and their stacks run through an unmapped module
 * ("<unknown module>") that no suppression can name. With the driver kept mapped, LSan scans
 * its globals like any other library's and reports only memory that nothing points at, our
 * own leaks included.
 */
int dlclose(void* handle)
{
  (void)handle;
  return 0;
}
