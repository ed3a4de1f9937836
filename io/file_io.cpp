#include "io/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#include <fcntl.h>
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

std::filesystem::path temporarySibling(const std::filesystem::path& file)
{
    static thread_local std::mt19937 rng { std::random_device {}() };
    std::filesystem::path tmp = writeTarget(file); // same folder, so the same file system as the target
    tmp += ".tmp" + std::to_string(rng() % 1000000);
    return tmp;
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

Status replaceFile(const std::filesystem::path& temporary, const std::filesystem::path& file)
{
    std::error_code ec;
    const std::filesystem::path target = writeTarget(file);
    // The data reaches the disk before the name does: after a crash the final name holds either the
    // old file or the whole new one, never a torn one (a batch run trusts an existing result).
    if (!syncPath(temporary, false)) {
        const std::string why = std::strerror(errno);
        std::filesystem::remove(temporary, ec);
        return makeError(Error::Kind::Io, "cannot write: " + why, file);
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

Status writeFileAtomically(const std::filesystem::path& file, std::string_view bytes)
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
    return replaceFile(tmp, file);
}

} // namespace ms::io
