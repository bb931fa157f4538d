#pragma once
// Fixture of tests/check_library_sources.py: each line says what the check must
// say about it (lines marked as expecting a hit are flagged; any other line is
// allowed).
//
// Allowed: citations of the paper as the source of a formula or a convention.
// The rotational condition of the paper's Eq. (33) (paper section 2.3, Fig. 7).
// The paper (sections 2.2-2.3) gives no shear factor for the shaft.
// A scene of the repository: examples/scenes/paper_coupled.toml.
// A shared_ptr, shared by both readers; a note that the stage is Position.
namespace fixture {

struct Options {
  double pivotDistance = 0.59997;  // expect-hit (a number of the paper's machine)
  double crankMass = 0.0429;       // expect-hit
  double rhoA = 7.15;              // expect-hit
};
struct Rod {
  static Rod paper(int n);  // expect-hit (a function named paper)
};
enum class NodeCoordinates { Paper5, Full6 };  // expect-hit (an identifier named after the paper)
int kPaperShaftOrder = 0;                      // expect-hit (allowed only in Dofs.h)
// Why: see NOTES.md. expect-hit
// The Simbody pitfall notes say so. expect-hit
// As measured in shared/notes. expect-hit
// Issue 17: unbalance. expect-hit
// Fixed in #12. expect-hit
// See ticket 3. expect-hit

}  // namespace fixture
