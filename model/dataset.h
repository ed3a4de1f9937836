#pragma once
// The dataset pipeline (no torch): find clips and labels, cache features, split, normalise.
//
// Inputs are folders of BVH files (searched recursively) or manifests:
// - Bandai-Namco layout: X.bvh with X.json {"content": i, "style": j}, the indices 0-based into
//   cfg/content_label.txt and cfg/style_label.txt found in the folder or a parent of it;
// - a CSV manifest (header "file,content,style"; file relative to the manifest; labels as names,
//   either may be empty) or a JSON manifest ([{"file": ..., "content": ..., "style": ...}, ...]);
// - folders without labels (content and style stay empty): fine for the autoencoder and the GMR.
//
// Split: by file name only, so that it is stable when clips are added: the 64-bit FNV-1a hash of the
// file stem modulo 100 gives train (0-79), validation (80-89) or test (90-99). A mirrored copy is a
// feature-space copy of its source and lives in the source's split.

#include "model/features.h"

#include "io/error.h"

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ms::model {

enum class Split { Train, Val, Test };
const char* toString(Split split);
Split splitOfName(const std::string& stem);

struct ClipEntry {
    std::filesystem::path file;
    std::string name; // file stem
    std::string source; // the input (folder or manifest) name it came from, e.g. "dataset-2"
    std::string content; // label names; empty when unlabelled
    std::string style;
    Split split = Split::Train;
};

// All clips of the inputs, sorted by name (then path). Errors name the unreadable input.
Result<std::vector<ClipEntry>> scanInputs(const std::vector<std::filesystem::path>& inputs);

// The clips a split file lists (as writeSplitFile writes it, the file column optional): name -> split
// name ("train", "val", "test"). Errors name the file and line.
Result<std::map<std::string, std::string>> readSplitFile(const std::filesystem::path& file);

// One clip file with the labels of its Bandai-Namco JSON file and cfg folder, when it has them.
Result<ClipEntry> describeClip(const std::filesystem::path& file);

// Writes "name,split,source,content,style,file" lines, one per clip, for review.
Status writeSplitFile(const std::vector<ClipEntry>& clips, const std::filesystem::path& file);

struct FeatureClip {
    const ClipEntry* entry = nullptr;
    bool mirrored = false;
    int rows = 0;
    std::vector<float> data; // rows x kFeatureDim
    Placement placement;
};

// Features of one clip, read from `cacheDir` when a cache file for the same path, size, mtime and
// feature version exists, otherwise computed and written there. An empty cacheDir disables caching.
Result<FeatureClip> loadFeatures(const ClipEntry& entry, const std::filesystem::path& cacheDir);

struct Normalisation {
    std::vector<float> mean; // kFeatureDim
    std::vector<float> std; // kFeatureDim, one averaged value per group (section 1.6)
};
// Per-channel mean; std with ddof 0, replaced by its average over each of the seven groups.
Normalisation computeNormalisation(const std::vector<const FeatureClip*>& clips);

struct LengthStats {
    int clips = 0;
    double min = 0, p10 = 0, median = 0, p90 = 0, max = 0;
    long long totalFrames = 0;
};
LengthStats lengthStats(std::vector<int> frames);

// Scan + features of every clip. Clips that cannot be read or have too few frames are skipped and
// listed in `skipped` ("file: reason"). features[i].entry points into entries (do not copy the
// struct; moving is fine).
struct LoadedDataset {
    std::vector<ClipEntry> entries;
    std::vector<FeatureClip> features;
    std::vector<std::string> skipped;
};
Result<LoadedDataset> loadDataset(
    const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& cacheDir);

// $MS_CACHE_DIR, else $XDG_CACHE_HOME/motionstyle/features, else ~/.cache/motionstyle/features.
std::filesystem::path defaultCacheDir();

} // namespace ms::model
