#include "apathy/atomic_file.hpp"

#include "apathy/error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace apathy {

namespace {
// Devices and pipes (/dev/null, /dev/stdout, a FIFO) are written in place: renaming a temporary
// file over them would replace the device node itself.
bool is_special_file(const std::string& path) {
    struct stat info {};
    return ::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode) && !S_ISDIR(info.st_mode);
}

void write_in_place(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError(path, "cannot write");
}

bool exists(const std::string& path) {
    struct stat info {};
    return ::lstat(path.c_str(), &info) == 0;
}

std::string folder_of(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

void write_all(int fd, const std::string& path, const std::string& bytes) {
    const char* data = bytes.data();
    size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
        }
        data += n;
        left -= static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0) throw InputError(path, "cannot flush to disk");
}

// Gives the finished temporary `from` the name `path`: link() refuses an existing name
// atomically (keep), rename() replaces it atomically (replace).
void publish(const std::string& from, bool follow_symlink, const std::string& path, Existing existing) {
    const int flags = follow_symlink ? AT_SYMLINK_FOLLOW : 0;
    if (existing == Existing::keep) {
        if (::linkat(AT_FDCWD, from.c_str(), AT_FDCWD, path.c_str(), flags) == 0) return;
        if (errno == EEXIST) throw FileExistsError(path);
        throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    }
    // An unnamed file cannot be renamed: it gets a temporary name first, for a moment.
    std::string named = from;
    if (follow_symlink) {
        named = path + ".tmp-" + std::to_string(::getpid());
        ::unlink(named.c_str());
        if (::linkat(AT_FDCWD, from.c_str(), AT_FDCWD, named.c_str(), flags) != 0)
            throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    }
    if (std::rename(named.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(named.c_str());
        throw InputError(path, std::string("cannot replace: ") + std::strerror(err));
    }
}
}  // namespace

void write_file_atomically(const std::string& path, const std::string& bytes, Existing existing) {
    if (is_special_file(path)) return write_in_place(path, bytes);
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) throw InputError(path, "is a folder, not a file");
    if (existing == Existing::keep && exists(path)) throw FileExistsError(path);  // before any work

    mode_t mask = ::umask(0);
    ::umask(mask);
    // An unnamed file in the target's folder (same file system, so publishing is atomic).
    int fd = ::open(folder_of(path).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666 & ~mask);
    std::string temp;
    if (fd < 0) {
        if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL)
            throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
        // A file system without O_TMPFILE: a named temporary (left behind if killed mid-write).
        temp = path + ".tmp-XXXXXX";
        fd = ::mkstemp(temp.data());
        if (fd < 0) throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
        ::fchmod(fd, 0666 & ~mask);  // mkstemp creates 0600
    }
    try {
        write_all(fd, path, bytes);
        if (temp.empty())
            publish("/proc/self/fd/" + std::to_string(fd), true, path, existing);
        else
            publish(temp, false, path, existing);
    } catch (...) {
        ::close(fd);
        if (!temp.empty()) ::unlink(temp.c_str());
        throw;
    }
    ::close(fd);
    if (!temp.empty()) ::unlink(temp.c_str());  // after link(); rename() already consumed it
}

void refuse_existing(const std::vector<std::string>& paths, Existing existing) {
    if (existing == Existing::replace) return;
    for (const std::string& path : paths)
        if (exists(path)) throw FileExistsError(path);
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw InputError(path, "cannot open file");
    // One allocation of the file's size (a stream buffer grown by doubling copied a 500 MB
    // cache seven times); devices and pipes, which have no size, are read in pieces.
    const std::streamoff size = in.tellg();
    std::string bytes;
    if (size > 0) {
        bytes.resize(static_cast<size_t>(size));
        in.seekg(0);
        in.read(bytes.data(), size);
        if (in.gcount() != size) throw InputError(path, "read failed");
        return bytes;
    }
    in.clear();
    in.seekg(0);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) throw InputError(path, "read failed");
    return buffer.str();
}

}  // namespace apathy
