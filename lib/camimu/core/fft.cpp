#include "camimu/core/fft.hpp"
#include "camimu/core/units.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace camimu {

void fft(Spectrum& a, bool inverse) {
  const size_t n = a.re.size();
  double* xr = a.re.data();
  double* xi = a.im.data();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(xr[i], xr[j]);
      std::swap(xi[i], xi[j]);
    }
  }
  std::vector<double> wr(n / 2), wi(n / 2);
  for (size_t k = 0; k < n / 2; ++k) {
    const double angle = (inverse ? 2.0 : -2.0) * kPi * static_cast<double>(k) / static_cast<double>(n);
    wr[k] = std::cos(angle);
    wi[k] = std::sin(angle);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const size_t half = len / 2, stride = n / len;
    for (size_t i = 0; i < n; i += len)
      for (size_t k = 0; k < half; ++k) {
        const double cr = wr[k * stride], ci = wi[k * stride];
        const size_t p = i + k, q = p + half;
        const double tr = xr[q] * cr - xi[q] * ci, ti = xr[q] * ci + xi[q] * cr;
        xr[q] = xr[p] - tr;
        xi[q] = xi[p] - ti;
        xr[p] += tr;
        xi[p] += ti;
      }
  }
}

Spectrum fft_of(const std::vector<double>& v, size_t n) {
  Spectrum a{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  std::copy(v.begin(), v.end(), a.re.begin());
  fft(a, false);
  return a;
}

std::vector<double> cross_correlation(const Spectrum& fc, const Spectrum& fg, size_t nc, size_t ng) {
  const size_t n = fc.re.size();
  Spectrum p{std::vector<double>(n), std::vector<double>(n)};
  for (size_t i = 0; i < n; ++i) {  // conj(fc) * fg
    p.re[i] = fc.re[i] * fg.re[i] + fc.im[i] * fg.im[i];
    p.im[i] = fc.re[i] * fg.im[i] - fc.im[i] * fg.re[i];
  }
  fft(p, true);
  std::vector<double> out(nc + ng - 1);
  for (size_t q = 0; q < out.size(); ++q) {
    const size_t lag_mod_n = (q + n - (nc - 1)) % n;
    out[q] = p.re[lag_mod_n] / static_cast<double>(n);
  }
  return out;
}

size_t next_power_of_two(size_t n) {
  size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

}  // namespace camimu
