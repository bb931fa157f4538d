// Fixture: the exceptions are tied to their files.
const char* name = "paper5";                 // expect-hit
auto options = paper::quickReturnOptions();  // expect-hit (the library must not use validation's paper data)
