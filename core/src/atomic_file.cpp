#include "apathy/atomic_file.hpp"

#include "apathy/error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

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
}  // namespace

void write_file_atomically(const std::string& path, const std::string& bytes) {
    if (is_special_file(path)) return write_in_place(path, bytes);
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) throw InputError(path, "is a folder, not a file");
    // mkstemp in the target's folder keeps the rename on one file system (atomic).
    std::string temp = path + ".tmp-XXXXXX";
    int fd = ::mkstemp(temp.data());
    if (fd < 0) throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    const char* data = bytes.data();
    size_t left = bytes.size();
    while (left > 0) {
        ssize_t n = ::write(fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            int err = errno;
            ::close(fd);
            ::unlink(temp.c_str());
            throw InputError(path, std::string("cannot write: ") + std::strerror(err));
        }
        data += n;
        left -= static_cast<size_t>(n);
    }
    // mkstemp creates 0600; published files get the usual 0644 (less umask).
    mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        ::unlink(temp.c_str());
        throw InputError(path, "cannot flush to disk");
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        int err = errno;
        ::unlink(temp.c_str());
        throw InputError(path, std::string("cannot replace: ") + std::strerror(err));
    }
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
