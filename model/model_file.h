#pragma once
// The versioned model file (".msm"), torch-free so that it can be read, written and tested anywhere.
//
// Layout (little-endian):
//   "MSMODEL\0"            8 bytes magic
//   u32 formatVersion      kModelFormatVersion; other versions are refused with a clear error
//   u64 headerBytes        then that many bytes of UTF-8 "key value" lines (sizes, skeleton, labels,
//                          training record); values run to the end of the line
//   u32 tensorCount        then per tensor: u32 nameLength, name, u8 dtype (0 float32, 1 float16,
//                          2 int8), u32 rank, rank x i64 dims, the values (int8: first one float32
//                          scale per slice of the first dimension, then the int8 values)
//   u32 crc32              of every byte before it: a damaged or truncated file is detected
// The normalisation mean/std (260 each) are stored as the tensors "norm.mean" and "norm.std".

#include "model/features.h"

#include "io/error.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ms::model {

inline constexpr std::uint32_t kModelFormatVersion = 1;

struct NamedTensor {
    std::string name;
    std::vector<std::int64_t> shape;
    std::vector<float> values; // always float32 in memory
    bool storeHalf = false; // write as float16
    // Write as int8 with one float32 scale per slice of the first dimension (max |value| / 127):
    // a quarter of float32's size, for models that only need to be close (ablation baselines).
    bool storeInt8 = false;
};

struct ModelFile {
    std::uint32_t formatVersion = kModelFormatVersion;
    std::map<std::string, std::string> header; // kind, sizes, training record ...
    ModelSkeleton skeleton = bandaiSkeleton();
    std::vector<std::string> contentLabels, styleLabels;
    std::vector<NamedTensor> tensors;

    const NamedTensor* find(const std::string& name) const;
    std::string get(const std::string& key, const std::string& fallback = {}) const;
    int getInt(const std::string& key, int fallback = 0) const;
    double getDouble(const std::string& key, double fallback = 0) const;
};

// Writes atomically (temporary file renamed into place).
Status saveModelFile(const ModelFile& model, const std::filesystem::path& file);
// Checks magic, version, structure and checksum; errors name the file and say what is wrong.
Result<ModelFile> loadModelFile(const std::filesystem::path& file);
// The header alone (sizes, skeleton, labels, training record; no tensors), read without the rest of
// the file: for what a model was trained with. The checksum, which covers the whole file, is not checked.
Result<ModelFile> loadModelHeader(const std::filesystem::path& file);
// The same on bytes in memory (for tests).
std::string encodeModelFile(const ModelFile& model);
Result<ModelFile> decodeModelFile(const std::string& bytes, const std::filesystem::path& name);

std::uint32_t crc32(const void* data, std::size_t size);

} // namespace ms::model
