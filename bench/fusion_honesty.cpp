// The honesty of err_deg in simulation, the full table: every simulator profile with the ideal
// part and the typical and drawn ISM330DHCX and ASM330LHH, the filter run with the same part
// (`clino fuse --sensor PART`), RMS(real tilt error) / RMS(err_deg) per case (target [0.67, 1.5]).
//
//   clino_fusion_honesty [--seeds N] [--draws N] [--duration S] [--profile NAME]... [--offline]
//
// A typical part is run with seeds 1..N (default 3) and a drawn part with seeds 1..N (default 8;
// each seed a new part), each pooled over its seeds: one drawn part's offset is one draw, so its
// own ratio scatters as the draw does (docs/fusion.md); the pooled one says whether err_deg
// matches the spread. --offline adds the smoother's ratios.
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "parallel_for.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/fusion/sim_honesty.hpp"

namespace {

using clino::host::SimHonesty;
using clino::host::SimHonestyCase;

struct Part {
    std::string label;
    std::string sensor;
    bool draw;
    std::vector<std::string> set;
};

const std::vector<std::string> kProfiles = {"static",         "random_rests",        "rotations",
                                            "vibration_sine", "vibration_broadband", "vehicle"};

using clino::bench::parallel_for;

std::string cell(const SimHonesty& h) {
    if (h.rows == 0) return "–";
    const double r = h.ratio();
    const bool in = r >= 0.67 && r <= 1.5;
    return fmt::format("{:.3f} / {:.3f} = {}{:.2f}{}", h.real_rms_deg(), h.predicted_rms_deg(), in ? "" : "**", r,
                       in ? "" : "**");
}

int run(int argc, char** argv) {
    int seeds = 3, draws = 8;
    double duration_s = 0;
    bool offline = false;
    std::vector<std::string> profiles;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw clino::host::UsageError(a + " needs a value");
            return argv[++i];
        };
        if (a == "--seeds") seeds = std::stoi(value());
        else if (a == "--draws") draws = std::stoi(value());
        else if (a == "--duration") duration_s = std::stod(value());
        else if (a == "--profile") profiles.push_back(value());
        else if (a == "--offline") offline = true;
        else if (a == "-h" || a == "--help") {
            std::puts("usage: clino_fusion_honesty [--seeds N] [--draws N] [--duration S] [--profile NAME]... [--offline]");
            return 0;
        } else {
            throw clino::host::UsageError("unknown option " + a);
        }
    }
    if (seeds < 1 || draws < 1) throw clino::host::UsageError("--seeds and --draws take a positive count");
    if (profiles.empty()) profiles = kProfiles;
    const std::vector<Part> parts = {
        {"ideal", "ideal", false, {}},
        {"ISM330DHCX typical", "ism330dhcx", false, {}},
        {"ISM330DHCX drawn", "ism330dhcx", true, {}},
        {"ASM330LHH typical", "asm330lhh", false, {}},
        {"ASM330LHH drawn", "asm330lhh", true, {}},
        // The simulator leaves out what a part does not give; so does this filter.
        {"ASM330LHH, no offset", "asm330lhh", false, {"acc_offset_sigma_g=0"}},
    };
    struct Job {
        std::size_t profile, part;
        SimHonestyCase c;
    };
    std::vector<Job> jobs;
    for (std::size_t i = 0; i < profiles.size(); ++i)
        for (std::size_t j = 0; j < parts.size(); ++j) {
            const int n = parts[j].draw ? draws : seeds;
            for (int s = 1; s <= n; ++s) {
                SimHonestyCase c;
                c.profile = profiles[i];
                c.sensor = parts[j].sensor;
                c.draw = parts[j].draw;
                c.seed = static_cast<std::uint64_t>(s);
                c.duration_s = duration_s;
                c.set = parts[j].set;
                jobs.push_back({i, j, c});
            }
        }
    std::vector<clino::host::SimHonestyResult> results(jobs.size());
    parallel_for(jobs.size(), [&](std::size_t k) { results[k] = clino::host::run_sim_honesty(jobs[k].c, offline); });
    std::vector<std::vector<SimHonesty>> on(profiles.size(), std::vector<SimHonesty>(parts.size()));
    auto off = on;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        on[jobs[k].profile][jobs[k].part] += results[k].online;
        off[jobs[k].profile][jobs[k].part] += results[k].offline;
    }
    auto table = [&](const char* title, const std::vector<std::vector<SimHonesty>>& t) {
        std::printf("%s: real / err_deg RMS (deg) = ratio (** outside [0.67, 1.5])\n\n| profile |", title);
        for (const Part& p : parts) std::printf(" %s |", p.label.c_str());
        std::printf("\n|---|");
        for (std::size_t j = 0; j < parts.size(); ++j) std::printf("---:|");
        std::printf("\n");
        for (std::size_t i = 0; i < profiles.size(); ++i) {
            std::printf("| %s |", profiles[i].c_str());
            for (std::size_t j = 0; j < parts.size(); ++j) std::printf(" %s |", cell(t[i][j]).c_str());
            std::printf("\n");
        }
        std::printf("\n");
    };
    table("online", on);
    if (offline) table("offline", off);
    // One drawn part is one draw of the spread: the range of its own ratio over the draws.
    std::printf("online, drawn parts one by one: lowest and highest ratio of a single draw\n\n| profile |");
    for (const Part& p : parts)
        if (p.draw) std::printf(" %s |", p.label.c_str());
    std::printf("\n|---|");
    for (const Part& p : parts)
        if (p.draw) std::printf("---:|");
    std::printf("\n");
    for (std::size_t i = 0; i < profiles.size(); ++i) {
        std::printf("| %s |", profiles[i].c_str());
        for (std::size_t j = 0; j < parts.size(); ++j) {
            if (!parts[j].draw) continue;
            double lo = 1e300, hi = 0;
            for (std::size_t k = 0; k < jobs.size(); ++k)
                if (jobs[k].profile == i && jobs[k].part == j) {
                    lo = std::fmin(lo, results[k].online.ratio());
                    hi = std::fmax(hi, results[k].online.ratio());
                }
            std::printf(" %.2f–%.2f |", lo, hi);
        }
        std::printf("\n");
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "clino_fusion_honesty: %s\n", e.what());
        return 2;
    }
}
