#include "flexmech/element/Dofs.h"

#include <stdexcept>

namespace flexmech {

std::string dofName(int dof) {
  static const char* names[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  if (dof < 0 || dof >= kDofsPerNode)
    throw std::out_of_range("dofName: dof index " + std::to_string(dof) + " is not in 0..5");
  return names[dof];
}

MatrixXd selectElementDofs(const Matrix12& full, const std::vector<int>& perNodeOrder) {
  const int n = static_cast<int>(perNodeOrder.size());
  std::vector<int> index;
  for (int node = 0; node < 2; ++node)
    for (int dof : perNodeOrder) {
      if (dof < 0 || dof >= kDofsPerNode)
        throw std::out_of_range("selectElementDofs: dof index " + std::to_string(dof) + " is not in 0..5");
      index.push_back(node * kDofsPerNode + dof);
    }
  MatrixXd reduced(2 * n, 2 * n);
  for (int i = 0; i < 2 * n; ++i)
    for (int j = 0; j < 2 * n; ++j) reduced(i, j) = full(index[i], index[j]);
  return reduced;
}

}  // namespace flexmech
