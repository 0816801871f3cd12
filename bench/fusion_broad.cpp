// The accuracy benchmark of the dynamic inclinometer on the BROAD trials (Laidig et al. 2021,
// CC BY 4.0): clino online and offline beside the baselines (bench/baselines), one fixed
// parameter set for every trial, scored with the metric of score_inclination.py.
//
//   clino_fusion_broad [--data DIR] [--trial SUBSTR]... [--params FILE] [--set NAME=VALUE]...
//                      [--sweep NAME=V1,V2,...] [--methods LIST] [--write-estimates DIR] [--tsv]
//                      [--honesty]
//
// --honesty: instead of the accuracy table, how well err_deg (the filter's predicted RMS tilt
// error) tracks the real error, online and offline, over the scored rows of every trial.
//
// Without --data: $CLINO_BROAD_DIR, else ../shared/data/broad next to the source tree. When the
// folder is absent the program says so and exits 0 (nothing to measure).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "parallel_for.hpp"
#include "baselines/baselines.hpp"
#include "clino/fusion/dynamic_inclinometer.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/fusion/broad.hpp"
#include "clino/host/fusion/fusion_params.hpp"
#include "clino/host/fusion/recording.hpp"

namespace {

using clino::Vec3;
using V3 = Vec3<double>;
using clino::host::BroadTrial;
using clino::host::FusionParams;

struct Method {
    std::string name;
    std::function<std::vector<V3>(const BroadTrial&)> run;
};

std::vector<clino::FusionSample<double>> samples_of(const BroadTrial& t) {
    std::vector<clino::FusionSample<double>> s(t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i)
        s[i] = {t.rows[i].time_s, t.rows[i].acc_g, t.rows[i].gyr_rads, t.rows[i].temp_degc};
    return s;
}

template <typename F>
std::vector<V3> run_baseline(const BroadTrial& t, F filter) {
    std::vector<V3> up(t.rows.size());
    double last = std::nan("");
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const auto& r = t.rows[i];
        const double dt = std::isnan(last) ? 0.0 : r.time_s - last;
        last = r.time_s;
        filter.update(r.acc_g, r.gyr_rads, dt);
        if constexpr (std::is_same_v<F, clino::baselines::AccOnly>) up[i] = filter.up;
        else up[i] = filter.up();
    }
    return up;
}

std::vector<V3> ups(const std::vector<clino::host::FusionEstimate>& e) {
    std::vector<V3> u(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) u[i] = e[i].up;
    return u;
}

std::vector<Method> all_methods(const FusionParams& p) {
    std::vector<Method> m;
    m.push_back({"clino", [p](const BroadTrial& t) { return ups(clino::host::filter_recording(samples_of(t), p)); }});
    m.push_back({"clino_offline",
                 [p](const BroadTrial& t) { return ups(clino::host::smooth_recording(samples_of(t), p)); }});
    m.push_back({"madgwick", [](const BroadTrial& t) { return run_baseline(t, clino::baselines::Madgwick{}); }});
    m.push_back({"mahony", [](const BroadTrial& t) { return run_baseline(t, clino::baselines::Mahony{}); }});
    m.push_back({"complementary",
                 [](const BroadTrial& t) { return run_baseline(t, clino::baselines::Complementary{}); }});
    m.push_back({"acc_only", [](const BroadTrial& t) { return run_baseline(t, clino::baselines::AccOnly{}); }});
    m.push_back({"gyro_only", [](const BroadTrial& t) { return run_baseline(t, clino::baselines::GyroOnly{}); }});
    return m;
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t k = s.find(sep, start);
        out.push_back(s.substr(start, k == std::string::npos ? std::string::npos : k - start));
        if (k == std::string::npos) return out;
        start = k + 1;
    }
}

using clino::bench::parallel_for;

// Over the scored rows: the real RMS error, the RMS of the prediction, their ratio and the
// correlation of the two over time.
struct Honesty {
    double actual_deg = 0, predicted_deg = 0, ratio = 0, correlation = 0;
};

