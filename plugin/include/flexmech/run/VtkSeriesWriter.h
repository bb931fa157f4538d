#pragma once
/** @file
Pictures of motion: the deformed shafts and rods as a VTK time series that
ParaView opens (one PolyData file, .vtp, per output time and a .pvd index).

Each polyline is a list of points, each point a station on a mobilized body
(a node body's origin, or any point fixed on a body). Every file holds the
points' positions in Ground at that time and, as point data, the displacement
from their positions in the first frame's reference state ("displacement", m),
so a viewer can magnify deflections with a Warp By Vector filter, and
("elastic", m) the elastic deflection alone, measured from each body's rigid
reference motion (BodyPolyline::calcElasticInGround: a shaft's axis, the rod
frame on its rocking root; zero for a rigid link): magnifying "elastic" draws
the mechanism's gross motion true to scale (flexmech_plot.py animate does). A
polyline without a rigid reference (a user's, deformable) has its displacement
from the first frame there too.
*/
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/BodyPolyline.h"

namespace flexmech {

class VtkSeriesWriter {
 public:
  using Polyline = BodyPolyline;

  /// Files go to `directory` (created), named `stem`_NNNNN.vtp and `stem`.pvd.
  VtkSeriesWriter(std::string directory, std::string stem = "frame");
  void addPolyline(Polyline line);
  /// The displacement reference: positions in this state (realized to Position).
  void setReference(const SimTK::State& state);
  /// Writes one frame (state realized to Position or later).
  void writeFrame(const SimTK::State& state);
  /// Writes the .pvd index of every frame so far; safe to call repeatedly.
  void writeIndex() const;
  int getNumFrames() const { return static_cast<int>(times_.size()); }

 private:
  std::string directory_, stem_;
  std::vector<Polyline> lines_;
  std::vector<SimTK::Vec3> reference_;
  std::vector<double> times_;
};

}  // namespace flexmech
