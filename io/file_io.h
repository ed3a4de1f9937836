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

// What a write does where the name exists. Replace: the file is replaced (through a symbolic link, the
// file it points to), keeping its mode. CreateNew: the write fails and nothing is changed; the file
// system decides at the moment the name is created, so two processes writing one name never both
// succeed (the "never overwrite without --force" rule holds between processes too).
enum class WriteMode { Replace, CreateNew };

// Writes bytes to `file` through a temporary sibling renamed into place, so that a failed write
// never leaves half a file behind or destroys the previous one.
Status writeFileAtomically(
    const std::filesystem::path& file, std::string_view bytes, WriteMode mode = WriteMode::Replace);

// "~/.../name.tmp-PID-RANDOM" beside `file`, for writers that must let a library write the file itself.
std::filesystem::path temporarySibling(const std::filesystem::path& file);

// The name a temporary was for ("x.bvh" for "x.bvh.tmp-PID-RANDOM", or the older "x.bvh.tmpRANDOM")
// when `path` is one whose process has ended (a run that was killed or lost its machine); empty for
// every other name, and for the temporaries of processes still running.
std::filesystem::path leftoverTemporaryTarget(const std::filesystem::path& path);

// Removes what ended processes left beside `file` while writing it (files or glTF staging folders);
// best effort.
void removeLeftoverTemporaries(const std::filesystem::path& file);

// The file a write to `file` replaces: `file` itself, or where its chain of symbolic links ends.
std::filesystem::path writeTarget(const std::filesystem::path& file);

// Moves a finished temporary file to `file` as `mode` says (Replace: onto writeTarget(file), with the
// mode of the file it replaces); removes the temporary on failure.
Status replaceFile(
    const std::filesystem::path& temporary, const std::filesystem::path& file, WriteMode mode = WriteMode::Replace);

// True when anything is at `path`, a dangling symbolic link included.
bool nameExists(const std::filesystem::path& path);

// Creates `folder` when missing and checks that a file can be created in it, before a long piece of
// work writes there: the error names the folder and says why (read-only, no permission, not a folder).
Status checkWritableFolder(const std::filesystem::path& folder);

} // namespace ms::io
