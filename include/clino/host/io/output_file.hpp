// Where a command writes: standard output, or a file that appears only when complete.
//
// A named file is written to a temporary file in the same folder and renamed over the
// target by commit(); without commit (an error, an exception) the temporary file is
// removed, so a failed run never leaves partial output behind and never touches an
// existing file of that name. A replaced file keeps its permissions; through a symbolic link
// the file it names is replaced and the link stays. A name that is not a regular file (a
// device such as /dev/null, a FIFO) is written directly: there is nothing to replace. A command
// ended by any signal whose default action terminates (SIGINT, SIGTERM, SIGHUP, SIGPIPE,
// SIGXFSZ from `ulimit -f`, SIGUSR1, SIGALRM, SIGSEGV, ...: terminating_signals()) removes its
// uncommitted temporary files before it dies of that signal (the handlers are installed on
// first use, only where the signal has its default action); only SIGKILL can leave one behind.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace clino::host {

class OutputFile {
public:
    // "-" is standard output. Throws InputError when the folder is not writable.
    explicit OutputFile(const std::string& path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    // Writes all n bytes; throws InputError (e.g. disk full).
    void write(const char* data, std::size_t n);
    // Makes the output final: close and rename for a file, flush for standard output.
    void commit();

    const std::string& name() const noexcept { return name_; }
    // The temporary file behind a named output, for a writer that needs a path rather than
    // write() (another process, e.g. the plotting script); empty for standard output, a
    // device or a FIFO.
    const std::string& temp_path() const noexcept { return temp_path_; }

private:
    int fd_ = -1;
    std::string name_;       // the target path, or "<stdout>"
    std::string temp_path_;  // empty for standard output, a device or a FIFO
    std::string target_path_;  // what commit() renames onto: the name, or where its link points
    bool standard_ = false;  // "-": messages say "standard output"
    bool committed_ = false;
    int pending_slot_ = -1;  // registration for the signal handler's cleanup
};

// The signals whose cleanup handler OutputFile installs: every one whose default action ends
// the process, SIGKILL and SIGSTOP excepted (they cannot be caught).
const std::vector<int>& terminating_signals();

// True when both name the same existing file (same device and inode: catches other
// spellings, symbolic and hard links). "-" stands for standard input/output.
bool same_file(const std::string& a, const std::string& b);

// Throws UsageError when `output` would replace `input`; `option` names the output in the
// message ("-o", "--plot"). A CommandFiles with one read and one write (command_files.hpp).
void refuse_overwriting_input(const std::string& input, const std::string& output,
                              const std::string& option = "-o");

}  // namespace clino::host
