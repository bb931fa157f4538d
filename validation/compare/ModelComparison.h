#pragma once
/** @file
The Simbody model and the reference formulation run on the same scene, and
their differences (issue 6, "The comparison").

Both runs start from the same state (undeformed, spinning at the nominal speeds,
the rod on the rigid kinematics of its crank) and write the same tip columns
(flexmech_reference::getTipColumnNames(): tip u, v, w, beta, gamma in the paper's
rod frame of Eq. (29), and v, w, beta, gamma in the frame through A and the
displaced pin) at the scene's output interval. The Simbody run uses the scene's
integrator; the reference uses fixed-step RK4 (ReferenceScene.h).

Differences are Simbody minus reference at the common output times. Over the
window [t0, t1] each column gets

    max_abs   = max |d|,                 rms = sqrt(mean d^2)
    peak      = max over both runs of |value|
    rel_max   = max_abs / peak,          rel_rms = rms / peak

(rel_* are NaN when the peak is at round-off, below 1e-15 m or rad: w and beta
in the planar uncoupled scene). CPU time of each model is the CPU time of the thread that ran it,
measured in the same process one after the other.
*/
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flexmech/scene/SceneReader.h"
#include "flexmech_reference/ReferenceScene.h"

namespace flexmech_compare {

struct ComparisonOptions {
  flexmech_reference::ReferenceSceneOptions reference;
  double windowStart = 0;                                       ///< t0 [s]
  double windowEnd = std::numeric_limits<double>::quiet_NaN();  ///< t1 [s]; NaN: the run's end
};

/// One run's tip columns at its output times.
struct ModelRun {
  std::vector<double> time;
  std::vector<std::vector<double>> columns;  ///< [column][row], getTipColumnNames() order
  /// Model-specific columns written after the tip columns (not compared): Simbody's tip
  /// in its own rod frame F, the reference's crank angle, joint position and energies.
  std::vector<std::string> extraNames;
  std::vector<std::vector<double>> extraColumns;
  double cpuSeconds = 0, wallSeconds = 0;
  bool completed = true;
  std::string failure;
  nlohmann::json record;  ///< parameters and integrator statistics
};

struct ColumnDifference {
  std::string column;
  double maxAbs = 0, rms = 0, peak = 0, peakSimbody = 0, peakReference = 0, relMax = 0, relRms = 0;
  double timeOfMax = 0;
};

struct ComparisonResult {
  ModelRun simbody, reference;
  std::vector<ColumnDifference> differences;  ///< getTipColumnNames() order
  double windowStart = 0, windowEnd = 0;
  const ColumnDifference& get(const std::string& column) const;
};

/// Runs both models on `document` (overrides already applied) and, if `outDir` is
/// not empty, writes simbody.csv, reference.csv, difference.csv and record.json
/// there. Throws flexmech::scene::SceneError for a scene either model rejects,
/// std::runtime_error if the runs' output times do not match.
ComparisonResult compareModels(const flexmech::scene::SceneDocument& document, const ComparisonOptions& options,
                               const std::filesystem::path& outDir);

/// summary.md text for a result (scene name, window, table of differences, CPU times).
std::string formatSummary(const ComparisonResult& result, const std::string& command);

}  // namespace flexmech_compare
