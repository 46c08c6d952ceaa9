#pragma once
// Pieces of the residual analysis shared by explain.cpp and the tests.
#include <complex>
#include <vector>

namespace jw::analysis::detail {

using cd = std::complex<double>;

// Real FFT scaled by 1/N: X_k = (1/N) sum_j x_j e^{-2 pi i jk/N}, k = 0..N/2.
std::vector<cd> rfft(const std::vector<double>& x);
// Its inverse: the n samples whose rfft is X (X[0..n/2]).
std::vector<double> irfft(std::vector<cd> X, int n);

// A periodic signal of the crank angle from samples over (about) one
// revolution: th increasing (unwrapped), v its values; evaluated at any angle.
double periodicSample(const std::vector<double>& th, const std::vector<double>& v, double phi);

// Crank-harmonic band index of harmonic k (the mean alone: offsets vary between
// trials for their own reasons; then 8 harmonics per band below 64,
// quarter octaves above): the noise and model-form variances are pooled per band.
int harmonicBand(int k);

}  // namespace jw::analysis::detail
