// Pinocchio C++ timing of RNEA and CRBA on one model at one state, for benches/pinocchio/compare.sh (the leg of
// Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped walking robot", and the
// KUBIR-2 arm of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", 2007, from their exported
// URDFs). Usage: bench MODEL.txt GRAVITY_Z Q V A, with Q, V, A comma-separated. Prints the median of 15 batches of
// 200,000 calls of each algorithm, then the torques and the (symmetrised) mass matrix at that state so the
// script can check that both sides compute the same numbers.
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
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
static Eigen::VectorXd parse(const char* s, int n, const char* what) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::strtod(tok.c_str(), nullptr));
  if ((int)v.size() != n) {
    std::fprintf(stderr, "%s: %zu values, the model has %d degrees of freedom\n", what, v.size(), n);
    std::exit(2);
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), n);
}
int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s MODEL.txt GRAVITY_Z Q V A (comma-separated)\n", argv[0]);
    return 2;
  }
  Model model;
  model.loadFromText(argv[1]);
  model.gravity.linear() << 0.0, 0.0, std::strtod(argv[2], nullptr);
  Data data(model);
  const int n = model.nv;
  Eigen::VectorXd q = parse(argv[3], n, "Q"), v = parse(argv[4], n, "V"), a = parse(argv[5], n, "A");
  double t_rnea = median_ns([&] { rnea(model, data, q, v, a); asm volatile("" ::: "memory"); });
  double t_crba = median_ns([&] { crba(model, data, q); asm volatile("" ::: "memory"); });
  std::printf("pinocchio_rnea_ns %.1f\npinocchio_crba_ns %.1f\n", t_rnea, t_crba);
  Eigen::VectorXd tau = rnea(model, data, q, v, a);
  Eigen::MatrixXd m = crba(model, data, q);
  m.triangularView<Eigen::StrictlyLower>() = m.transpose().triangularView<Eigen::StrictlyLower>();
  std::printf("tau");
  for (int i = 0; i < n; ++i) std::printf(" %.17g", tau[i]);
  std::printf("\nmass_matrix");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) std::printf(" %.17g", m(i, j));
  std::printf("\n");
}
