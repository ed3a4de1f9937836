#pragma once
// The one home of `motionstyle stylize`'s per-clip work: the single-clip command and every clip of
// `stylize --batch` go through stylizeClip(), so a batch writes exactly the files single runs would.

#include "cli.h"

#include "model/style_sources.h"
#include "model/stylizer.h"

#include "io/file_io.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ms::cli {

// What the arguments ask for, parsed but nothing loaded (a --jobs parent stops here).
struct StylizeRequest {
    std::string kind; // "reference", "label" or "prior"
    std::vector<std::string> refs;
    std::string label;
    std::string towards; // --towards as given, empty when absent
    model::StylizeOptions options;
    std::string modelChoice; // supervised, unsupervised or a stylizer file
    std::filesystem::path modelsDir;
    int threads = 2;
    bool modelSkeleton = false;
    std::string format; // ".bvh" etc. from --format; empty: the content's
    std::string mapFile; // --map, empty when absent
};

// Everything the clips share, loaded once: the stylizer and the style sources.
struct StylizeSetup {
    StylizeRequest request;
    std::optional<model::Stylizer> stylizer;
    model::NamedStyleSource style;
    std::string name; // the source token of the result names ("label-elderly-w50", ...)
};

// The options of `stylize` other than CONTENT, -o and --batch: kOk, or an error already printed
// (the exit code to return). `refs` are the --reference values with their extra positionals.
int parseStylizeRequest(const Arguments& args, std::vector<std::string> refs, StylizeRequest& out);

// Loads the stylizer and the style sources: kOk, or an error already printed.
int loadStylizeSetup(const StylizeRequest& request, StylizeSetup& out);

// The result files of `content` in `outDir`, one per sample (CONTENT_SOURCE_sSEED.EXT, seed S + i).
std::vector<std::filesystem::path> stylizeOutputs(
    const StylizeSetup& setup, const std::filesystem::path& content, const std::filesystem::path& outDir);

// The extension of `content`'s results: --format's, else the content's own where io writes it, else
// .bvh (always .bvh on the model's skeleton).
std::string resultExtensionFor(const StylizeRequest& request, const std::filesystem::path& content);

struct StylizedFiles {
    std::vector<model::StylizedClip> results; // per sample: style, seed and the clip as written
    int contentFrames = 0;
    double contentFps = 0;
    std::string skeleton; // "model" or the content's mapping
};

// Reads, maps and stylizes `content`, and writes results[i] to outputs[i] (the folders must exist;
// every file through a temporary sibling, synced and renamed into place; with CreateNew, a name that
// exists by then, made by another process, is an error). When a write fails, the results this call
// already wrote are removed: a folder never holds part of a run's set. The error is one line naming the
// file, as the command prints it.
Result<StylizedFiles> stylizeClip(const StylizeSetup& setup, const std::filesystem::path& content,
    const std::vector<std::filesystem::path>& outputs, io::WriteMode mode);

// stylize --batch (cli_stylize_batch.cpp); `argv` is what `args` was scanned from, for the workers.
int runStylizeBatch(const Arguments& args, const std::vector<std::string>& argv, const StylizeRequest& request);

} // namespace ms::cli
