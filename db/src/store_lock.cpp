#include "db/store_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace db {
namespace {

std::string this_holder() {
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) != 0 || host[0] == 0)
        std::strcpy(host, "unknown");
    const std::time_t now = std::time(nullptr);
    std::tm parts{};
    gmtime_r(&now, &parts);
    char since[32];
    std::strftime(since, sizeof since, "%Y-%m-%dT%H:%M:%SZ", &parts);
    return "process " + std::to_string(::getpid()) + " on host " + host + " since " + since;
}

std::string read_holder(int fd) {
    char text[512] = {};
    const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
    std::string holder(text, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0'))
        holder.pop_back();
    return holder;
}

// The open file is still the one the path names (a holder that stopped may have removed it
// between our open and our lock, and a third process may have made a new one since).
bool still_named(int fd, const std::string& path) {
    struct stat opened {
    }, named{};
    return ::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 &&
           opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

}  // namespace

StoreLock::StoreLock(const std::string& database_path) {
    if (database_path.empty() || database_path == ":memory:")
        return;
    for (int attempt = 0; attempt < 5; ++attempt) {
        if (try_lock(database_path))
            return;
    }
    throw DatabaseError("cannot lock '" + database_path + "': its lock file keeps being replaced");
}

bool StoreLock::try_lock(const std::string& database_path) {
    const std::string path = database_path + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        throw DatabaseError("cannot make the lock file '" + path + "': " + std::strerror(errno));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        const std::string other = read_holder(fd);
        ::close(fd);
        if (error != EWOULDBLOCK)
            throw DatabaseError("cannot lock '" + path + "': " + std::strerror(error));
        throw StoreBusy("'" + database_path + "' is being recorded by another swarmpilot (" +
                        (other.empty() ? "a process just starting" : other) +
                        "); stop that one first, or give this one another --db");
    }
    if (!still_named(fd, path)) {
        ::close(fd);
        return false;
    }
    holder_ = this_holder();
    const std::string text = holder_ + "\n";
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
        const int error = errno;
        ::close(fd);
        throw DatabaseError("cannot write the lock file '" + path + "': " + std::strerror(error));
    }
    path_ = path;
    fd_ = fd;
    return true;
}

StoreLock::~StoreLock() {
    if (fd_ < 0)
        return;
    ::unlink(path_.c_str());  // while still held, so that no one locks a file about to go
    ::close(fd_);
}

}  // namespace db