Honesty honesty_of(const BroadTrial& t, const std::vector<clino::host::FusionEstimate>& e) {
    double sa = 0, sp = 0, sap = 0, sa2 = 0, sp2 = 0, n = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        if (!t.moving[i] || std::isnan(t.true_up[i].x)) continue;
        const double a = clino::host::inclination_error_deg(t.true_up[i], e[i].up);
        const double p = e[i].tilt_sigma_rad * 180.0 / M_PI;
        if (!std::isfinite(a) || !std::isfinite(p)) continue;
        sa += a;
        sp += p;
        sap += a * p;
        sa2 += a * a;
        sp2 += p * p;
        n += 1;
    }
    Honesty h;
    if (n < 2) return h;
    h.actual_deg = std::sqrt(sa2 / n);
    h.predicted_deg = std::sqrt(sp2 / n);
    h.ratio = h.actual_deg / h.predicted_deg;
    const double va = sa2 / n - (sa / n) * (sa / n), vp = sp2 / n - (sp / n) * (sp / n);
    h.correlation = (va > 0 && vp > 0) ? (sap / n - (sa / n) * (sp / n)) / std::sqrt(va * vp) : 0.0;
    return h;
}

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? std::nan("") : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

int print_honesty(const std::vector<BroadTrial>& trials, const FusionParams& p) {
    std::vector<Honesty> on(trials.size()), off(trials.size());
    parallel_for(trials.size(), [&](std::size_t i) {
        on[i] = honesty_of(trials[i], clino::host::filter_recording(samples_of(trials[i]), p));
        off[i] = honesty_of(trials[i], clino::host::smooth_recording(samples_of(trials[i]), p));
    });
    std::puts("| trial | online real / predicted RMS (°) | ratio | corr. | offline real / predicted RMS (°) | ratio | corr. |");
    std::puts("|---|---:|---:|---:|---:|---:|---:|");
    std::vector<double> ron, roff, con, coff;
    for (std::size_t i = 0; i < trials.size(); ++i) {
        std::printf("| %s | %.3f / %.3f | %.2f | %.2f | %.3f / %.3f | %.2f | %.2f |\n", trials[i].name.c_str(),
                    on[i].actual_deg, on[i].predicted_deg, on[i].ratio, on[i].correlation, off[i].actual_deg,
                    off[i].predicted_deg, off[i].ratio, off[i].correlation);
        ron.push_back(on[i].ratio);
        roff.push_back(off[i].ratio);
        con.push_back(on[i].correlation);
        coff.push_back(off[i].correlation);
    }
    std::printf("| **median** | | **%.2f** | %.2f | | **%.2f** | %.2f |\n", median_of(ron), median_of(con),
                median_of(roff), median_of(coff));
    return 0;
}

void write_estimates(const std::string& dir, const BroadTrial& t, const std::string& method, const std::vector<V3>& up) {
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/" + t.name + "." + method + ".csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) throw clino::host::InputError(path + ": cannot write");
    std::fputs("up_x,up_y,up_z\n", f);
    for (const V3& u : up) std::fprintf(f, "%.9g,%.9g,%.9g\n", u.x, u.y, u.z);
    std::fclose(f);
}

