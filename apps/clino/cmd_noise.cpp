// clino noise: noise density, Allan deviation and noise terms of a recording at rest.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "clino/host/analysis/allan_deviation.hpp"
#include "clino/host/analysis/channel_noise.hpp"
#include "clino/host/analysis/noise_input.hpp"
#include "clino/host/analysis/noise_plot.hpp"
#include "clino/host/analysis/noise_report.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/io/command_files.hpp"
#include "clino/host/io/output_file.hpp"
#include "clino/host/io/printable.hpp"
#include "column_options.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"
#include "messages.hpp"
#include "standard_streams.hpp"

namespace clino::app {

namespace {

constexpr const char* kNoiseFooter = R"(Input
  A CSV recording at rest with a header row; column names end in their unit:
    acceleration _g _mg _mps2, angular rate _dps _mdps _rads, time _s _ms _us, temperature _degc.
  Every acc_x/y/z, gyr_x/y/z and temp column present is analysed on its own (a file may hold
  one channel, e.g. time_s,gyr_x_dps). The rate is 1 / the median time step, or --rate.
  The record must be gap-free (an empty or nan field stops the command) and hold >= 32 rows.

What is reported, per channel
  noise density   one-sided, sqrt of the median Welch PSD (Hann, 50 % overlap, segments of
                  about 10 s) over --band, corrected for the median's bias
  white term      N = sigma(tau) sqrt(tau) where the Allan slope is -1/2: ARW [deg/sqrt(h)] =
                  N [deg/sqrt(s)] * 60 = ND * 60 / sqrt(2); VRW [m/s/sqrt(h)] = N [g sqrt(s)] *
                  9.80665 * 60; for white noise sigma(tau) = ND / sqrt(2 tau)
  bias instability  flat minimum of the Allan deviation / 0.664
  random walk     K from the +1/2 slope: sigma(tau) = K sqrt(tau / 3)
  Intervals: chi-square on the equivalent degrees of freedom of the overlapping Allan variance
  (NIST SP 1065 approximations, noise type from the local slope).

Allan deviation
  Overlapping, on --taus log-spaced tau from --tau-min (one sample) to --tau-max (default
  and limit: floor((N-1)/2) samples, the longest cluster with two differences).

Examples
  clino noise rest.csv
  clino noise gyro.csv --format json > noise.json
  clino noise rest.csv --plot noise.png --tau-max 3600)";

// A bar on standard error, only when it is a terminal and the input is long.
class ProgressBar {
public:
    explicit ProgressBar(bool on) : on_(on) {}
    void show(const std::string& what, double fraction) {
        if (!on_) return;
        const int percent = static_cast<int>(fraction * 100.0);
        if (percent == last_percent_ && what == last_what_) return;
        last_percent_ = percent;
        last_what_ = what;
        constexpr int kWidth = 30;
        const int filled = percent * kWidth / 100;
        std::fprintf(stderr, "\r%-24.24s [%s%s] %3d %%", what.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                     std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), percent);
        std::fflush(stderr);
    }
    void text(const std::string& what) {
        if (!on_) return;
        std::fprintf(stderr, "\r%-60.60s", what.c_str());
        std::fflush(stderr);
    }
    void clear() {
        if (on_) std::fprintf(stderr, "\r%64s\r", "");
    }

private:
    bool on_;
    int last_percent_ = -1;
    std::string last_what_;
};

constexpr std::size_t kProgressMinSamples = 1'000'000;

struct NoiseCommand {
    std::string input;
    std::string format = "table";
    std::string plot;
    double rate_hz = 0.0;
    std::size_t taus = 100;
    double tau_min_s = 0.0;
    double tau_max_s = 0.0;
    double confidence = 0.95;
    std::vector<double> band_hz;
    std::size_t segment = 0;
    unsigned threads = 0;
    host::SensorColumnsSpec columns;
};

