# Mechanism parts of issue 4 (quick-return mechanism): flexible rod, sliding joint,
# crank, assembly and probes. RodCenterline and QuickReturnGeometry are pure C++/Eigen.
target_sources(flexmech PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/RodCenterline.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/QuickReturnGeometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/FlexibleRod.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/SlidingJoint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/QuickReturnMechanism.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ConstrainedLinearization.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/CoupledModes.cpp
)
