#pragma once
// The dataset pipeline (no torch): find clips and labels, cache features, split, normalise.
//
// Inputs are folders of BVH files (searched recursively) or manifests:
// - Bandai-Namco layout: X.bvh with X.json {"content": i, "style": j}, the indices 0-based into
//   cfg/content_label.txt and cfg/style_label.txt found in the folder or a parent of it. Clips copied
//   without that cfg folder are named from the label lists of the shipped supervised stylizer, which
//   was trained on one data set (datasetLabels()): an index names labels[i] only when the clip's file
//   name, "<data set>_<action>_<style>_<take>", is of that data set and says the same name, as the
//   model's lists are in name order and need not be the cfg's order. A label that cannot be named so
//   stays empty, with the reason in ClipEntry::noStyleLabel;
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
    std::string noStyleLabel; // why `style` is empty ("no label file", "style 9 is not one of ..."); else empty
    Split split = Split::Train;
};

// The label names of one Bandai-Namco data set, in name order, as a model trained on it lists them.
struct DatasetLabels {
    std::string source; // "dataset-2"
    std::vector<std::string> contents, styles;
};
// Those of the shipped supervised stylizer (modelDirectory(), its header's train.sources and labels),
// read once; empty when it cannot be read or was trained on more than one data set.
const std::vector<DatasetLabels>& datasetLabels();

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
