#pragma once
// Friswell et al. Example 5.9.1 (FriswellExample591.h) as the element layer's
// model on the example's own discretisation: 6 consistent-mass Timoshenko
// elements, Cowper's shear factor, the two disks and bearings, lateral dofs.
// Shared by the tests that reproduce the published frequencies.
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "published/FriswellExample591.h"

namespace flexmech::published {

inline SystemMatrices assembleFriswell591() {
  using B = Friswell591;
  const Material m = Material::fromModuli(B::E, B::G, B::density);
  const BeamProperties p = BeamProperties::from(m, CrossSection::solidCircle(B::diameter / 2, m.calcPoissonRatio()));
  BeamModel rotor = BeamModel::uniform(B::length, 6, p);
  rotor.setCarriedDofs({Uy, Uz, Ry, Rz});
  for (int i = 0; i < 2; ++i) {
    RigidDisk disk;
    B::diskInertia(i, disk.mass, disk.polarInertia, disk.diametralInertia);
    rotor.addDisk(rotor.findNode(B::diskStation[i]), disk);
  }
  for (int node : {0, 6})
    rotor.addBearing(node, Eigen::Matrix2d::Identity() * B::bearingStiffness, Eigen::Matrix2d::Zero());
  return rotor.assemble(MassRepresentation::Consistent);
}

}  // namespace flexmech::published
