#pragma once
// Whole-file reads and crash-safe writes shared by the readers and writers.

#include "io/error.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace ms::io {

// Reads a whole file into memory; the Error says why it could not (missing, a folder, unreadable).
Result<std::string> readFileBytes(const std::filesystem::path& file);

// The same into `bytes`, reusing its capacity: a caller reading many files through one buffer
// touches no fresh memory per file.
Status readFileInto(const std::filesystem::path& file, std::string& bytes);

// Writes bytes to `file` through a temporary sibling renamed into place, so that a failed write
// never leaves half a file behind or destroys the previous one. A symbolic link is written through
// (the file it points to is replaced, the link stays), and a replaced file keeps its mode.
Status writeFileAtomically(const std::filesystem::path& file, std::string_view bytes);

// "~/.../name.tmp1234" beside `file`, for writers that must let a library write the file itself.
std::filesystem::path temporarySibling(const std::filesystem::path& file);

// The file a write to `file` replaces: `file` itself, or where its chain of symbolic links ends.
std::filesystem::path writeTarget(const std::filesystem::path& file);

// Renames a finished temporary file onto writeTarget(file), with the mode of the file it replaces;
// removes the temporary on failure.
Status replaceFile(const std::filesystem::path& temporary, const std::filesystem::path& file);

} // namespace ms::io
