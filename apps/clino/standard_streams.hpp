// Standard input, output and error of the command: closed ones held, write errors reported.
#pragma once

#include <string>

namespace clino::app {

// A descriptor 0, 1 or 2 closed at start (`clino ... >&-`) is held on /dev/null, opened for
// the other direction: no file the command opens can take its number (a CSV written into
// the input, a message into an output file), and using it fails as a closed one does (EBADF).
void hold_closed_standard_descriptors();

// Writes `text` to standard output and flushes it (a report, written once); throws InputError "cannot write standard
// output: reason" when the write fails.
void print(const std::string& text);

// Flushes and closes standard output. A write that failed at any time (a full disk,
// /dev/full, a closed descriptor) is reported on standard error, unless `quiet` (the command
// has failed and said why already); returns the exit status (0, or 2 after a failure).
int finish_standard_output(bool quiet);

}  // namespace clino::app
