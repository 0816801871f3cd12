// The files one command reads and writes, checked against each other before anything is
// written: no output may be one of the inputs, and no two outputs may be the same file.
//
// Files are compared by device and inode after following symbolic links, so other
// spellings, symbolic and hard links are caught; an output that does not exist yet is
// compared with the other outputs by its resolved path. "-" is standard input for a read and
// standard output for a write, compared through fstat of descriptor 0 or 1: standard input
// redirected from FILE, or standard output redirected (>>) to FILE, count as FILE. Only
// regular files (and pipes, for two outputs) can collide: a device such as /dev/null may be
// named by several outputs; two outputs to standard output always collide.
#pragma once

#include <string>
#include <vector>

namespace clino::host {

class CommandFiles {
public:
    // `role` names the file in messages: an option ("-o", "--cal") or "input". An empty path
    // (the option was not given) is ignored. Both return *this for chaining.
    CommandFiles& reads(const std::string& role, const std::string& path);
    CommandFiles& writes(const std::string& role, const std::string& path);
    // Every file in `folder` whose name ends in `suffix` is read (the sensor database); a
    // folder that cannot be listed adds nothing (the reader reports it).
    CommandFiles& reads_folder(const std::string& role, const std::string& folder, const std::string& suffix);

    // Throws UsageError, naming both files, at the first output that is an input or another
    // output, e.g. "-o 'p.json' is the --params file; write to another file".
    void check() const;

private:
    struct Entry {
        std::string role;
        std::string path;
    };
    std::vector<Entry> reads_;
    std::vector<Entry> writes_;
};

}  // namespace clino::host
