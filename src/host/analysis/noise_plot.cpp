#include "clino/host/analysis/noise_plot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "clino/host/errors.hpp"
#include "clino/host/io/installed_data.hpp"

extern char** environ;

namespace clino::host {

namespace {

std::string env_or(const char* name, const std::string& fallback) {
    const char* v = std::getenv(name);
    return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

}  // namespace

std::string plot_format_of(const std::string& path) {
    const auto dot = path.rfind('.');
    const auto slash = path.rfind('/');
    std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (ext == "png" || ext == "svg" || ext == "pdf") return ext;
    throw UsageError("--plot '" + path + "': name a .png, .svg or .pdf file");
}

void plot_noise_report(const std::string& report_json, const OutputFile& plot) {
    const std::string& png_path = plot.name();
    const std::string python = env_or("CLINO_PYTHON", "/usr/bin/python3");
    const std::string script = data_dir("CLINO_PYTHON_DIR", "python", CLINO_SOURCE_PYTHON_DIR) + "/clino_noise_plot.py";
    if (access(script.c_str(), R_OK) != 0)
        throw std::runtime_error("--plot: the plotting script " + script + " is missing (set CLINO_PYTHON_DIR)");

    // The report for the script: an OutputFile in TMPDIR that is never committed, so its
    // temporary file (the path the script reads) goes on every exit, signals included.
    const std::string folder = env_or("TMPDIR", "/tmp");
    OutputFile report(folder + "/clino-noise-" + std::to_string(::getpid()) + ".json");
    if (report.temp_path().empty())  // the name is a device or FIFO: there is no file to hand over
        throw std::runtime_error("--plot: cannot create a temporary file in " + folder);
    report.write(report_json.data(), report_json.size());

    // posix_spawn with an argument vector: no shell, so no quoting of file names.
    // A regular file is drawn into its temporary file; a FIFO or device is written as it is.
    const std::string& draw_into = plot.temp_path().empty() ? png_path : plot.temp_path();
    std::vector<std::string> args{python, script, report.temp_path(), draw_into, plot_format_of(png_path)};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw std::runtime_error("--plot: cannot run " + python + " (set CLINO_PYTHON to a Python 3 with matplotlib)");
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("--plot: " + python + " could not draw " + png_path + " (see the line above)");
}

}  // namespace clino::host
