#include "io/file_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <random>

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

namespace ms::io {

Result<std::string> readFileBytes(const std::filesystem::path& file)
{
    std::string bytes;
    if (Status read = readFileInto(file, bytes); !read)
        return read.error();
    return bytes;
}

Status readFileInto(const std::filesystem::path& file, std::string& bytes)
{
    bytes.clear(); // keeps the capacity
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        return makeError(Error::Kind::Io, "is a folder, not a file", file);
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f)
        return makeError(Error::Kind::Io, std::string("cannot open: ") + std::strerror(errno), file);
    // One allocation of the file's size (none when `bytes` already has room) and one read.
    if (std::fseek(f, 0, SEEK_END) == 0) {
        const long size = std::ftell(f);
        if (size > 0)
            bytes.resize(std::size_t(size));
        std::rewind(f);
    }
    std::size_t got = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
    bytes.resize(got);
    char buffer[1 << 16]; // the rest, for files that grew or whose size is unknown (pipes)
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
        bytes.append(buffer, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed)
        return makeError(Error::Kind::Io, "read error", file);
    return Ok {};
}

std::filesystem::path writeTarget(const std::filesystem::path& file)
{
    // Symbolic links are followed (a link in a pipeline's output folder names where the data goes), so the
    // rename replaces the file the chain ends at; a loop or a link without a target stops the walk.
    std::filesystem::path p = file;
    std::error_code ec;
    for (int hops = 0; hops < 40 && std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec)); ++hops) {
        const std::filesystem::path next = std::filesystem::read_symlink(p, ec);
        if (ec)
            break;
        p = next.is_absolute() ? next : p.parent_path() / next;
    }
    return p;
}

namespace {

std::string randomDigits()
{
    static thread_local std::mt19937 rng { std::random_device {}() };
    return std::to_string(rng() % 1000000);
}

bool allDigits(std::string_view s)
{
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

} // namespace

std::filesystem::path temporarySibling(const std::filesystem::path& file)
{
    // Same folder, so the same file system as the target. The process id tells a later run whether the
    // writer is still at work or left the file behind.
    std::filesystem::path tmp = writeTarget(file);
    tmp += ".tmp-" + std::to_string(::getpid()) + "-" + randomDigits();
    return tmp;
}

std::filesystem::path leftoverTemporaryTarget(const std::filesystem::path& path)
{
    const std::string name = path.filename().string();
    const std::size_t at = name.rfind(".tmp");
    if (at == std::string::npos || at == 0)
        return {};
    const std::string_view suffix = std::string_view(name).substr(at + 4);
    if (!allDigits(suffix)) { // "-PID-RANDOM"
        const std::size_t dash = suffix.find('-', 1);
        if (suffix.size() < 4 || suffix[0] != '-' || dash == std::string_view::npos
            || !allDigits(suffix.substr(1, dash - 1)) || !allDigits(suffix.substr(dash + 1)) || dash > 12)
            return {};
        const pid_t pid = pid_t(std::stol(std::string(suffix.substr(1, dash - 1))));
        if (pid <= 0 || ::kill(pid, 0) == 0 || errno == EPERM)
            return {}; // its writer is still running
    } // digits alone: an older version's temporary, which names no process
    return path.parent_path() / name.substr(0, at);
}

void removeLeftoverTemporaries(const std::filesystem::path& file)
{
    std::error_code ec;
    const std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
    const std::string name = file.filename().string();
    for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
        const std::string entry = e.path().filename().string();
        if (entry.size() > name.size() && entry.compare(0, name.size(), name) == 0
            && leftoverTemporaryTarget(e.path()).filename() == name) {
            std::error_code removeError;
            std::filesystem::remove_all(e.path(), removeError);
        }
    }
}

bool nameExists(const std::filesystem::path& path)
{
    std::error_code ec;
    return std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found && !ec;
}

Status checkWritableFolder(const std::filesystem::path& folder)
{
    std::error_code ec;
    const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
    std::filesystem::create_directories(dir, ec);
    if (ec)
        return makeError(Error::Kind::Io, "cannot create the folder: " + ec.message(), folder);
    if (!std::filesystem::is_directory(dir, ec))
        return makeError(Error::Kind::Io, "is not a folder", folder);
    const std::filesystem::path probe
        = dir / (".motionstyle-write-test-" + std::to_string(::getpid()) + "-" + randomDigits());
    const int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0600);
    if (fd < 0)
        return makeError(Error::Kind::Io, std::string("cannot write into the folder: ") + std::strerror(errno), folder);
    ::close(fd);
    ::unlink(probe.c_str());
    return Ok {};
}

namespace {

// fsync on a file or folder by name; false when it could not be opened or synced.
bool syncPath(const std::filesystem::path& p, bool folder)
{
    const int fd = ::open(p.c_str(), (folder ? O_DIRECTORY : 0) | O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return false;
    const bool ok = ::fsync(fd) == 0;
    ::close(fd);
    return ok;
}

} // namespace

Status replaceFile(const std::filesystem::path& temporary, const std::filesystem::path& file, WriteMode mode)
{
    std::error_code ec;
    const std::filesystem::path target = mode == WriteMode::CreateNew ? file : writeTarget(file);
    // The data reaches the disk before the name does: after a crash the final name holds either the
    // old file or the whole new one, never a torn one (a batch run trusts an existing result).
    if (!syncPath(temporary, false)) {
        const std::string why = std::strerror(errno);
        std::filesystem::remove(temporary, ec);
        return makeError(Error::Kind::Io, "cannot write: " + why, file);
    }
    if (mode == WriteMode::CreateNew) {
        // The name is created by one call that fails when it exists: renameat2's RENAME_NOREPLACE, or a
        // hard link (also exclusive) on file systems without it.
        int error = 0;
        if (::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) != 0) {
            error = errno;
            if (error == EINVAL || error == ENOSYS || error == ENOTSUP) {
                error = ::link(temporary.c_str(), target.c_str()) == 0 ? 0 : errno;
                ::unlink(temporary.c_str());
            }
        }
        if (error != 0) {
            std::filesystem::remove(temporary, ec);
            if (error == EEXIST)
                return makeError(Error::Kind::Io, "exists (created while this program worked); not overwritten", file);
            return makeError(Error::Kind::Io, std::string("cannot write: ") + std::strerror(error), file);
        }
        const std::filesystem::path folder = target.parent_path();
        syncPath(folder.empty() ? std::filesystem::path(".") : folder, true);
        return Ok {};
    }
    // The new file keeps the mode of the one it replaces (a 0640 file stays 0640).
    const std::filesystem::file_status old = std::filesystem::status(target, ec);
    if (!ec && std::filesystem::is_regular_file(old))
        std::filesystem::permissions(temporary, old.permissions() & std::filesystem::perms::mask, ec);
    ec.clear();
    std::filesystem::rename(temporary, target, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return makeError(Error::Kind::Io, "cannot write: " + ec.message(), file);
    }
    const std::filesystem::path folder = target.parent_path();
    syncPath(folder.empty() ? std::filesystem::path(".") : folder, true); // the rename itself; best effort
    return Ok {};
}

Status writeFileAtomically(const std::filesystem::path& file, std::string_view bytes, WriteMode mode)
{
    const std::filesystem::path tmp = temporarySibling(file);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f)
        return makeError(Error::Kind::Io, std::string("cannot write: ") + std::strerror(errno), file);
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0;
    const int writeErrno = errno;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
        const std::string why = std::strerror(ok ? errno : writeErrno);
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        return makeError(Error::Kind::Io, "cannot write: " + why, file);
    }
    return replaceFile(tmp, file, mode);
}

} // namespace ms::io
