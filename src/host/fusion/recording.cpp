#include "clino/host/fusion/recording.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clino::host {

namespace {

using Filter = DynamicInclinometer<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kN = kFusionStates;
// A dense 7 x 7 matrix, copyable, indexed with ints.
struct Mat {
    double v[kN][kN];
    double* operator[](int i) noexcept { return v[i]; }
    const double* operator[](int i) const noexcept { return v[i]; }
};

// An error-state vector.
struct Vec7 {
    double v[kN] = {};
    double& operator[](int i) noexcept { return v[i]; }
    double operator[](int i) const noexcept { return v[i]; }
};

FusionEstimate no_estimate(std::uint16_t flags) {
    FusionEstimate e;
    e.q = {kNaN, kNaN, kNaN, kNaN};
    e.up = {kNaN, kNaN, kNaN};
    e.bias_rads = {kNaN, kNaN, kNaN};
    e.acc_g = {kNaN, kNaN, kNaN};
    e.tilt_sigma_rad = kNaN;
    e.flags = static_cast<std::uint16_t>(flags | kFusionNoEstimate);
    return e;
}

FusionEstimate estimate_of(const Filter& f, std::uint16_t flags) {
    if (!f.initialised()) return no_estimate(flags);
    const auto& s = f.state();
    FusionEstimate e;
    e.q = f.quaternion();
    e.up = up_in_sensor(e.q);
    e.bias_rads = s.bias_rads;
    e.acc_g = s.acc_g;
    e.tilt_sigma_rad = f.tilt_sigma_rad();
    e.rate_rads = s.rate_rads;
    e.flags = flags;
    return e;
}

// The time step of sample k as the filter takes it (given, from the stamps, else nominal); 0
// when unknown.
double sample_step_s(const std::vector<FusionSample<double>>& samples, std::size_t k, const FusionParams& p) {
    const FusionSample<double>& s = samples[k];
    if (s.dt_s > 0 && std::isfinite(s.dt_s)) return s.dt_s;
    if (k > 0) {
        const double dt = s.time_s - samples[k - 1].time_s;
        if (dt > 0 && std::isfinite(dt)) return dt;
    }
    return p.sample_rate_hz > 0 ? 1.0 / p.sample_rate_hz : 0.0;
}

// The online output extrapolates the attitude over the gyro's latency with the latest rate;
// offline the rows after it read the rate of that interval. Row k's reading describes
// t_k - D dt, the integrated attitude t_k - (D - 1/2) dt, so the lead needs the mean rate over
// [t_k - (D - 1/2) dt, t_k], which reading k + D / 2 + 1/4 describes (between two rows:
// linear). False (nothing changed) when a row it needs is missing, skipped or starts anew.
bool extrapolate_with_later_rates(const std::vector<FusionEstimate>& online, std::size_t k, double delay_periods,
                                  double lead_s, Quaternion<double>& q) {
    const double m = 0.5 * delay_periods + 0.25;
    const auto j = k + static_cast<std::size_t>(std::floor(m));
    const double frac = m - std::floor(m);
    const std::size_t last = frac > 0 ? j + 1 : j;
    if (last >= online.size()) return false;
    constexpr std::uint16_t kBreak = kFusionInvalid | kFusionNoEstimate | kFusionReinitialised | kFusionGap;
    for (std::size_t i = k + 1; i <= last; ++i)
        if ((online[i].flags & kBreak) != 0) return false;
    const Vec3<double> w = (1.0 - frac) * online[j].rate_rads + (frac > 0 ? frac * online[last].rate_rads : Vec3<double>{});
    q = q * quaternion_from_rotation_vector(-lead_s * online[k].rate_rads) * quaternion_from_rotation_vector(lead_s * w);
    return true;
}

Filter make_filter(const FusionSetup& setup) {
    Filter f;
    check_fusion_params(setup.params);
    f.configure(setup.params);
    f.set_calibration(setup.calibration);
    f.set_temperature_model(setup.temperature);
    return f;
}

Mat unpack(const double* p) {
    Mat m;
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) m[i][j] = p[fusion_index(i, j)];
    return m;
}