void run(const NoiseCommand& o) {
    const host::NoiseFormat format = host::parse_noise_format(o.format);
    if (!(o.confidence > 0.0 && o.confidence < 1.0)) throw host::UsageError("--confidence takes a value in (0, 1)");
    if (o.taus < 1) throw host::UsageError("--taus takes at least 1");
    if (!o.band_hz.empty() && (o.band_hz.size() != 2 || !(o.band_hz[0] > 0.0) || !(o.band_hz[1] > o.band_hz[0])))
        throw host::UsageError("--band takes LO,HI in Hz with 0 < LO < HI");
    if (o.segment != 0 && (o.segment < 16 || (o.segment & (o.segment - 1)) != 0))
        throw host::UsageError("--segment takes a power of two >= 16");

    // The figure's name is checked, and its folder opened, before the analysis starts, so a
    // mistyped --plot costs nothing; the figure appears only once it is drawn completely.
    if (!o.plot.empty()) host::plot_format_of(o.plot);
    host::CommandFiles().reads("input", o.input).writes("--plot", o.plot).writes("standard output", "-").check();
    std::unique_ptr<host::OutputFile> plot;
    if (!o.plot.empty()) {
        plot = std::make_unique<host::OutputFile>(o.plot);
    }

    const bool tty = isatty(STDERR_FILENO) != 0;
    ProgressBar bar(tty);
    const host::NoiseRecording rec = host::read_noise_recording(o.input, o.columns, [&](std::size_t rows) {
        if (rows >= kProgressMinSamples) bar.text("reading: " + std::to_string(rows) + " rows");
    });
    const double rate_hz = host::noise_sample_rate_hz(rec, o.rate_hz, [&](const std::string& w) {
        bar.clear();
        warn(w);
    });
    const std::size_t n = rec.samples();
    if (n < host::kMinNoiseSamples)
        throw host::InputError(rec.source + ": " + std::to_string(n) + " samples; the noise analysis needs at least " +
                               std::to_string(host::kMinNoiseSamples));
    const double longest_s = static_cast<double>(host::max_cluster_size(n)) / rate_hz;
    // Within half a sample of the longest cluster still rounds onto it.
    if (o.tau_max_s > longest_s + 0.5 / rate_hz) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "--tau-max %.6g s is beyond the record: the longest tau is floor((N-1)/2) samples = %.6g s "
                      "(%zu samples at %.6g Hz)",
                      o.tau_max_s, longest_s, n, rate_hz);
        throw host::UsageError(text);
    }
    if (o.tau_min_s > 0.0 && o.tau_max_s > 0.0 && o.tau_min_s > o.tau_max_s)
        throw host::UsageError("--tau-min is above --tau-max");
    if (o.tau_min_s > longest_s + 0.5 / rate_hz)
        throw host::UsageError("--tau-min is beyond the record's longest tau");
    if (o.segment > n)
        throw host::UsageError("--segment " + std::to_string(o.segment) + " is longer than the record (" +
                               std::to_string(n) + " samples)");

    host::ChannelNoiseOptions opt;
    opt.allan.tau_count = o.taus;
    opt.allan.tau_min_s = o.tau_min_s;
    opt.allan.tau_max_s = o.tau_max_s;
    opt.allan.confidence = o.confidence;
    opt.allan.threads = o.threads;
    opt.welch.segment_length = o.segment;
    opt.welch.threads = o.threads;
    if (!o.band_hz.empty()) {
        opt.band_lo_hz = o.band_hz[0];
        opt.band_hi_hz = o.band_hz[1];
    }

    const bool show = tty && n >= kProgressMinSamples;
    std::vector<host::ChannelNoise> results;
    for (const host::NoiseRecording::Column& c : rec.columns) {
        try {
            results.push_back(host::analyse_channel(c.name, c.quantity, c.values, rate_hz, opt, [&](double f) {
                if (show) bar.show("noise: " + host::printable(c.name), f);
            }));
        } catch (const std::invalid_argument& e) {
            bar.clear();
            throw host::UsageError(c.name + ": " + e.what() + " (see --band, --segment, --tau-min, --tau-max)");
        }
    }
    bar.clear();

    host::NoiseReportContext ctx{rec.source, o.confidence};
    std::string text;
    switch (format) {
        case host::NoiseFormat::kTable: text = host::format_noise_table(results, ctx); break;
        case host::NoiseFormat::kCsv: text = host::format_noise_csv(results, ctx); break;
        case host::NoiseFormat::kJson: text = host::format_noise_json(results, ctx); break;
    }
    if (plot)
        host::plot_noise_report(format == host::NoiseFormat::kJson ? text : host::format_noise_json(results, ctx),
                                *plot);
    print(text);
    if (plot) plot->commit();
}

}  // namespace

void register_noise(CLI::App& app) {
    auto o = std::make_shared<NoiseCommand>();
    CLI::App* cmd = app.add_subcommand("noise", "noise density, Allan deviation and noise terms of a recording at rest");
    cmd->footer(kNoiseFooter);
    cmd->add_option("input", o->input, "input CSV file, or - for standard input")->required();
    cmd->add_option("--format", o->format, "table (default), csv or json")->type_name("FMT");
    cmd->add_option("--plot", o->plot, "also draw ADEV and PSD per channel into this .png, .svg or .pdf (needs matplotlib)")
        ->type_name("FILE.png");
    cmd->add_option("--rate", o->rate_hz, "sample rate (default: 1 / the median time step)")
        ->type_name("HZ")
        ->check(finite_number());
    cmd->add_option("--taus", o->taus, "number of log-spaced tau values (default 100)")
        ->type_name("N")
        ->check(non_negative_integer());
    cmd->add_option("--tau-min", o->tau_min_s, "shortest tau (default: one sample)")
        ->type_name("S")
        ->check(finite_number());
    cmd->add_option("--tau-max", o->tau_max_s, "longest tau (default and limit: (N-1)/2 samples)")
        ->type_name("S")
        ->check(finite_number());
    cmd->add_option("--confidence", o->confidence, "two-sided confidence of the intervals (default 0.95)")
        ->type_name("C")
        ->check(finite_number());
    cmd->add_option("--band", o->band_hz, "noise-density band LO,HI (default 1 Hz to 0.4 x the rate)")
        ->delimiter(',')
        ->type_name("LO,HI")
        ->check(finite_number());
    cmd->add_option("--segment", o->segment, "Welch segment length, a power of two (default: about 10 s)")
        ->type_name("N")
        ->check(non_negative_integer());
    cmd->add_option("--threads", o->threads, "worker threads (default 0: one per core)")
        ->type_name("N")
        ->check(non_negative_integer());
    add_column_options(*cmd, o->columns, true);
    cmd->callback([o] { run(*o); });
}

}  // namespace clino::app
