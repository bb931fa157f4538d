// The scene format's tables and keys (SceneSchema.h). The order of the keys in a
// table is the order in which messages list them ("allowed here: ...").
#include "flexmech/scene/SceneSchema.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace flexmech::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Ranges as the readers check them (SceneModel.h states the size limits).
Range any() { return {}; }
Range positive(double max = kInf) { return {0, max, true, false}; }
Range nonNegative(double max = kInf) { return {0, max, false, false}; }
Range closed(double min, double max) { return {min, max, false, false}; }
Range atLeast(double min) { return {min, kInf, false, false}; }
Range magnitude(double max) { return {-max, max, false, false}; }

KeySpec number(std::string name, std::string unit, Range range, std::string fallback, std::string meaning,
               std::string example) {
  return {std::move(name),     KeyType::Number,    std::move(unit),   range, {},
          std::move(fallback), std::move(meaning), std::move(example)};
}
KeySpec integer(std::string name, Range range, std::string fallback, std::string meaning, std::string example) {
  return {std::move(name),    KeyType::Integer,  "", range, {}, std::move(fallback),
          std::move(meaning), std::move(example)};
}
KeySpec boolean(std::string name, std::string fallback, std::string meaning, std::string example) {
  return {std::move(name),    KeyType::Boolean,  "", any(), {}, std::move(fallback),
          std::move(meaning), std::move(example)};
}
KeySpec text(std::string name, std::string fallback, std::string meaning, std::string example) {
  return {std::move(name), KeyType::String, "", any(), {}, std::move(fallback), std::move(meaning), std::move(example)};
}
KeySpec choice(std::string name, std::vector<std::string> choices, std::string fallback, std::string meaning) {
  const std::string example =
      "\"" +
      (fallback.size() > 2 && fallback.front() == '"' ? fallback.substr(1, fallback.size() - 2) : choices.front()) +
      "\"";
  return {std::move(name),     KeyType::Choice,    "",     any(), std::move(choices),
          std::move(fallback), std::move(meaning), example};
}
KeySpec numbers(std::string name, std::string unit, Range range, std::string fallback, std::string meaning,
                std::string example) {
  return {std::move(name),     KeyType::Numbers,   std::move(unit),   range, {},
          std::move(fallback), std::move(meaning), std::move(example)};
}
KeySpec strings(std::string name, std::string fallback, std::string meaning, std::string example) {
  return {std::move(name),    KeyType::Strings,  "", any(), {}, std::move(fallback),
          std::move(meaning), std::move(example)};
}
KeySpec sub(std::string name, KeyType type, std::string fallback, std::string meaning) {
  return {std::move(name), type, "", any(), {}, std::move(fallback), std::move(meaning), ""};
}

TableSpec table(std::string path, std::string meaning, std::vector<KeySpec> keys) {
  return {std::move(path), {}, std::move(meaning), std::move(keys)};
}
TableSpec variant(std::string path, Selector selector, std::string meaning, std::vector<KeySpec> keys) {
  return {std::move(path), std::move(selector), std::move(meaning), std::move(keys)};
}
Selector equals(std::string key, std::string value) {
  return {Selector::Kind::KeyEquals, std::move(key), std::move(value)};
}

const std::vector<std::string> kNodeMass{"rigid-half-elements", "row-sum", "hrz"};

// The modal keys shared by shafts and the rod (BeamRepresentation.h).
std::vector<KeySpec> modalKeys(const std::string& body) {
  return {
      choice("representation", {"nodes", "modal"}, "\"nodes\"",
             "nodes: one Simbody body per node; modal: the body's lowest normal modes (BeamRepresentation.h)"),
      integer("modes", atLeast(0), "see meaning",
              "modal: how many of the lowest elastic modes to carry; 0: rigid modes and static corrections only "
              "(exactly one of modes and cutoff_hz)",
              "6"),
      number("cutoff_hz", "Hz", positive(), "see meaning",
             "modal: carry every mode up to this frequency (exactly one of modes and cutoff_hz)", "3000"),
      integer("basis_elements", closed(1, 400), "40",
              "modal: elements of the consistent-mass model the modes come from", "40"),
      boolean(
          "static_corrections", "true",
          "modal: residual static shapes where forces act on the " + body + " (" +
              (body == "rod" ? "at l_g, where the joint holds w and beta" : "bearings, gears, the drive, the crank") +
              ")",
          "true"),
      number("static_correction_hz", "Hz", positive(), "the highest kept mode",
             "modal: the highest frequency a static-correction coordinate may keep in a time run (modes and "
             "campbell keep their true mass); default: the highest kept mode, or the first dropped one for modes = 0",
             "5000"),
  };
}

std::vector<KeySpec> coefficientKeys() {
  return {
      number("k", "N/m", nonNegative(), "see meaning",
             "isotropic stiffness: kyy = kzz = k (required unless both are given)", "1e6"),
      number("c", "N s/m", nonNegative(), "see meaning",
             "isotropic damping: cyy = czz = c (required unless both are given)", "3000"),
      number("kyy", "N/m", any(), "k", "stiffness along y", "1e6"),
      number("kzz", "N/m", any(), "k", "stiffness along z", "1e6"),
      number("kyz", "N/m", any(), "0", "cross-coupled stiffness (force along y per deflection along z)", "0"),
      number("kzy", "N/m", any(), "0", "cross-coupled stiffness (force along z per deflection along y)", "0"),
      number("cyy", "N s/m", nonNegative(), "c", "damping along y", "3000"),
      number("czz", "N s/m", nonNegative(), "c", "damping along z", "3000"),
      number("cyz", "N s/m", any(), "0", "cross-coupled damping (either sign)", "0"),
      number("czy", "N s/m", any(), "0", "cross-coupled damping (either sign)", "0"),
  };
}