// Cholesky factor (lower) of a symmetric positive-definite matrix; false when not positive.
bool cholesky(const Mat& a, Mat& l) {
    for (int i = 0; i < kN; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = a[i][j];
            for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
            if (i == j) {
                if (!(s > 0)) return false;
                l[i][i] = std::sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
        for (int j = i + 1; j < kN; ++j) l[i][j] = 0;
    }
    return true;
}

// X = A^-1 B with A = L L^T.
Mat solve(const Mat& l, const Mat& b) {
    Mat x;
    for (int c = 0; c < kN; ++c) {
        double y[kN];
        for (int i = 0; i < kN; ++i) {
            double s = b[i][c];
            for (int k = 0; k < i; ++k) s -= l[i][k] * y[k];
            y[i] = s / l[i][i];
        }
        for (int i = kN - 1; i >= 0; --i) {
            double s = y[i];
            for (int k = i + 1; k < kN; ++k) s -= l[k][i] * x[k][c];
            x[i][c] = s / l[i][i];
        }
    }
    return x;
}

// F P for the transition of a step (the rows of e and v change). A velocity cut loose in the
// step is drawn anew: its rows of F are zero, so nothing it learns later flows back into the
// tilt or the bias through it.
Mat transition_times(const FusionStep<double>& st, const Mat& p) {
    Mat r = p;
    for (int j = 0; j < kN; ++j)
        for (int i = 0; i < 2; ++i) {
            r[5 + i][j] = st.velocity_decoupled ? 0.0
                                                : p[5 + i][j] + st.Sh * p[i][j] + st.K[i][0] * p[2][j] +
                                                      st.K[i][1] * p[3][j] + st.K[i][2] * p[4][j];
            r[i][j] = p[i][j] + st.SG[i][0] * p[2][j] + st.SG[i][1] * p[3][j] + st.SG[i][2] * p[4][j];
        }
    return r;
}

// A smoother record: the filter's state after a filter step, and the step into it.
struct Record {
    FusionStep<double> step;
    Quaternion<double> q;  // posterior
    Vec3<double> bias;
    double vel[2];
    double P[kFusionPacked];
    double unconfirmed_var = 0;  // a re-initialisation no rest has confirmed: err_deg keeps it (as online)
};

// The Earth-frame rotation of a tilt correction e: dtheta = (e_y, -e_x, 0).
Quaternion<double> tilt_rotation(double ex, double ey) {
    return quaternion_from_rotation_vector(Vec3<double>{ey, -ex, 0.0});
}

}  // namespace

std::vector<FusionEstimate> filter_recording(const std::vector<FusionSample<double>>& samples, const FusionSetup& setup) {
    Filter f = make_filter(setup);
    std::vector<FusionEstimate> out;
    out.reserve(samples.size());
    for (const FusionSample<double>& s : samples) {
        const std::uint16_t flags = f.update(s);
        out.push_back(estimate_of(f, flags));
    }
    return out;
}

