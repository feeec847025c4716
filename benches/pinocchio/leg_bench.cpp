// Pinocchio C++ timing of RNEA and CRBA on one leg of the Kim & Kim biped (the URDF of `biped-cosim urdf leg`, fixed at the
// foot), at the state of `benches/gait.rs` (leg_rnea, leg_mass_matrix). Median of 15 batches of 200,000 calls.
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>
using namespace pinocchio;
template <class F> double median_ns(F f, int reps = 200000) {
  std::vector<double> meds;
  for (int r = 0; r < 15; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) f();
    auto t1 = std::chrono::steady_clock::now();
    meds.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / reps);
  }
  std::sort(meds.begin(), meds.end());
  return meds[meds.size() / 2];
}
int main(int argc, char** argv) {
  Model model;
  model.loadFromText(argv[1]);
  Data data(model);
  Eigen::VectorXd q(6), v(6), a(6);
  q << 1.55, 0.2, 1.1, 0.01, 1.3, -0.02;
  v << 0.3, -1.0, 2.0, 0.1, -0.5, 0.2;
  a << -3.0, 5.0, 1.0, 0.4, 2.0, -1.0;
  double t_rnea = median_ns([&] { rnea(model, data, q, v, a); asm volatile("" ::: "memory"); });
  double t_crba = median_ns([&] { crba(model, data, q); asm volatile("" ::: "memory"); });
  std::printf("pinocchio_rnea_ns %.1f\npinocchio_crba_ns %.1f\n", t_rnea, t_crba);
}