std::vector<KeySpec> gearKeys() {
  return {
      text("shaft", "required", "the shaft that carries the gear", "\"driving\""),
      number("station", "m", any(), "required", "the gear's station (a node of the shaft)", "0.127"),
      integer("teeth", closed(1, 10000), "required", "number of teeth", "28"),
      number("base_radius", "m", positive(1e3), "required", "base circle radius", "0.0445"),
  };
}

std::vector<KeySpec> crankCommon() {
  return {
      number("length", "m", positive(1e3), "required", "crank length l_c (shorter than pivot_distance)", "0.0059997"),
      number("mass", "kg", positive(), "required", "crank mass (slender bar)", "0.0429"),
  };
}

const std::string kProbeName =
    "the CSV column's name (default: from the probe; no commas, quotes or control characters)";

std::vector<TableSpec> makeTables() {
  const Range length = positive(1e3);
  std::vector<TableSpec> t;
  t.push_back(table(
      "", "The top level of a scene file.",
      {sub("scene", KeyType::Table, "optional", "the scene's name and description"),
       sub("materials", KeyType::NamedTables, "required with shafts or a rod", "materials by name"),
       sub("sections", KeyType::NamedTables, "required with shafts or a rod", "cross-sections by name"),
       sub("shafts", KeyType::TableArray, "required unless the mechanism is uncoupled or there are bodies",
           "the shafts (rotating Timoshenko beams along x)"),
       sub("disks", KeyType::TableArray, "none", "rigid disks (gears) on shaft nodes"),
       sub("bearing", KeyType::Table, "none", "defaults for every bearing"),
       sub("bearings", KeyType::TableArray, "none", "bearings at shaft nodes"),
       sub("gear_pairs", KeyType::TableArray, "none", "gear meshes between two shafts"),
       sub("drive", KeyType::Table, "none", "what turns the rotor"),
       sub("drives", KeyType::TableArray, "none",
           "more drives on shaft stations: prescribed speeds or profiles, torques, torque-speed curves (after "
           "[drive], if any)"),
       sub("loads", KeyType::TableArray, "none", "load torques and rotary dampers on shaft stations"),
       sub("unbalances", KeyType::TableArray, "none", "static unbalances (point masses off the axis) at shaft nodes"),
       sub("gravity", KeyType::Table, "none (no gravity)", "uniform gravity on every body (node scenes only)"),
       sub("static_loads", KeyType::TableArray, "none",
           "constant point forces and moments at shaft nodes (flexmech static; time runs feel them too)"),
       sub("bodies", KeyType::TableArray, "none",
           "rigid bodies, each joined to Ground, an earlier body or a shaft node (SceneModel.h)"),
       sub("loops", KeyType::TableArray, "none", "constraints that close kinematic loops between bodies"),
       sub("couplings", KeyType::TableArray, "none",
           "flexible couplings (linear bushings) between bodies, shaft nodes and Ground"),
       sub("mechanism", KeyType::Table, "none", "the quick-return mechanism (QuickReturnMechanism.h)"),
       sub("integrator", KeyType::Table, "required", "the time integrator (IntegratorSettings.h)"),
       sub("run", KeyType::Table, "required", "duration and output of a run"),
       sub("probes", KeyType::TableArray, "required (at least one)", "the CSV columns of a run")}));
  t.push_back(table("scene", "Name and description (text only).",
                    {text("name", "\"\"", "the scene's name (records, plots)", "\"paper-coupled\""),
                     text("description", "\"\"", "free text", "\"a scene\"")}));
  t.push_back(table("materials.NAME", "An isotropic linear-elastic material; give exactly one of G and nu.",
                    {number("E", "Pa", positive(), "required", "Young's modulus", "207e9"),
                     number("G", "Pa", positive(), "see meaning", "shear modulus (or nu)", "79.5e9"),
                     number("nu", "", {-1, 0.5, true, true}, "see meaning", "Poisson ratio (or G)", "0.3"),
                     number("density", "kg/m^3", positive(), "required", "mass density", "7800")}));
  const std::vector<std::string> shapes{"solid-circle", "hollow-circle", "rectangle", "general"};
  const KeySpec shearFactor =
      number("shear_factor", "", positive(), "Cowper's for the shape and nu (required for general)",
             "Timoshenko shear correction factor", "0.886");
  auto shape = [&](const std::string& s) {
    KeySpec k = choice("shape", shapes, "required", "the section's shape (selects the other keys)");
    k.example = "\"" + s + "\"";
    return k;
  };
  t.push_back(
      variant("sections.NAME", equals("shape", "solid-circle"), "A solid circular section.",
              {shape("solid-circle"), number("radius", "m", positive(), "required", "radius", "0.0185"), shearFactor}));
  t.push_back(variant(
      "sections.NAME", equals("shape", "hollow-circle"), "A tube.",
      {shape("hollow-circle"), number("outer_radius", "m", positive(), "required", "outer radius", "0.02"),
       number("inner_radius", "m", positive(), "required", "inner radius (below outer_radius)", "0.01"), shearFactor}));
  t.push_back(
      variant("sections.NAME", equals("shape", "rectangle"), "A solid rectangle.",
              {shape("rectangle"), number("width", "m", positive(), "required", "along the section's y", "0.05"),
               number("height", "m", positive(), "required", "along the section's z", "0.05"), shearFactor}));
  KeySpec generalShear = shearFactor;
  generalShear.defaultValue = "required";
  t.push_back(variant("sections.NAME", equals("shape", "general"), "Any section by its constants.",
                      {shape("general"), number("area", "m^2", positive(), "required", "area A", "0.0025"),
                       number("Iy", "m^4", positive(), "required", "second moment about y", "0.5208e-6"),
                       number("Iz", "m^4", positive(), "required", "second moment about z", "0.5208e-6"),
                       number("J", "m^4", positive(), "required", "torsion constant", "0.88e-6"), generalShear}));
  std::vector<KeySpec> shaft{
      text("name", "required", "the shaft's name (unique)", "\"driving\""),
      numbers("stations", "m", magnitude(1e3), "required",
              "node positions along the shaft's axis, increasing (2 to 1001 of them)",
              "[0.0, 0.0635, 0.127, 0.1905, 0.254]"),
      text("material", "required", "a material of [materials]", "\"shaft_steel\""),
      text("section", "required unless sections is given", "a section of [sections] for every element", "\"shaft\""),
      strings("sections", "see section", "one section name per element (instead of section)",
              "[\"shaft\", \"shaft\", \"shaft\", \"shaft\"]"),
      choice("coordinates", {"lateral-torsion", "full6", "lateral", "torsion", "paper5"}, "\"lateral-torsion\"",
             "node coordinates: V W B Gamma and the spin (no axial u), all six, lateral only (no spin) or torsion "
             "only; \"paper5\" (the paper's five) is a synonym of \"lateral-torsion\""),
      choice("theory", {"timoshenko", "rayleigh", "euler-bernoulli"}, "\"timoshenko\"", "beam theory of the elements"),
      choice("mass", kNodeMass, "\"rigid-half-elements\"", "node inertia of the node bodies (NodeMass.h)"),
      numbers("origin", "m", magnitude(1e3), "placed by a gear pair (the first shaft: [0, 0, 0])",
              "[x, y, z] of the shaft frame's origin in ground (station 0 lies there)", "[0.0, 0.0, 0.0]"),
      numbers("axis", "", any(), "[1.0, 0.0, 0.0]",
              "the shaft axis S_x in ground, any non-zero length; S is ground turned by the minimal rotation "
              "from ground x onto it, so a vector normal to both keeps its direction (axis [0, 0, 1]: S_y = "
              "ground y; [-1, 0, 0]: a half turn about ground z). S_y, S_z are the directions of V, W, kyy, kzz, "
              "an unbalance's zero phase and a gear pair's centre-line angle. Geared shafts share one axis "
              "(gear2's shaft without the key takes gear1's); a mechanism couples to a shaft along ground x only",
              "[0.0, 0.0, 1.0]"),
  };
  for (KeySpec& k : modalKeys("shaft")) shaft.push_back(std::move(k));
  t.push_back(table("shafts[]", "A rotating flexible shaft (FlexibleShaft.h).", std::move(shaft)));
  t.push_back(table("disks[]", "A rigid disk welded to a shaft node.",
                    {text("shaft", "required", "the shaft's name", "\"driving\""),
                     number("station", "m", any(), "required", "a node of the shaft", "0.127"),
                     number("mass", "kg", nonNegative(), "required", "mass", "1.84"),
                     number("polar_inertia", "kg m^2", nonNegative(), "required",
                            "moment of inertia about the shaft axis (at most twice the diametral)", "0.0018"),
                     number("diametral_inertia", "kg m^2", nonNegative(), "required",
                            "moment of inertia about a diameter", "0.0009")}));
  t.push_back(table("bearing", "Defaults for every [[bearings]] entry.", coefficientKeys()));
  std::vector<KeySpec> bearing = coefficientKeys();
  bearing.push_back(text("shaft", "required", "the shaft's name", "\"driving\""));
  bearing.push_back(number("station", "m", any(), "required", "a node of the shaft", "0.0"));
  bearing.push_back(text("housing", "\"ground\"",
                         "\"ground\" or a body of [[bodies]] that carries the bearing and takes its reaction",
                         "\"ground\""));
  t.push_back(table("bearings[]",
                    "A linear bearing to ground or to a housing body; any coefficient overrides [bearing]'s.",
                    std::move(bearing)));
  t.push_back(
      table("gear_pairs[]", "A spur gear mesh along the line of action (GearMesh.h).",
            {sub("gear1", KeyType::Table, "required", "the driving gear"),
             sub("gear2", KeyType::Table, "required", "the driven gear"),
             number("mesh_stiffness", "N/m", positive(), "required", "mesh stiffness", "1e8"),
             number("mesh_damping", "N s/m", nonNegative(), "0", "mesh damping", "191.8"),
             number("pressure_angle_deg", "deg", {0, 90, false, true}, "0", "pressure angle", "0.0"),
             number("centre_line_angle_deg", "deg", any(), "0", "direction of the centre line from ground y towards z",
                    "0.0"),
             sub("transmission_error", KeyType::TableArray, "none", "harmonics of the static transmission error")}));
  t.push_back(table("gear_pairs[].gear1", "One gear of a pair.", gearKeys()));
  t.push_back(table("gear_pairs[].gear2", "One gear of a pair.", gearKeys()));
  t.push_back(table("gear_pairs[].transmission_error[]", "One harmonic e sin(order N1 Omega t + phase).",
                    {number("amplitude", "m", nonNegative(), "required", "amplitude e", "0.0"),
                     number("order", "", positive(1000), "1", "multiple of the tooth-mesh frequency", "1"),
                     number("phase_deg", "deg", any(), "0", "phase", "0")}));
  t.push_back(
      table("drive", "What turns the rotor (Drive.h).",
            {choice("type", {"prescribed-speed", "constant-torque", "free"}, "required",
                    "prescribed speed at a node, a constant torque there, or none"),
             text("shaft", "required unless free", "the shaft's name", "\"driving\""),
             number("station", "m", any(), "required unless free", "a node of the shaft (carrying the spin)", "0.0"),
             number("speed", "rad/s", magnitude(1e6), "0", "the nominal speed (every type: the initial spin)", "100.0"),
             number("torque", "N m", any(), "required for constant-torque", "the constant torque", "1.0")}));
  // Several drives and loads (SceneLoads.cpp), one variant per type.
  auto driveType = [](const std::string& type) {
    KeySpec s = choice("type", {"prescribed-speed", "constant-torque", "torque-speed"}, "required",
                       "what holds or drives the spin (selects the other keys)");
    s.example = "\"" + type + "\"";
    return s;
  };
  const KeySpec driveShaft = text("shaft", "required unless body", "the shaft's name", "\"driving\"");
  const KeySpec driveStation =
      number("station", "m", any(), "required unless body", "a node of the shaft that carries the spin", "0.254");
  // A rigid body's joint instead of a shaft node (SceneLoads.cpp).
  const KeySpec driveBody = text("body", "unset",
                                 "instead of shaft and station: a [[bodies]] entry on a pin or a slider, whose one "
                                 "coordinate is driven (on a slider torque is a force [N], speed [m/s], c [N s/m]; "
                                 "the body's initial rate is its own: a prescribed speed sets it, or must agree with "
                                 "its rate key). Modal analyses refuse scenes with drives or loads on bodies",
                                 "\"crank\"");
  const KeySpec initialSpeed = number("speed", "rad/s", magnitude(1e6), "the nominal speed",
                                      "the initial spin; on the first entry without a [drive], the nominal speed "
                                      "(every other must agree with it times the gear ratio)",
                                      "100.0");
  t.push_back(variant(
      "drives[]", equals("type", "prescribed-speed"),
      "A prescribed spin rate at a node (Drive.h): constant (speed) or a profile through (times, speeds), "
      "interpolated linearly and held beyond its ends (a run-up or coast-down: two rows make a ramp). Its work is "
      "the constraint torque's. In modes, Campbell diagrams and responses the spin is held (removed), as for "
      "[drive]. At most one prescribed speed per spin (one per modal shaft).",
      {driveType("prescribed-speed"), driveShaft, driveStation, driveBody,
       number("speed", "rad/s", magnitude(1e6), "see meaning",
              "a constant prescribed speed (give speed, or times and speeds)", "100.0"),
       numbers("times", "s", any(), "see meaning", "the profile's times, strictly increasing, at least two",
               "[0.0, 1.0]"),
       numbers("speeds", "rad/s", magnitude(1e6), "see meaning",
               "the profile's speeds, one per time; speeds at t = 0 is the initial spin", "[100.0, 100.0]")}));
  t.push_back(variant(
      "drives[]", equals("type", "constant-torque"),
      "A constant torque on a node's spin (Drive.h); in modal analyses it adds nothing.",
      {driveType("constant-torque"), driveShaft, driveStation, driveBody,
       number("torque", "N m", any(), "required", "the torque (positive: along the spin axis)", "1.0"), initialSpeed}));
  t.push_back(variant(
      "drives[]", equals("type", "torque-speed"),
      "A motor's torque-speed curve T(phi.) on a node's spin (Drive.h), interpolated linearly and held beyond its "
      "ends. In modal analyses its slope -dT/dOmega at the reference speed is a damping on the spin (negative where "
      "the torque rises with speed; a central difference across a row of the curve).",
      {driveType("torque-speed"), driveShaft, driveStation, driveBody,
       numbers("curve_speeds", "rad/s", magnitude(1e6), "required",
               "the curve's speeds, strictly increasing, at least two", "[0.0, 200.0]"),
       numbers("curve_torques", "N m", any(), "required", "the torque at each speed", "[1.0, 0.0]"), initialSpeed}));
  auto loadType = [](const std::string& type) {
    KeySpec s = choice("type", {"torque", "damper"}, "required", "a load torque or a rotary damper");
    s.example = "\"" + type + "\"";
    return s;
  };
  t.push_back(variant("loads[]", equals("type", "torque"),
                      "A constant load torque T_L on a node's spin (RotaryLoad.h): -T_L on the spin, resisting a "
                      "positive spin, not reversing with it; its work leaves the model (the \"loads\" work probe).",
                      {loadType("torque"), driveShaft, driveStation, driveBody,
                       number("torque", "N m", any(), "required", "the load torque T_L", "1.0")}));
  t.push_back(variant("loads[]", equals("type", "damper"),
                      "A rotary damper to ground on a node's spin (RotaryLoad.h): -c phi.; it dissipates c phi.^2 "
                      "and adds c to the spin's damping in modal analyses.",
                      {loadType("damper"), driveShaft, driveStation, driveBody,
                       number("c", "N m s/rad", nonNegative(), "required", "the damping coefficient c", "0.01")}));
  // Unbalance and gravity (SceneModel::buildUnbalances, buildGravity).
  t.push_back(table(
      "unbalances[]",
      "A static unbalance at a shaft node (Unbalance.h): a point mass at an eccentricity from the axis, turning "
      "with the node's spin; its force on the node is m e phi.^2 along the mass's direction (the phi.. term and the "
      "mass's own inertia are left out: use it at a steady speed, with m small against the node's mass).",
      {text("shaft", "required", "the shaft's name", "\"driven\""),
       number("station", "m", any(), "required",
              "a node of the shaft that carries V, W and the spin (lateral-torsion or full6)", "0.127"),
       number("mass", "kg", nonNegative(), "required", "the unbalance mass m", "0.001"),
       number("eccentricity", "m", nonNegative(), "required",
              "its distance e from the axis (m e: the unbalance [kg m])", "0.01"),
       number("phase_deg", "deg", any(), "0",
              "its angle from the node's y axis towards z at zero spin angle (V = e cos, W = e sin)", "0.0")}));
  t.push_back(
      table("gravity",
            "Uniform gravity on the masses of every body (Simbody's Force::Gravity). Refused for scenes with a "
            "modal shaft or rod: their carrier bodies are unit-mass stand-ins, not the body's mass (ModalCarriers.h).",
            {numbers("g", "m/s^2", any(), "required", "[gx, gy, gz] in Ground (the shafts' axis is Ground x)",
                     "[0.0, -9.81, 0.0]")}));
  // Constant point loads (SceneStaticLoads.cpp, StaticAnalysis.h).
  t.push_back(table(
      "static_loads[]",
      "A constant point load at a shaft node, fixed in Ground (Simbody's Force::ConstantForce and ConstantTorque on "
      "the node body): what `flexmech static` deflects the shaft under, with gravity; a time run feels it too. "
      "Node shafts only (a modal shaft has no node bodies). At least one of force and moment.",
      {text("shaft", "required", "the shaft's name", "\"driven\""),
       number("station", "m", any(), "required", "a node of the shaft", "0.127"),
       numbers("force", "N", any(), "[0, 0, 0]", "[Fx, Fy, Fz] in Ground (the shafts' axis is Ground x)",
               "[0.0, -1000.0, 0.0]"),
       numbers("moment", "N m", any(), "[0, 0, 0]", "[Mx, My, Mz] in Ground", "[0.0, 0.0, 0.0]")}));
  // Rigid bodies, loops and couplings (SceneBodies.cpp).
  const std::vector<std::string> joints{"weld", "pin", "slider", "ball", "universal", "bushing"};
  auto bodyKeys = [&](const std::string& joint) {
    KeySpec j = choice("joint", joints, "required", "the joint to the parent (selects the other keys)");
    j.example = "\"" + joint + "\"";
    return std::vector<KeySpec>{
        text("name", "required", "the body's name (unique, not \"ground\")", "\"arm\""),
        j,
        number("mass", "kg", positive(), "required", "mass", "1.0"),
        numbers("mass_center", "m", magnitude(1e3), "[0.0, 0.0, 0.0]", "the mass centre in the body frame",
                "[0.0, 0.0, 0.0]"),
        numbers("inertia", "kg m^2", any(), "required",
                "about the mass centre in the body frame: [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] "
                "(positive definite, each principal moment at most the sum of the others)",
                "[0.01, 0.01, 0.01]"),
        text("parent", "\"ground\"", "\"ground\" or a body defined before this one (not with shaft)", "\"ground\""),
        text("shaft", "none", "the parent is a node of this shaft (node shafts only; with station)", "\"driven\""),
        number("station", "m", any(), "none", "with shaft: the parent node", "0.284"),
        numbers("joint_in_parent", "m", magnitude(1e3), "[0.0, 0.0, 0.0]",
                "the joint's location in the parent's frame (a shaft node's: x along the axis)", "[0.0, 0.0, 0.0]"),
        numbers("joint_in_body", "m", magnitude(1e3), "[0.0, 0.0, 0.0]", "the joint's location in the body frame",
                "[0.0, 0.0, 0.0]"),
    };
  };
  auto bodyVariant = [&](const std::string& joint, const std::string& meaning, std::vector<KeySpec> extra) {
    std::vector<KeySpec> keys = bodyKeys(joint);
    for (KeySpec& k : extra) keys.push_back(std::move(k));
    t.push_back(variant("bodies[]", equals("joint", joint), meaning, std::move(keys)));
  };
  bodyVariant("weld", "A rigid body welded to its parent.", {});
  bodyVariant(
      "pin", "A rigid body turning about an axis fixed in its parent.",
      {numbers("axis", "", any(), "[0.0, 0.0, 1.0]", "the pin's axis in the parent's frame", "[0.0, 0.0, 1.0]"),
       number("angle_deg", "deg", any(), "0", "the initial angle (held while [[loops]] are closed at the start)",
              "0.0"),
       number("rate", "rad/s", magnitude(1e6), "0",
              "the initial angular rate (held when loops are closed); modes and campbell turn the body at rate / "
              "drive.speed times their speed",
              "0.0")});
  bodyVariant(
      "slider", "A rigid body translating along an axis fixed in its parent.",
      {numbers("axis", "", any(), "[1.0, 0.0, 0.0]", "the sliding direction in the parent's frame", "[1.0, 0.0, 0.0]"),
       number("position", "m", magnitude(1e3), "0", "the initial position (held when loops are closed)", "0.0"),
       number("velocity", "m/s", any(), "0", "the initial velocity (held when loops are closed)", "0.0")});
  bodyVariant("ball", "A rigid body turning freely about a point of its parent (quaternion coordinates).", {});
  bodyVariant(
      "universal", "A rigid body on a universal joint: about axis, then about axis2 as turned.",
      {numbers("axis", "", any(), "[1.0, 0.0, 0.0]", "the first axis in the parent's frame", "[1.0, 0.0, 0.0]"),
       numbers("axis2", "", any(), "[0.0, 1.0, 0.0]",
               "the second axis in the parent's frame at zero angles (perpendicular to axis)", "[0.0, 1.0, 0.0]")});
  bodyVariant(
      "bushing",
      "A rigid body on six coordinates (x-y-z angles, then translations of the joint frame in the parent's) held "
      "by a linear spring and damper (Simbody's Force::LinearBushing): a flexible coupling or mount.",
      {numbers("rotational_stiffness", "N m/rad", nonNegative(), "required", "[kx, ky, kz] about the joint axes",
               "[1000.0, 1000.0, 1000.0]"),
       numbers("translational_stiffness", "N/m", nonNegative(), "required", "[kx, ky, kz] along the joint axes",
               "[1e6, 1e6, 1e6]"),
       numbers("rotational_damping", "N m s/rad", nonNegative(), "[0.0, 0.0, 0.0]", "[cx, cy, cz]", "[0.0, 0.0, 0.0]"),
       numbers("translational_damping", "N s/m", nonNegative(), "[0.0, 0.0, 0.0]", "[cx, cy, cz]", "[0.0, 0.0, 0.0]")});
  const std::vector<std::string> loopTypes{"ball", "weld", "point-on-line"};
  auto loopKeys = [&](const std::string& type) {
    KeySpec k = choice("type", loopTypes, "required", "the constraint (selects the other keys)");
    k.example = "\"" + type + "\"";
    return std::vector<KeySpec>{
        k,
        text("body1", "required", "\"ground\" or a body", "\"ground\""),
        numbers("point1", "m", magnitude(1e3), "[0.0, 0.0, 0.0]", "the point on body1 (its frame)", "[0.0, 0.0, 0.0]"),
        text("body2", "required", "\"ground\" or a body (not body1)", "\"arm\""),
        numbers("point2", "m", magnitude(1e3), "[0.0, 0.0, 0.0]", "the point on body2 (its frame)", "[0.0, 0.0, 0.0]"),
    };
  };
  t.push_back(
      variant("loops[]", equals("type", "ball"), "point1 and point2 coincide (Constraint::Ball).", loopKeys("ball")));
  t.push_back(variant("loops[]", equals("type", "weld"),
                      "The bodies keep the relative pose of the start with point1 on point2 (Constraint::Weld).",
                      loopKeys("weld")));
  std::vector<KeySpec> online = loopKeys("point-on-line");
  online.push_back(
      numbers("axis", "", any(), "[0.0, 0.0, 1.0]", "the line's direction in body1's frame", "[0.0, 0.0, 1.0]"));
  t.push_back(variant("loops[]", equals("type", "point-on-line"),
                      "point2 stays on the line through point1 along axis (Constraint::PointOnLine).",
                      std::move(online)));
  t.push_back(table(
      "couplings[]",
      "A flexible coupling (Simbody's Force::LinearBushing) between two of Ground, a body and a shaft node: frames "
      "at location, parallel to Ground in the start pose (zero joint coordinates, undeformed shafts at zero spin "
      "angle); torques from x-y-z angles of one frame in the other, forces from their offset.",
      {text("body1", "see meaning", "side 1: \"ground\" or a body (or shaft1 and station1)", "\"ground\""),
       text("shaft1", "none", "side 1: a node shaft", "\"driven\""),
       number("station1", "m", any(), "none", "side 1: the node", "0.284"),
       text("body2", "see meaning", "side 2: \"ground\" or a body (or shaft2 and station2)", "\"arm\""),
       text("shaft2", "none", "side 2: a node shaft", "\"driven\""),
       number("station2", "m", any(), "none", "side 2: the node", "0.254"),
       numbers("location", "m", magnitude(1e3), "side 2's origin",
               "[x, y, z] in Ground of the coupling's centre in the start pose (default: side 2's node station or "
               "body frame origin)",
               "[0.0, 0.0, 0.0]"),
       numbers("rotational_stiffness", "N m/rad", nonNegative(), "required", "[kx, ky, kz] about Ground's axes",
               "[1000.0, 1000.0, 1000.0]"),
       numbers("translational_stiffness", "N/m", nonNegative(), "required", "[kx, ky, kz] along Ground's axes",
               "[1e6, 1e6, 1e6]"),
       numbers("rotational_damping", "N m s/rad", nonNegative(), "[0.0, 0.0, 0.0]", "[cx, cy, cz]", "[0.0, 0.0, 0.0]"),
       numbers("translational_damping", "N s/m", nonNegative(), "[0.0, 0.0, 0.0]", "[cx, cy, cz]",
               "[0.0, 0.0, 0.0]")}));
  t.push_back(table(
      "mechanism", "The quick-return mechanism (QuickReturnMechanism.h).",
      {number("pivot_distance", "m", length, "required", "l_g: the pivot A at l_g along +Z from the crank centre O",
              "0.59997"),
       choice("geometry", {"law-of-sines", "printed-eq28"}, "\"law-of-sines\"",
              "the rod angle: the exact triangle or the paper's printed Eq. (28)"),
       boolean("rotational_condition", "true", "Eq. (33): the rod slope follows the crank's tilt", "true"),
       number("smoothing", "", closed(0, 0.5), "0.25",
              "the sliding joint's centreline smoothing, a fraction of the shorter element next to a node", "0.25"),
       sub("crank", KeyType::Table, "required", "the crank"),
       sub("rod", KeyType::Table, "required", "the flexible rod")}));
  std::vector<KeySpec> coupled = crankCommon();
  coupled.push_back(text("shaft", "required", "coupled: the shaft the crank is welded to", "\"driven\""));
  coupled.push_back(number("station", "m", any(), "required",
                           "coupled: its node (the crank points along the node's y axis at zero spin angle)", "0.284"));
  t.push_back(variant("mechanism.crank", {Selector::Kind::KeyPresent, "shaft", ""},
                      "The crank of a mechanism coupled to a shaft.", std::move(coupled)));
  std::vector<KeySpec> uncoupled = crankCommon();
  uncoupled.push_back(
      number("speed", "rad/s", magnitude(1e6), "required", "uncoupled: the constant crank speed", "10.0"));
  uncoupled.push_back(numbers("origin", "m", magnitude(1e3), "[0, 0, 0]", "uncoupled: [x, y, z] of the crank centre O",
                              "[0.0, 0.0, 0.0]"));
  uncoupled.push_back(number("angle_deg", "deg", any(), "0", "uncoupled: the initial crank angle", "0.0"));
  t.push_back(variant("mechanism.crank", {Selector::Kind::KeyAbsent, "shaft", ""},
                      "The crank of an uncoupled mechanism, driven at constant speed.", std::move(uncoupled)));
  std::vector<KeySpec> rod{
      number("length", "m", length, "required", "L (longer than pivot_distance + the crank's length)", "1.0"),
      text("material", "required", "a material of [materials]", "\"rod_aluminium\""),
      text("section", "required", "a section of [sections]", "\"rod\""),
      integer("elements", closed(1, 1000), "required", "number of equal elements", "6"),
      choice("mass", kNodeMass, "\"rigid-half-elements\"", "node inertia of the node bodies (NodeMass.h)"),
      boolean("torsion", "false", "whether the rod carries torsion (nodes only)", "false"),
  };
  for (KeySpec& k : modalKeys("rod")) rod.push_back(std::move(k));
  rod.push_back(integer("out_of_plane_corrections", atLeast(1), "1",
                        "modal: stations of the out-of-plane static corrections (force and moment), spread evenly "
                        "over the joint's range l_g -+ l_c, ends included; 1: at l_g alone. Each is a node of the "
                        "basis mesh (at most basis_elements; stations too close for the mesh are refused). The "
                        "first out-of-plane mode is within 0.1 % of the full model at K = 17 (FlexibleRod.h)",
                        "3"));
  t.push_back(table("mechanism.rod", "The flexible rod through the sliding joint (FlexibleRod.h).", std::move(rod)));
  t.push_back(table(
      "integrator", "The time integrator (IntegratorSettings.h).",
      {choice("type",
              {"rk-merson", "rk-feldberg", "rk3", "rk2", "cpodes", "verlet", "semi-explicit-euler2", "explicit-euler",
               "rk4-fixed", "generalized-alpha"},
              "\"rk-merson\"",
              "Simbody's integrators, the hand-rolled fixed-step RK4, or the implicit fixed-step "
              "generalized-alpha (GeneralizedAlphaStepper.h)"),
       number("accuracy", "", {1e-14, 1, false, true}, "1e-6",
              "relative accuracy (generalized-alpha: its Newton tolerance)", "1e-6"),
       number("constraint_tolerance", "", {1e-15, 1, false, true}, "1e-8", "constraint tolerance", "1e-8"),
       number("fixed_step", "s", nonNegative(), "0",
              "a fixed step (0: variable; required for rk4-fixed and generalized-alpha)", "1e-5"),
       number("max_step", "s", nonNegative(), "0", "the largest step (0: no bound)", "1e-4"),
       integer("order_limit", closed(0, 5), "0", "cpodes only: the highest order (0: the integrator's own, 5)", "0"),
       number("rho_inf", "", closed(0, 1), "0.9",
              "generalized-alpha only: spectral radius at infinite step (1: no numerical damping; 0: the "
              "highest modes removed in one step)",
              "0.9"),
       integer("jacobian_refresh_steps", atLeast(1), "50",
               "generalized-alpha only: the Jacobian is kept at most this many steps (also refreshed when Newton "
               "slows or fails); a stale one slows Newton, it does not change the solution",
               "50")}));
  t.push_back(table("run", "Duration and output.",
                    {number("duration", "s", positive(1e5), "required", "simulated time", "0.2"),
                     number("output_interval", "s", positive(), "required",
                            "time between CSV rows (at most the duration; at most 1e7 rows)", "1e-4"),
                     number("cpu_limit", "s", nonNegative(), "0",
                            "CPU seconds after which the run fails with a message naming the limit (0: none)", "0"),
                     choice("initial_deflection", {"none", "static"}, "\"none\"",
                            "none: start undeformed; static: start from the static deflection under gravity and "
                            "[[static_loads]] at rest (StaticAnalysis.h), then spin as usual (rotor scenes without "
                            "a mechanism)")}));
  auto kind = [](const std::string& k) {
    KeySpec s = choice("kind", {"node", "energy", "drive", "mesh", "tip", "joint", "work", "body", "reaction"},
                       "required", "what the probe measures (selects the other keys)");
    s.example = "\"" + k + "\"";
    return s;
  };
  const KeySpec name = text("name", "from the probe", kProbeName, "\"column\"");
  t.push_back(variant("probes[]", equals("kind", "node"), "A node coordinate of a shaft.",
                      {kind("node"), text("shaft", "required", "the shaft's name", "\"driven\""),
                       number("station", "m", any(), "required", "a node of the shaft", "0.284"),
                       choice("dof", {"ux", "uy", "uz", "rx", "ry", "rz", "alpha"}, "required",
                              "the coordinate (alpha: torsion on top of the nominal spin)"),
                       boolean("rate", "false", "its rate instead", "false"), name}));
  t.push_back(variant(
      "probes[]", equals("kind", "energy"), "The system's energy.",
      {kind("energy"), choice("quantity", {"total", "kinetic", "potential"}, "\"total\"", "which energy"), name}));
  t.push_back(variant("probes[]", equals("kind", "drive"),
                      "The first drive's torque or power ([drive], else the first of [[drives]]).",
                      {kind("drive"), choice("quantity", {"torque", "power"}, "required", "which"), name}));
  t.push_back(variant(
      "probes[]", equals("kind", "work"),
      "Integrated work [J] (a PowerMeter's z state, SceneLoads.cpp): drives = Int P of the drives; loads = Int T_L "
      "phi. of the load torques; excitation = Int P of the unbalances and transmission errors; dissipation = Int "
      "P_d of bearings, meshes, dampers and the rod (node shafts only). Balance: drives + excitation = "
      "(E(t) - E(0)) + dissipation + loads, E the total energy probe.",
      {kind("work"), choice("quantity", {"drives", "loads", "excitation", "dissipation"}, "required", "which work"),
       integer("index", atLeast(0), "all",
               "drives: one drive ([drive] first, then [[drives]]); loads: one entry of [[loads]] (a damper's: "
               "what it dissipates)",
               "0"),
       name}));
  t.push_back(variant("probes[]", equals("kind", "mesh"), "A gear mesh's deflection or force.",
                      {kind("mesh"), integer("pair", atLeast(0), "required", "the gear pair's index (from 0)", "0"),
                       choice("quantity", {"deflection", "force"}, "required", "which"), name}));
  t.push_back(variant("probes[]", equals("kind", "tip"), "The rod tip's deflection.",
                      {kind("tip"), choice("quantity", {"u", "v", "w", "beta", "gamma"}, "required", "which"),
                       choice("frame", {"paper", "pin"}, "\"paper\"",
                              "paper: the rod frame of Eq. (29), from the crank angle; pin: through the displaced pin"),
                       name}));
  t.push_back(variant("probes[]", equals("kind", "joint"), "The sliding joint.",
                      {kind("joint"),
                       choice("quantity", {"station", "residual"}, "required",
                              "the joint's station on the rod, or its constraint residual"),
                       name}));
  const KeySpec component = choice("component", {"x", "y", "z"}, "\"x\"", "which component, in Ground");
  t.push_back(variant(
      "probes[]", equals("kind", "body"),
      "A body of [[bodies]]: a point's motion, its orientation or joint coordinates.",
      {kind("body"), text("body", "required", "the body's name", "\"arm\""),
       choice("quantity", {"position", "velocity", "orientation", "angular_velocity", "coordinate", "rate"}, "required",
              "a point's position or velocity in Ground, the body's x-y-z angles or angular velocity in Ground, or "
              "its joint's coordinate or speed number index (pin: angle, slider: position)"),
       component,
       numbers("point", "m", magnitude(1e3), "[0.0, 0.0, 0.0]", "position, velocity: the point in the body frame",
               "[0.0, 0.0, 0.0]"),
       integer("index", atLeast(0), "0", "coordinate, rate: which coordinate of the joint", "0"), name}));
  t.push_back(variant("probes[]", equals("kind", "reaction"),
                      "The joint's reaction on a body of [[bodies]] at the joint, in Ground (from the accelerations).",
                      {kind("reaction"), text("body", "required", "the body's name", "\"arm\""),
                       choice("quantity", {"force", "moment"}, "required", "which"), component, name}));
  return t;
}

