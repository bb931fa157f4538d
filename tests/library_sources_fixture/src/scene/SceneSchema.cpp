// Fixture: the scene value "paper5" is allowed here as a documented synonym, and the
// paper's numbers as keys' example values.
const char* choices[] = {"lateral-torsion", "paper5"};
const char* meaning = "\"paper5\" is a synonym of \"lateral-torsion\"";
const char* example() { return ("0.59997"); }
const char* fallback = "paper5";  // issue 17 expect-hit (the rest of the line is checked)
double lg = 0.59997;              // expect-hit (a default, not an example)
