#pragma once
/** @file
A flexmech scene file (the scene schema, flexmech/scene/SceneSchema.h, defines
the keys) mapped onto the reference formulation's parameters, so that the reference
and the Simbody model run the same scene. Reading only: the scene library parses
the TOML and builds the element layer's materials and sections; no Simbody part
is built here.

The reference is the paper's specific machine, so a scene must have its layout:

  uncoupled (mechanism.crank without a shaft): no shafts, disks, bearings, gear
      pairs or drive; crank speed -> uncoupledCrankSpeed, angle_deg ->
      initialCrankAngle (origin only places the machine);
  coupled (mechanism.crank.shaft): two shafts, the driving one with 5 stations
      (bearings at the 1st and 5th, the gear at the 3rd, the drive at the 1st),
      the driven one with 6 (bearings at the 1st and 5th, the gear at the 3rd,
      the crank at the 6th); both of one material and one solid-circle section,
      coordinates "lateral-torsion" (or "paper5"), Timoshenko theory; two equal disks at the gears; four
      equal isotropic bearings (kyy = kzz, no cross terms, cyy = czz); one gear
      pair with centre_line_angle_deg = 0 and at most one transmission-error
      harmonic of order 1 and phase 0; drive "prescribed-speed" or "free";
  both: rotational_condition = true (Eq. (33) is part of the formulation), rod
      torsion = false, a rod section with Iy = Iz and one shear factor, at least
      2 rod elements (one on each side of the joint).

Anything else throws flexmech::scene::SceneError naming the key and saying what
the reference can represent. Keys that only tune the Simbody model's numerics
are read but do not change the reference (reported in `notes`): the node mass
representation of shafts and rod (the reference uses the consistent mass, or the
rigid halves when asked), the sliding joint's smoothing, the integrator's type
and tolerances (the reference integrates by fixed-step RK4), the shafts' and the
crank's origin (placement), the shafts' axis (orientation: the reference has no gravity).

Keys: every key of every table must be one the scene schema defines there
(flexmech/scene/SceneSchema.h, `flexmech keys`), or the reader refuses it as the
Simbody model's does ("unknown key (allowed here: ...)"). Of the schema's keys,
getReferenceKeyExceptions() lists those the reference does not use: Unsupported
ones are refused ("not supported by the reference formulation": the modal keys
of shafts and rod, whose representation must be "nodes"), Noted ones are read
and reported in `notes` (shaft origins, Simbody's integrator tolerances, the CPU
limit, the probes, drive.torque: a constant-torque drive is refused at its type). Besides those, the reader notes
shafts[].mass, mechanism.rod.mass, mechanism.smoothing, mechanism.crank.origin
and integrator.type itself, as said above. Every other key is modelled.

Mesh: the scene's rod elements N are split into n = round(N x_r1(phi0(0)) / L)
elements from A to the joint and m = N - n beyond it (both at least 1; 4 + 2 for
the paper's 6), unless the caller gives n. RK4 step: integrator.fixed_step when
the scene's type is "rk4-fixed", else the caller's step (default 4e-6 s, README
section 6). The output interval must be a whole number of steps.
*/
#include <string>
#include <vector>

#include "flexmech/scene/SceneReader.h"
#include "flexmech_reference/ReferenceModel.h"

namespace flexmech_reference {

struct ReferenceSceneOptions {
  double step = 4e-6;  ///< RK4 step [s] when the scene does not fix one
  int regionA = 0;     ///< elements from A to the joint; 0: from the mesh as above
  RodMass rodMass = RodMass::Consistent;
  bool keepRdot = true;  ///< the paper's rdot_i terms of Eq. (21)
};

struct ReferenceScene {
  std::string name;  ///< [scene] name
  ReferenceParameters parameters;
  double duration = 0;             ///< run.duration [s]
  double outputInterval = 0;       ///< run.output_interval [s]
  double step = 0;                 ///< RK4 step [s]
  int outputEvery = 1;             ///< steps per output row
  std::vector<std::string> notes;  ///< scene keys read but not used by the reference, and why
};

enum class ReferenceKeyUse {
  Noted,        ///< read, does not change the reference; reported in ReferenceScene::notes
  Unsupported,  ///< refused: "not supported by the reference formulation"
};

/// A key of the scene schema that the reference does not model.
struct ReferenceKeyException {
  std::string table;  ///< a schema path ("shafts[]", "mechanism.rod")
  std::string key;
  ReferenceKeyUse use;
  std::string why;
};

/// The schema keys the reference does not model (every other key it reads and uses).
const std::vector<ReferenceKeyException>& getReferenceKeyExceptions();

/// Throws flexmech::scene::SceneError naming the key of anything the reference cannot represent.
ReferenceScene readReferenceScene(const flexmech::scene::SceneDocument& document,
                                  const ReferenceSceneOptions& options = ReferenceSceneOptions());

/// The tip probe columns shared with the Simbody run's CSV (SceneModel's probe
/// names): tip_u_m, tip_v_m, tip_w_m, tip_beta_rad, tip_gamma_rad in the paper's
/// rod frame of Eq. (29), then tip_v_pin_m, tip_w_pin_m, tip_beta_pin_rad,
/// tip_gamma_pin_rad in the frame through A and the displaced pin, turned about
/// the pin axis only (as the Simbody probe: w and beta are those of Eq. (29)).
const std::vector<std::string>& getTipColumnNames();
/// The nine values of getTipColumnNames() for one sample of a run.
std::vector<double> calcTipColumns(const ReferenceModel& model, const Sample& sample);

}  // namespace flexmech_reference
