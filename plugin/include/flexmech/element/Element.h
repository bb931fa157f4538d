#pragma once
/** @file
The element layer in one include: pure Eigen, no Simbody. */
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Dofs.h"
#include "flexmech/element/Material.h"
#include "flexmech/element/ModalBasis.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/element/NodeMass.h"
#include "flexmech/element/RigidDisk.h"
#include "flexmech/element/ShapeFunctions.h"
#include "flexmech/element/TimoshenkoElement.h"
