// SPDX-License-Identifier: MIT
// Reference point for the performance goal: how fast can one core update 2D parallel bonds
// (incremental normal/shear force + bending moment, stress check, force scatter) when the
// data is laid out as well as possible (SoA, lattice order)? A yardstick for benchmarks, not floe code.
// Build: g++ -O3 -march=native -o bond_kernel_limit bond_kernel_limit.cpp; run: ./bond_kernel_limit NX ROWS STEPS
// (140 16 for the d = 5 mm beam size, 280 32 for d = 2.5 mm); it prints bond-steps/s.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>
int main(int argc, char** argv) {
  const int nx = argc > 1 ? std::atoi(argv[1]) : 280, ny = argc > 2 ? std::atoi(argv[2]) : 32;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 2000;
  const double d = 0.0025, r = d / 2, dt = 2e-6, Eb = 1e9, hb = 0.07, S = d * hb, kn = Eb / d, kt = kn / 2;
  const double Iz = 2.0 / 3.0 * hb * r * r * r, sigb = 1e6;
  const int n = nx * ny;
  std::vector<double> x(n), y(n), vx(n, 0), vy(n, 0), w(n, 0), fx(n), fy(n), tq(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      x[j * nx + i] = i * d + (j % 2) * d / 2; y[j * nx + i] = j * d * std::sqrt(3.0) / 2;
      vx[j * nx + i] = 1e-4 * std::sin(i * 0.1); vy[j * nx + i] = 1e-4 * std::cos(j * 0.3);
    }
  std::vector<int> bi, bj;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      double dx = x[b] - x[a], dy = y[b] - y[a];
      if (std::fabs(dx) > 1.5 * d || dy > 1.5 * d) { if (dy > 1.5 * d) break; continue; }
      if (dx * dx + dy * dy < 1.01 * d * d) { bi.push_back(a); bj.push_back(b); }
    }
  const int m = bi.size();
  std::vector<double> Fn(m, 0), Ft(m, 0), M(m, 0);
  std::vector<unsigned char> alive(m, 1);
  long broken = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    for (int a = 0; a < n; ++a) fx[a] = fy[a] = tq[a] = 0;
    for (int k = 0; k < m; ++k) {
      if (!alive[k]) continue;
      const int a = bi[k], b = bj[k];
      const double dx = x[b] - x[a], dy = y[b] - y[a], inv = 1.0 / std::sqrt(dx * dx + dy * dy);
      const double nxv = dx * inv, nyv = dy * inv;
      const double rvx = vx[b] - vx[a] + r * (w[a] + w[b]) * nyv, rvy = vy[b] - vy[a] - r * (w[a] + w[b]) * nxv;
      const double dun = (rvx * nxv + rvy * nyv) * dt, dut = (-rvx * nyv + rvy * nxv) * dt;
      Fn[k] -= kn * S * dun; Ft[k] -= kt * S * dut; M[k] -= kn * Iz * (w[b] - w[a]) * dt;
      const double sig = -Fn[k] / S + std::fabs(M[k]) * r / Iz, tau = std::fabs(Ft[k]) / S;
      if (sig > sigb || tau > sigb) { alive[k] = 0; ++broken; continue; }
      const double Fx = -Fn[k] * nxv - Ft[k] * nyv, Fy = -Fn[k] * nyv + Ft[k] * nxv;
      fx[a] -= Fx; fy[a] -= Fy; fx[b] += Fx; fy[b] += Fy;
      tq[a] += -r * Ft[k] + M[k]; tq[b] += -r * Ft[k] - M[k];
    }
    for (int a = 0; a < n; ++a) { x[a] += vx[a] * dt; y[a] += vy[a] * dt; }
  }
  double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double chk = 0; for (int a = 0; a < n; ++a) chk += fx[a] + tq[a];
  std::printf("particles %d bonds %d steps %d: %.3f s, %.3g bond-steps/s, %.3g particle-steps/s (broken %ld, chk %g)\n",
              n, m, steps, sec, double(m) * steps / sec, double(n) * steps / sec, broken, chk);
}
