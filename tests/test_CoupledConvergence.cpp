// Reduced version of validation/mechanism_convergence.cpp (coupled half): tip v of the
// paper's coupled scene (examples/scenes/paper_coupled.toml, crank on station 11 of the
// geared rotor) for 2, 4, 6, 8 and 16 rod elements over an eighth of a revolution
// (about one period of the first rod mode), as
// QuickReturnMechanism.TipDeflectionConvergesWithElements does for the uncoupled
// scene. The full study over five revolutions is in
// validation/reports/mechanism_convergence/.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/MechanismRuns.h"

namespace fv = flexmech::validation;

TEST(CoupledConvergence, TipDeflectionConvergesWithElements) {
  const std::vector<int> meshes{2, 4, 6, 8, 16};
  const double duration = 0.125 * 2 * M_PI / 100;
  std::vector<fv::TipHistory> h;
  for (int n : meshes)
    h.push_back(fv::runTipHistory(FLEXMECH_EXAMPLE_SCENES_DIR "/paper_coupled.toml", n, duration, 2e-4));
  const double peak16 = h.back().calcPeak();
  std::vector<double> diff;
  for (size_t m = 0; m + 1 < h.size(); ++m) {
    diff.push_back(fv::calcMaxDifference(h[m], h.back()));
    std::printf("%2d elements: peak |v| %.4e m, max |v - v16| = %.3e m (%.2f %% of peak %.4e m), %.2f s CPU\n",
                meshes[m], h[m].calcPeak(), diff.back(), 100 * diff.back() / peak16, peak16, h[m].cpuSeconds);
  }
  ASSERT_GT(peak16, 1e-5);  // the rod deflects: the comparison is not between zeros
  for (size_t m = 0; m + 1 < diff.size(); ++m) EXPECT_GT(diff[m], diff[m + 1]) << meshes[m] << " vs " << meshes[m + 1];
  EXPECT_LT(diff[0], 0.2 * peak16);
  EXPECT_LT(diff[3], 0.02 * peak16);
}
