#pragma once
// Fixture: the paper's dof orders are allowed in this file only, and only they.
#include <vector>
namespace fixture {
inline const std::vector<int> kPaperShaftOrder{1, 2, 4, 5, 3};
inline const std::vector<int> kPaperRodOrder{0, 1, 2, 4, 5};
inline const std::vector<int> kPaperRodOrderOf7{0};   // expect-hit (the exception is those two names)
inline const double kPaperRodOrderDefault = 0.59997;  // expect-hit (the rest of the line is checked)
}  // namespace fixture
