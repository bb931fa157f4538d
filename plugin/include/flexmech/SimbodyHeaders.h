#pragma once
/** @file
Simbody's headers, as every flexmech header includes them.

Debian's libSimTKcommon 3.7 is built without NDEBUG, and SimTKcommon's StateImpl.h
lays out State's internals (CacheEntryInfo) differently under NDEBUG. A translation
unit that parses those headers with NDEBUG defined (any Release build) inlines
State's functions against a layout the library does not have and crashes in
realizeTopology (ListOfDependents::notePrerequisiteChange). So Simbody's headers are
parsed here with NDEBUG undefined, whatever the includer's build type, and NDEBUG is
restored afterwards: the user's own code keeps its Release settings, and no compile
option is forced on consumers of the CMake package.

Caveat: include guards make this effective only if it is the first inclusion of
Simbody's headers in the translation unit. A file that includes Simbody.h (or any
SimTK header) itself with NDEBUG defined before flexmech's headers gets the NDEBUG
layout again; include flexmech's headers (or this one) first, or compile that file
with -UNDEBUG. That case is refused below at compile time rather than left to crash
at run time; define FLEXMECH_ALLOW_EARLIER_SIMBODY_INCLUDE if the earlier inclusion
was itself made with NDEBUG undefined.
*/
#if defined(NDEBUG) && defined(SimTK_SimTKCOMMON_STATE_IMPL_H_) && !defined(FLEXMECH_ALLOW_EARLIER_SIMBODY_INCLUDE)
#error \
    "Simbody's headers were included with NDEBUG before flexmech's: State's layout then differs from Debian's libSimTKcommon (built without NDEBUG) and the program crashes. Include flexmech's headers first (flexmech/SimbodyHeaders.h)."
#endif
#pragma push_macro("NDEBUG")
#undef NDEBUG
#include "SimTKsimbody.h"
#pragma pop_macro("NDEBUG")
// Simbody's headers included <cassert> with NDEBUG undefined, which switched assert()
// on; including it again re-evaluates assert() for the includer's NDEBUG.
#include <assert.h>
