#include "deltaplus/fluid/vorticity.hpp"

#include <cmath>

namespace dp {

template <int D>
ScalarField vorticity(const State<D>& s) {
  const auto& f = s.fluid;
  const auto& kernel = s.params.kernel;
  ScalarField w(f.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < f.size(); ++i) {
    Mat<D> M = Mat<D>::Zero();
    Mat<D> G = Mat<D>::Zero();  // Σ (u_j − u_i) ⊗ ∇_iW_ij V_j
    s.fluid_grid.for_each_neighbor(f.pos, f.pos[i], [&](std::uint32_t j, const Vec<D>& rij, double r2) {
      if (j == i) return;
      const Vec<D> gradV = kernel.grad_factor(std::sqrt(r2)) * f.vol[j] * rij;
      M.noalias() += rij * gradV.transpose();
      G.noalias() += (f.vel[j] - f.vel[i]) * gradV.transpose();
    });
    Mat<D> L;
    bool invertible = false;
    M.computeInverseWithCheck(L, invertible, 1e-3);
    const Mat<D> grad_u = invertible ? Mat<D>(G * L) : G;  // ∂u_a/∂x_b
    if constexpr (D == 2) {
      w[i] = grad_u(1, 0) - grad_u(0, 1);
    } else {
      const Vec<D> om(grad_u(2, 1) - grad_u(1, 2), grad_u(0, 2) - grad_u(2, 0), grad_u(1, 0) - grad_u(0, 1));
      w[i] = om.norm();
    }
  }
  return w;
}

template ScalarField vorticity<2>(const State<2>&);
template ScalarField vorticity<3>(const State<3>&);

}  // namespace dp