std::vector<FusionEstimate> smooth_recording(const std::vector<FusionSample<double>>& samples, const FusionSetup& setup) {
    // Forward: the online estimate of every row, and a record at every filter step.
    Filter f = make_filter(setup);
    std::vector<FusionEstimate> out;
    out.reserve(samples.size());
    std::vector<Record> rec;
    std::vector<long> record_of(samples.size(), -1);  // row -> the last record at or before it
    for (std::size_t k = 0; k < samples.size(); ++k) {
        Record r;
        const std::uint16_t flags = f.update(samples[k], &r.step);
        out.push_back(estimate_of(f, flags));
        if (r.step.recorded) {
            const auto& s = f.state();
            r.q = s.q;
            r.bias = s.bias_rads;
            r.vel[0] = s.vel_mps[0];
            r.vel[1] = s.vel_mps[1];
            std::copy(std::begin(s.P), std::end(s.P), std::begin(r.P));
            r.unconfirmed_var = s.tilt_unconfirmed ? s.unconfirmed_var_rad2 : 0.0;
            rec.push_back(r);
        }
        record_of[k] = static_cast<long>(rec.size()) - 1;
    }
    if (rec.empty()) return out;

    // Backward (Rauch-Tung-Striebel over the error state): with d(j) the smoothed correction of
    // record j relative to its posterior,
    //   C = P(j) F^T P_prior(j+1)^-1,  d(j) = C [x_s(j+1) (-) x_prior(j+1)],
    //   P_s(j) = P(j) + C (P_s(j+1) - P_prior(j+1)) C^T.
    const std::size_t n = rec.size();
    std::vector<Vec7> d(n);
    std::vector<double> sigma(n);
    std::vector<Quaternion<double>> qs(n);
    qs[n - 1] = rec[n - 1].q;
    Mat Ps = unpack(rec[n - 1].P);
    sigma[n - 1] = std::sqrt(Ps[0][0] + Ps[1][1]);
    for (std::size_t j = n - 1; j-- > 0;) {
        const Record& cur = rec[j];
        const Record& next = rec[j + 1];
        const Mat P = unpack(cur.P);
        const Mat Pp = unpack(next.step.P_prior);
        Mat L;
        if (!next.step.chained || !cholesky(Pp, L)) {
            d[j] = Vec7{};
            qs[j] = cur.q;
            Ps = P;
            sigma[j] = std::sqrt(P[0][0] + P[1][1]);
            continue;
        }
        const Mat Ct = solve(L, transition_times(next.step, P));  // C^T = P_prior^-1 F P
        // The smoothed next state relative to its prediction.
        const Mat3<double> Rp = rotation_matrix(next.step.q_prior);
        const Vec3<double> us = up_in_sensor(qs[j + 1]);
        const Vec3<double> bs = next.bias + Vec3<double>{d[j + 1][2], d[j + 1][3], d[j + 1][4]};
        const double dn[kN] = {Rp.m[0][0] * us.x + Rp.m[0][1] * us.y + Rp.m[0][2] * us.z,
                               Rp.m[1][0] * us.x + Rp.m[1][1] * us.y + Rp.m[1][2] * us.z,
                               bs.x - next.step.bias_prior.x,
                               bs.y - next.step.bias_prior.y,
                               bs.z - next.step.bias_prior.z,
                               next.vel[0] + d[j + 1][5] - next.step.vel_prior[0],
                               next.vel[1] + d[j + 1][6] - next.step.vel_prior[1]};
        for (int i = 0; i < kN; ++i) {
            double v = 0;
            for (int m = 0; m < kN; ++m) v += Ct[m][i] * dn[m];
            d[j][i] = v;
        }
        qs[j] = normalized(tilt_rotation(d[j][0], d[j][1]) * cur.q);
        // P_s = P + C (P_s(j+1) - P_prior) C^T
        Mat D;
        for (int a = 0; a < kN; ++a)
            for (int b = 0; b < kN; ++b) D[a][b] = Ps[a][b] - Pp[a][b];
        Mat CD;
        for (int a = 0; a < kN; ++a)
            for (int b = 0; b < kN; ++b) {
                double v = 0;
                for (int m = 0; m < kN; ++m) v += Ct[m][a] * D[m][b];
                CD[a][b] = v;
            }
        for (int a = 0; a < kN; ++a)
            for (int b = 0; b < kN; ++b) {
                double v = P[a][b];
                for (int m = 0; m < kN; ++m) v += CD[a][m] * Ct[m][b];
                Ps[a][b] = v;
            }
        const double tr = Ps[0][0] + Ps[1][1];
        sigma[j] = tr > 0 ? std::sqrt(tr) : 0.0;
    }

    // Smoothing within a stretch that no rest has confirmed cannot tell the tilt either.
    for (std::size_t j = 0; j < n; ++j)
        if (rec[j].unconfirmed_var > 0) sigma[j] = std::sqrt(sigma[j] * sigma[j] + rec[j].unconfirmed_var);

    // Every row takes the correction of the record it was propagated from (the error state
    // changes little within a filter period), and the lead over the latency from the rates after it;
    // the accelerometer's own errors, which no smoothing removes, are added at the smoothed
    // attitude (as tilt_sigma_rad()).
    const std::vector<FusionEstimate> online = out;
    for (std::size_t k = 0; k < out.size(); ++k) {
        if (record_of[k] < 0 || (out[k].flags & kFusionNoEstimate) != 0) continue;
        const auto j = static_cast<std::size_t>(record_of[k]);
        const double step = (out[k].flags & kFusionInvalid) == 0 ? sample_step_s(samples, k, setup.params) : 0.0;
        if (step > 0) {
            const double lead_s = (setup.params.gyro_delay_periods - 0.5) * step;
            extrapolate_with_later_rates(online, k, setup.params.gyro_delay_periods, lead_s, out[k].q);
        }
        out[k].q = normalized(tilt_rotation(d[j][0], d[j][1]) * out[k].q);
        out[k].up = up_in_sensor(out[k].q);
        out[k].bias_rads = rec[j].bias + Vec3<double>{d[j][2], d[j][3], d[j][4]};
        out[k].tilt_sigma_rad = std::sqrt(sigma[j] * sigma[j] + f.accelerometer_tilt_variance_rad2(out[k].up));
    }
    return out;
}

}  // namespace clino::host
