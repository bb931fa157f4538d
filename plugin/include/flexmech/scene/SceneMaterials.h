#pragma once
/** @file
The scene file's [materials.NAME] and [sections.NAME] tables as element-layer
objects (SceneSchema.h defines the keys). Shared by SceneModel and by readers
of scene files that build other models from the same data (the reference
formulation in validation/reference), so that both read a material or a section
the same way and report the same messages.
*/
#include <map>
#include <string>

#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "flexmech/scene/SceneReader.h"

namespace flexmech::scene {

/// One [materials.NAME] table: E, density, and exactly one of G and nu.
Material readMaterial(const SceneTable& table, const std::string& name);
/// Every material of the scene's [materials] table, by name.
std::map<std::string, Material> readMaterials(const SceneTable& root);
/// One [sections.NAME] table; the shear factor defaults to Cowper's for the
/// shape and the Poisson ratio nu.
CrossSection readSection(const SceneTable& table, const std::string& name, double nu);

}  // namespace flexmech::scene
