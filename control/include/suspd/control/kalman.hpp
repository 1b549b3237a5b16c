// Steady-state discrete Kalman filter helpers (fixed-size Eigen, construction time only).
#pragma once
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace suspd::control {

template <int N>
using KfMat = Eigen::Matrix<double, N, N>;
template <int N>
using KfVec = Eigen::Matrix<double, N, 1>;
template <int N>
using KfRow = Eigen::Matrix<double, 1, N>;

// Steady-state gain K of x_k = F x_{k-1} + (input) + w, w ~ (0, Q); z_k = H x_k + n, n ~ (0, R):
// iterates the Riccati recursion (predict, gain, Joseph-form update) until K stops changing.
// Throws std::runtime_error when it does not converge. \note Not real-time safe.
template <int N>
KfVec<N> steady_state_kalman_gain(const KfMat<N>& F, const KfMat<N>& Q, const KfRow<N>& H,
                                  double R, long max_iterations = 5'000'000) {
    const KfMat<N> I = KfMat<N>::Identity();
    KfMat<N> P = Q;
    KfVec<N> K = KfVec<N>::Zero();
    for (long i = 0; i < max_iterations; ++i) {
        const KfMat<N> Pm = F * P * F.transpose() + Q;
        const double s = (H * Pm * H.transpose())(0, 0) + R;
        const KfVec<N> Kn = Pm * H.transpose() / s;
        const KfMat<N> IKH = I - Kn * H;
        P = IKH * Pm * IKH.transpose() + (R * Kn) * Kn.transpose();
        P = 0.5 * (P + P.transpose());
        if (!Kn.allFinite()) break;
        const double change = (Kn - K).cwiseAbs().maxCoeff();
        K = Kn;
        if (i > 10 && change <= 1e-14 * K.cwiseAbs().maxCoeff()) return K;
    }
    throw std::runtime_error("steady_state_kalman_gain: the Riccati recursion did not converge");
}

// Frequency response from the measurement z to state estimate `row` of the steady-state
// filter x^_k = M x^_{k-1} + K z_k (inputs set to zero), M = (I - K H) F:
//   X^(z) = (I - M z^-1)^-1 K Z(z), evaluated at z = e^(j w T). \note Not real-time safe.
template <int N>
std::complex<double> measurement_response(const KfMat<N>& M, const KfVec<N>& K, int row,
                                          double w, double T) {
    using C = std::complex<double>;
    using CMat = Eigen::Matrix<C, N, N>;
    using CVec = Eigen::Matrix<C, N, 1>;
    const C zinv = std::exp(C(0.0, -w * T));
    const CMat A = CMat::Identity() - M.template cast<C>() * zinv;
    const CVec x = A.partialPivLu().solve(K.template cast<C>());
    return x(row);
}

}  // namespace suspd::control
