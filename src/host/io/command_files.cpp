#include "clino/host/io/command_files.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>

#include "clino/host/errors.hpp"

namespace clino::host {

namespace {

struct Identity {
    bool exists = false;
    bool regular = false;
    bool pipe = false;  // a FIFO or socket: two writers would interleave
    dev_t dev{};
    ino_t ino{};
    std::string resolved;  // a named path with links resolved (its folder's, when it does not exist)
};

std::string resolved_path(const std::string& path) {
    if (char* real = ::realpath(path.c_str(), nullptr)) {
        std::string r = real;
        std::free(real);
        return r;
    }
    // Not there yet: the folder resolved, the name as given (what OutputFile will create).
    const auto slash = path.rfind('/');
    const std::string folder = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    if (char* real = ::realpath(folder.c_str(), nullptr)) {
        std::string r = real;
        std::free(real);
        return (r == "/" ? "" : r) + "/" + name;
    }
    return path;
}

// `standard_fd` is the descriptor "-" stands for (0 for a read, 1 for a write).
Identity identity_of(const std::string& path, int standard_fd) {
    Identity id;
    struct stat st {};
    if (path == "-") id.exists = ::fstat(standard_fd, &st) == 0;
    else {
        id.exists = ::stat(path.c_str(), &st) == 0;  // follows symbolic links
        id.resolved = resolved_path(path);
    }
    if (id.exists) {
        id.regular = S_ISREG(st.st_mode);
        id.pipe = S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode);
        id.dev = st.st_dev;
        id.ino = st.st_ino;
    }
    return id;
}

bool same_inode(const Identity& a, const Identity& b) {
    return a.exists && b.exists && a.dev == b.dev && a.ino == b.ino;
}

std::string output_name(const std::string& role, const std::string& path) {
    if (path == "-") return role == "standard output" ? role : role + " (standard output)";
    return role + " '" + path + "'";
}

}  // namespace

CommandFiles& CommandFiles::reads(const std::string& role, const std::string& path) {
    if (!path.empty()) reads_.push_back({role, path});
    return *this;
}

CommandFiles& CommandFiles::reads_folder(const std::string& role, const std::string& folder,
                                         const std::string& suffix) {
    if (DIR* d = ::opendir(folder.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
                reads_.push_back({role, folder + "/" + name});
        }
        ::closedir(d);
    }
    return *this;
}

CommandFiles& CommandFiles::writes(const std::string& role, const std::string& path) {
    if (!path.empty()) writes_.push_back({role, path});
    return *this;
}

void CommandFiles::check() const {
    std::vector<Identity> in, out;
    for (const Entry& e : reads_) in.push_back(identity_of(e.path, 0));
    for (const Entry& e : writes_) out.push_back(identity_of(e.path, 1));
    for (std::size_t w = 0; w < writes_.size(); ++w) {
        const Entry& o = writes_[w];
        for (std::size_t r = 0; r < reads_.size(); ++r) {
            // Only a regular file can be replaced or truncated under the reader.
            if (!(in[r].regular && out[w].regular && same_inode(in[r], out[w]))) continue;
            const Entry& i = reads_[r];
            std::string what = i.role == "input" ? "the input file" : "the " + i.role + " file";
            if (i.path == "-") what += " (standard input)";
            else if (o.path == "-") what += " '" + i.path + "'";
            throw UsageError(output_name(o.role, o.path) + " is " + what + "; write to another file");
        }
        for (std::size_t v = 0; v < w; ++v) {
            const Entry& p = writes_[v];
            const bool both_standard = o.path == "-" && p.path == "-";
            const bool same_existing =
                same_inode(out[v], out[w]) && (out[w].regular || out[w].pipe);
            const bool same_new = !out[v].exists && !out[w].exists && o.path != "-" && p.path != "-" &&
                                  out[v].resolved == out[w].resolved;
            if (both_standard || same_existing || same_new)
                throw UsageError(output_name(p.role, p.path) + " and " + output_name(o.role, o.path) +
                                 " are the same file; write each to its own file");
        }
    }
}

}  // namespace clino::host