int run(int argc, char** argv) {
    std::string data = clino::host::broad_dir(CLINO_DEFAULT_BROAD_DIR);
    std::vector<std::string> trial_filters;
    std::vector<std::string> method_names;
    std::string sweep;
    std::string estimates_dir;
    bool tsv = false;
    bool honesty = false;
    FusionParams params;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw clino::host::UsageError(a + " needs a value");
            return argv[++i];
        };
        if (a == "--data") data = value();
        else if (a == "--trial") trial_filters.push_back(value());
        else if (a == "--params") params = clino::host::load_fusion_params(value(), params);
        else if (a == "--set") clino::host::set_fusion_param(params, value());
        else if (a == "--sweep") sweep = value();
        else if (a == "--methods") method_names = split(value(), ',');
        else if (a == "--write-estimates") estimates_dir = value();
        else if (a == "--tsv") tsv = true;
        else if (a == "--honesty") honesty = true;
        else if (a == "-h" || a == "--help") {
            std::puts("usage: clino_fusion_broad [--data DIR] [--trial SUBSTR]... [--params FILE] [--set NAME=VALUE]...\n"
                      "                          [--sweep NAME=V1,V2,...] [--methods clino,clino_offline,madgwick,mahony,\n"
                      "                          complementary,acc_only,gyro_only] [--write-estimates DIR] [--tsv]\n"
                      "                          [--honesty]");
            return 0;
        } else {
            throw clino::host::UsageError("unknown option " + a);
        }
    }
    clino::host::check_fusion_params(params);
    std::vector<std::string> paths = clino::host::broad_trial_paths(data);
    if (!trial_filters.empty()) {
        std::vector<std::string> kept;
        for (const auto& p : paths)
            for (const auto& f : trial_filters)
                if (std::filesystem::path(p).filename().string().find(f) != std::string::npos) {
                    kept.push_back(p);
                    break;
                }
        paths = kept;
    }
    if (paths.empty()) {
        std::printf("BROAD trials not found in %s (set CLINO_BROAD_DIR or --data): nothing to benchmark\n", data.c_str());
        return 0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<BroadTrial> trials(paths.size());
    parallel_for(paths.size(), [&](std::size_t i) { trials[i] = clino::host::load_broad_trial(paths[i]); });
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "loaded %zu trials from %s in %.1f s\n", trials.size(), data.c_str(), load_s);

    if (honesty) return print_honesty(trials, params);

    // A sweep runs clino (online and offline) once per value of one parameter.
    if (!sweep.empty()) {
        const std::size_t eq = sweep.find('=');
        if (eq == std::string::npos) throw clino::host::UsageError("--sweep NAME=V1,V2,...");
        const std::string name = sweep.substr(0, eq);
        if (method_names.empty()) method_names = {"clino"};
        for (const std::string& v : split(sweep.substr(eq + 1), ',')) {
            FusionParams p = params;
            clino::host::set_fusion_param(p, name + "=" + v);
            clino::host::check_fusion_params(p);
            for (const Method& m : all_methods(p)) {
                if (std::find(method_names.begin(), method_names.end(), m.name) == method_names.end()) continue;
                std::vector<double> r(trials.size());
                parallel_for(trials.size(), [&](std::size_t i) { r[i] = clino::host::inclination_rmse_deg(trials[i], m.run(trials[i])); });
                double sum = 0;
                std::string per;
                for (double x : r) {
                    sum += x;
                    per += fmt::format(" {:.2f}", x);
                }
                std::printf("%s=%s %-14s mean %.4f |%s\n", name.c_str(), v.c_str(), m.name.c_str(),
                            sum / static_cast<double>(r.size()), per.c_str());
                std::fflush(stdout);
            }
        }
        return 0;
    }

    std::vector<Method> methods;
    for (Method& m : all_methods(params))
        if (method_names.empty() || std::find(method_names.begin(), method_names.end(), m.name) != method_names.end())
            methods.push_back(std::move(m));
    std::vector<std::vector<double>> rmse(trials.size(), std::vector<double>(methods.size()));
    std::vector<double> seconds(methods.size(), 0.0);
    std::mutex m;
    parallel_for(trials.size() * methods.size(), [&](std::size_t k) {
        const std::size_t i = k / methods.size(), j = k % methods.size();
        const auto s0 = std::chrono::steady_clock::now();
        const std::vector<V3> up = methods[j].run(trials[i]);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
        rmse[i][j] = clino::host::inclination_rmse_deg(trials[i], up);
        if (!estimates_dir.empty()) write_estimates(estimates_dir, trials[i], methods[j].name, up);
        std::lock_guard<std::mutex> lock(m);
        seconds[j] += s;
    });

    const char* sep = tsv ? "\t" : " | ";
    std::string head = tsv ? "trial" : "| trial";
    std::string rule = "|---";
    for (const Method& me : methods) {
        head += sep + me.name;
        rule += "|---:";
    }
    std::puts((head + (tsv ? "" : " |")).c_str());
    if (!tsv) std::puts((rule + "|").c_str());
    std::vector<double> mean(methods.size(), 0.0);
    for (std::size_t i = 0; i < trials.size(); ++i) {
        std::string line = (tsv ? "" : "| ") + trials[i].name;
        for (std::size_t j = 0; j < methods.size(); ++j) {
            line += sep + fmt::format("{:.3f}", rmse[i][j]);
            mean[j] += rmse[i][j] / static_cast<double>(trials.size());
        }
        std::puts((line + (tsv ? "" : " |")).c_str());
    }
    std::string line = tsv ? "mean" : "| **mean**";
    for (double x : mean) line += sep + (tsv ? fmt::format("{:.3f}", x) : fmt::format("**{:.3f}**", x));
    std::puts((line + (tsv ? "" : " |")).c_str());
    std::size_t rows = 0;
    for (const auto& t : trials) rows += t.rows.size();
    std::fprintf(stderr, "%zu trials, %zu rows; time per method (both threads summed):", trials.size(), rows);
    for (std::size_t j = 0; j < methods.size(); ++j) std::fprintf(stderr, " %s %.2f s", methods[j].name.c_str(), seconds[j]);
    std::fprintf(stderr, "\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "clino_fusion_broad: %s\n", e.what());
        return 2;
    }
}