// 1e6 rather than 1e+06.
std::string formatBound(double x) {
  std::ostringstream s;
  s << x;
  std::string out = s.str();
  for (const char* from : {"e+0", "e+", "e-0"}) {
    const size_t at = out.find(from);
    if (at != std::string::npos) out.replace(at, std::string(from).size(), std::string(from) == "e-0" ? "e-" : "e");
  }
  return out;
}

}  // namespace

const char* toString(KeyType type) {
  switch (type) {
    case KeyType::Number: return "number";
    case KeyType::Integer: return "integer";
    case KeyType::Boolean: return "boolean";
    case KeyType::String: return "string";
    case KeyType::Choice: return "string (choice)";
    case KeyType::Numbers: return "array of numbers";
    case KeyType::Strings: return "array of strings";
    case KeyType::Table: return "table";
    case KeyType::TableArray: return "array of tables";
    case KeyType::NamedTables: return "tables by name";
  }
  return "?";
}

bool Range::contains(double x) const { return (minOpen ? x > min : x >= min) && (maxOpen ? x < max : x <= max); }

std::string Range::describe() const {
  const bool lo = !std::isinf(min), hi = !std::isinf(max);
  if (lo && hi) {
    return std::string(minOpen ? "(" : "[") + formatBound(min) + ", " + formatBound(max) + (maxOpen ? ")" : "]");
  }
  if (lo) return (minOpen ? "> " : ">= ") + formatBound(min);
  if (hi) return (maxOpen ? "< " : "<= ") + formatBound(max);
  return "";
}

