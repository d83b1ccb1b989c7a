#include "host/lti/root_locus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "host/lti/polynomial.hpp"

namespace lazo {
namespace lti {

namespace {

std::vector<std::complex<double>> rawRoots(const TransferFunction& loop, double k) {
  const Eigen::VectorXd p = polyAdd(loop.den, k * loop.num);
  const Eigen::VectorXcd r = polyRoots(p);
  return std::vector<std::complex<double>>(r.data(), r.data() + r.size());
}

// Greedy nearest-neighbour assignment: orders are small, and the grid is refined until steps
// are short, where greedy matching is unambiguous.
std::vector<std::complex<double>> matchTo(const std::vector<std::complex<double>>& previous,
                                          std::vector<std::complex<double>> next) {
  std::vector<std::complex<double>> out(previous.size());
  std::vector<bool> taken(previous.size(), false);
  for (size_t round = 0; round < previous.size() && !next.empty(); ++round) {
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0, bj = 0;
    for (size_t i = 0; i < previous.size(); ++i) {
      if (taken[i]) continue;
      for (size_t j = 0; j < next.size(); ++j) {
        const double d = std::abs(previous[i] - next[j]);
        if (d < best) {
          best = d;
          bi = i;
          bj = j;
        }
      }
    }
    out[bi] = next[bj];
    taken[bi] = true;
    next.erase(next.begin() + static_cast<long>(bj));
  }
  // Roots that went to infinity (a degree drop) stay where they were last seen.
  for (size_t i = 0; i < previous.size(); ++i) {
    if (!taken[i]) out[i] = previous[i];
  }
  return out;
}

}  // namespace

std::vector<std::complex<double>> closedLoopPoles(const TransferFunction& loop, double k) {
  auto r = rawRoots(loop, k);
  std::sort(r.begin(), r.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return r;
}

RootLocus rootLocus(const TransferFunction& loop, std::vector<double> gains) {
  loop.validate();
  std::sort(gains.begin(), gains.end());
  if (gains.empty() || gains.front() != 0) gains.insert(gains.begin(), 0.0);
  for (double k : gains) {
    if (!(k >= 0) || !std::isfinite(k)) {
      throw std::invalid_argument("root locus: gains must be finite and >= 0");
    }
  }
  RootLocus locus;
  locus.openLoopPoles = loop.poles();
  locus.openLoopZeros = loop.zeros();
  locus.gains = gains;
  std::vector<std::complex<double>> current = rawRoots(loop, 0);
  locus.branches.assign(current.size(), {});
  for (double k : gains) {
    current = matchTo(current, rawRoots(loop, k));
    for (size_t i = 0; i < current.size(); ++i) locus.branches[i].push_back(current[i]);
  }
  return locus;
}

RootLocus rootLocus(const TransferFunction& loop, double kMin, double kMax, int points) {
  loop.validate();
  if (!(kMin > 0) || !(kMax > kMin)) {
    // Scale: the gain at which |k N| matches |D| at the size of the pole pattern.
    const Eigen::VectorXcd p = loop.poles();
    double r = 1;
    for (Eigen::Index i = 0; i < p.size(); ++i) r = std::max(r, std::abs(p(i)));
    const double k0 = std::abs(polyEval(loop.den, std::complex<double>(r, 0))) /
                      std::max(1e-300, std::abs(polyEval(loop.num, std::complex<double>(r, 0))));
    kMin = k0 * 1e-3;
    kMax = k0 * 1e3;
  }
  std::vector<double> gains;
  for (int i = 0; i < points; ++i) {
    gains.push_back(kMin * std::pow(kMax / kMin, static_cast<double>(i) / (points - 1)));
  }
  RootLocus locus = rootLocus(loop, gains);
  // Scale of the picture for the refinement test.
  double scale = 1e-12;
  for (const auto& b : locus.branches) scale = std::max(scale, std::abs(b.front()));
  scale = std::max(scale, 1.0);
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<double> extra;
    for (size_t j = 0; j + 1 < locus.gains.size(); ++j) {
      for (const auto& b : locus.branches) {
        // Only inside the picture: roots on their way to infinity always move fast.
        const bool inView = std::abs(b[j]) < 5 * scale && std::abs(b[j + 1]) < 5 * scale;
        if (inView && std::abs(b[j + 1] - b[j]) > 0.01 * scale) {
          extra.push_back(0.5 * (locus.gains[j] + locus.gains[j + 1]));
          break;
        }
      }
    }
    if (extra.empty()) break;
    gains = locus.gains;
    gains.insert(gains.end(), extra.begin(), extra.end());
    locus = rootLocus(loop, gains);
  }
  return locus;
}

}  // namespace lti
}  // namespace lazo
