// Must not compile in a build with NDEBUG: Simbody's headers included directly before
// flexmech's would give State the NDEBUG layout, which Debian's libSimTKcommon does
// not have (a segfault in State's inline functions). SimbodyHeaders.h refuses it.
#include "SimTKsimbody.h"
#include "flexmech/forces/Bearing.h"

int main() { return 0; }
