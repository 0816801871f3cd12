#include "messages.hpp"

#include <cstdio>

#include "clino/host/io/printable.hpp"

namespace clino::app {

std::string one_line_failure(const CLI::App* /*app*/, const CLI::Error& e) {
    return "clino: " + host::printable(e.what()) + " (see --help)\n";
}

int report(const host::InputError& e) {
    // A located error already names FILE:LINE, which editors and grep understand as is.
    if (e.located()) std::fprintf(stderr, "%s\n", host::printable(e.what()).c_str());
    else std::fprintf(stderr, "clino: %s\n", host::printable(e.what()).c_str());
    return 2;
}

void say(const std::string& text) { std::fprintf(stderr, "clino: %s\n", host::printable(text).c_str()); }

void warn(const std::string& text) { say("warning: " + text); }

}  // namespace clino::app