std::string Selector::describe() const {
  switch (kind) {
    case Kind::Always: return "";
    case Kind::KeyEquals: return key + " = \"" + value + "\"";
    case Kind::KeyPresent: return key + " given";
    case Kind::KeyAbsent: return key + " not given";
  }
  return "";
}

std::vector<std::string> TableSpec::getKeyNames() const {
  std::vector<std::string> names;
  for (const KeySpec& k : keys) names.push_back(k.name);
  return names;
}

const KeySpec* TableSpec::findKey(const std::string& name) const {
  for (const KeySpec& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

SceneSchema::SceneSchema(std::vector<TableSpec> tables) : tables_(std::move(tables)) {}

std::vector<const TableSpec*> SceneSchema::getVariants(const std::string& path) const {
  std::vector<const TableSpec*> out;
  for (const TableSpec& t : tables_)
    if (t.path == path) out.push_back(&t);
  return out;
}

std::vector<std::string> SceneSchema::getKeyNames(const std::string& path) const {
  const auto variants = getVariants(path);
  if (variants.size() != 1)
    throw std::logic_error("scene schema: '" + path + "' has " + std::to_string(variants.size()) + " variants");
  return variants.front()->getKeyNames();
}

const TableSpec& SceneSchema::getVariant(const std::string& path, const std::string& selectorValue) const {
  for (const TableSpec* t : getVariants(path))
    if (t->selector.kind == Selector::Kind::KeyEquals && t->selector.value == selectorValue) return *t;
  throw std::logic_error("scene schema: no variant '" + selectorValue + "' of '" + path + "'");
}

const TableSpec& SceneSchema::getVariantByPresence(const std::string& path, bool selectorKeyPresent) const {
  const Selector::Kind want = selectorKeyPresent ? Selector::Kind::KeyPresent : Selector::Kind::KeyAbsent;
  for (const TableSpec* t : getVariants(path))
    if (t->selector.kind == want) return *t;
  throw std::logic_error("scene schema: no such variant of '" + path + "'");
}

const std::vector<std::string>& SceneSchema::getChoices(const std::string& path, const std::string& key) const {
  for (const TableSpec* t : getVariants(path))
    if (const KeySpec* k = t->findKey(key); k && k->type == KeyType::Choice) return k->choices;
  throw std::logic_error("scene schema: no choice key '" + key + "' in '" + path + "'");
}

const SceneSchema& getSceneSchema() {
  static const SceneSchema schema(makeTables());
  return schema;
}

}  // namespace flexmech::scene
