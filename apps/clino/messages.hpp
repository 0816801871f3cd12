// How errors reach the user: one line each, "clino: ..." or "FILE:LINE: reason". Every
// message goes through host::printable: names and fields from files are shown with their
// control characters escaped (\x1b), never sent to the terminal as they are.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "clino/host/errors.hpp"

namespace clino::app {

// CLI11's failure message (a usage error), on one line.
std::string one_line_failure(const CLI::App* app, const CLI::Error& e);

// Prints an input error and returns the exit status (2).
int report(const host::InputError& e);

// Prints "clino: TEXT" on standard error (a warning, a note, a summary).
void say(const std::string& text);

// Prints "clino: warning: TEXT"; the commands' warning callback.
void warn(const std::string& text);

}  // namespace clino::app
