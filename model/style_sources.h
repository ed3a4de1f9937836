#pragma once
// What the command line and the studio share when they stylize for a user: style sources read from
// clips (any mappable skeleton) or named by a label or the prior, the content's own style label,
// and the names of the result files. One rule for both, so that the same request gives the same
// files. Torch-free.

#include "model/stylizer.h"

#include "io/error.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ms::model {

// A style source and the token that names it in result files ("label-elderly", "prior", "ref-walk").
struct NamedStyleSource {
    StyleSource source;
    std::string name;
};

NamedStyleSource labelSource(const std::string& label);
NamedStyleSource priorSource();
// The references: clip files or folders of them (BVH, FBX, glTF, GLB), each retargeted onto the model
// skeleton, with their Bandai-Namco style labels where known. `cancelled` is asked between files; a
// true answer ends the reading with a Cancelled error.
Result<NamedStyleSource> referenceSource(
    const std::vector<std::filesystem::path>& references, const std::function<bool()>& cancelled = {});

// The clip files a reference names: the file itself, or a folder's BVH, FBX, glTF and GLB files, sorted.
std::vector<std::filesystem::path> clipFilesOf(const std::filesystem::path& path);

// The content's style label for StylizeOptions::contentLabel: its dataset label, unless `stylizer` is
// supervised and does not know it (then empty: the model's default).
std::string contentLabelFor(const std::filesystem::path& content, const Stylizer& stylizer);

// "CONTENT_SOURCE_sSEED": the result file's name without extension, as file-name-safe tokens.
std::string resultStem(const std::filesystem::path& content, const std::string& sourceName, unsigned long long seed);
// The content's own extension when io::writeClip writes it, else ".bvh".
std::string resultExtension(const std::filesystem::path& content);

} // namespace ms::model
