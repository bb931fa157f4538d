#pragma once
/** @file
How a flexible beam (a shaft, FlexibleShaft.h, or a rod, FlexibleRod.h) is put
into Simbody, chosen per body:

  Nodes  one node body per FE node carrying its displacements, lumped node
         inertia (NodeMass.h). Every coordinate of the mesh is kept: the
         high-fidelity choice, and the only one for large deflection of the
         elements relative to each other. Its highest frequencies (about wave
         speed / element length) hold an explicit integrator's step.
  Modal  a few modal coordinates (ModalBasis.h, ModalCarriers.h) computed at
         set-up from a fine consistent-mass Timoshenko model of basisElements
         elements, plus static corrections at the points where forces and
         constraints act. The carried coordinates are set independently of the
         basis mesh: `modes` (the lowest N normal modes of the body; 0: none,
         so the body is its rigid modes plus its static corrections, a
         Guyan-like reduction exact in statics) or `cutoff` (every mode up to
         a frequency). Linear about the body's
         reference motion (small deflection; no geometric stiffening).
         Static-correction coordinates are exact in statics but can be stiff
         (a shape local to a short element); their modal mass is raised so
         that none lies above staticCorrectionFrequency (ModalCarriers.h).
*/
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace flexmech {

enum class BeamRepresentation { Nodes, Modal };

/// A modal option that this body cannot meet (more modes than its basis model
/// has, a cut-off below its first mode); `option` names it: "modes", "cutoff" or
/// "basis_elements", so that a scene can point at its own key.
struct ModalOptionError : std::invalid_argument {
  ModalOptionError(std::string option_, const std::string& message)
      : std::invalid_argument(message), option(std::move(option_)) {}
  std::string option;
};

struct ModalOptions {
  /// The basis model is solved densely at set-up: O(n^3) in its coordinates.
  static constexpr int kMaxBasisElements = 400;
  static constexpr int kModesNotGiven = -1;
  int modes = kModesNotGiven;     ///< normal modes carried (the lowest N; 0: none), or not given: use cutoff
  double cutoff = 0;              ///< or every normal mode with omega <= cutoff [rad/s]
  int basisElements = 40;         ///< elements of the consistent-mass basis model
  bool staticCorrections = true;  ///< residual static shapes at the interface points
  /// Highest frequency of a static-correction coordinate [rad/s]; 0: the highest
  /// kept normal mode of the body (ModalCarriers.h: their modal mass is raised).
  double staticCorrectionFrequency = 0;
  /// false: no mass scaling at all (for eigen-analyses, which take no step).
  bool scaleStaticCorrections = true;

  /// Throws std::invalid_argument naming `where` and the option.
  void validate(const std::string& where) const {
    if (modes < kModesNotGiven)
      throw ModalOptionError("modes", where + ": modes must be >= 0 (got " + std::to_string(modes) + ")");
    if (!(cutoff >= 0) || !std::isfinite(cutoff))
      throw ModalOptionError("cutoff", where + ": cutoff must be a finite frequency >= 0");
    if ((modes != kModesNotGiven) == (cutoff > 0))
      throw ModalOptionError("modes", where + ": give exactly one of modes (a count) and cutoff (a frequency)");
    if (!(staticCorrectionFrequency >= 0) || !std::isfinite(staticCorrectionFrequency))
      throw ModalOptionError("static_correction", where + ": the static-correction frequency must be finite and >= 0");
    if (basisElements < 1 || basisElements > kMaxBasisElements)
      throw ModalOptionError("basis_elements", where + ": basis_elements must be 1 to " +
                                                   std::to_string(kMaxBasisElements) + " (got " +
                                                   std::to_string(basisElements) + ")");
  }
};

}  // namespace flexmech
