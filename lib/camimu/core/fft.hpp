// Radix-2 FFT and the cross-correlations built on it (time alignment over a whole recording,
// autocorrelation times of long residual series).
#pragma once
#include <cstddef>
#include <vector>

namespace camimu {

// A complex sequence as separate real and imaginary parts.
struct Spectrum {
  std::vector<double> re, im;
};

// In-place radix-2 FFT (size a power of two); the inverse lacks the 1/n factor.
void fft(Spectrum& a, bool inverse);

// The spectrum of v zero-padded to n (a power of two, n >= v.size()).
Spectrum fft_of(const std::vector<double>& v, size_t n);

// out[L + nc - 1] = sum_i c[i] g[i + L] for L = -(nc - 1) .. ng - 1, from the spectra of c and g
// (size >= nc + ng, so the circular correlation does not wrap).
std::vector<double> cross_correlation(const Spectrum& fc, const Spectrum& fg, size_t nc, size_t ng);

// The smallest power of two >= n (1 for n = 0).
size_t next_power_of_two(size_t n);

}  // namespace camimu
