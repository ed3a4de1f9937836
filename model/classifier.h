#pragma once
// The style and content classifiers of the evaluation (the judges of style and content accuracy and
// the feature extractors of FID). No torch here: the network lives in model/classifier.cpp.
//
// One convolutional network for both targets (the reference uses this conv net for style and a GRU
// for content; a conv net with global average pooling reads any length just as well):
//   normalised features [0, 256) (no contacts) -> 4 x [Conv1d k3 stride 2, reflection padding 1,
//   LeakyReLU 0.2] -> global average pool over time -> dense (the embedding, L2-normalised: the FID
//   feature) -> Linear without bias -> logits, one per label.
// Each classifier has its own normalisation (mean / std of the training split, mirrors included) and
// its labels, stored in its model file (net.kind "classifier", classifier.target "style"/"content").

#include "model/dataset.h"
#include "model/model_file.h"
#include "model/motion_model.h"

#include "io/error.h"

#include <Eigen/Core>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace ms::model {

enum class ClassifierTarget { Style, Content };
const char* toString(ClassifierTarget t); // "style", "content"

inline constexpr const char* kStyleClassifierFile = "classifier-style.msm";
inline constexpr const char* kContentClassifierFile = "classifier-content.msm";
// Fewest feature rows a clip must have (four stride-2 layers).
inline constexpr int kMinClassifierRows = 16;

struct ClassifierSizes {
    std::vector<int> widths { 256, 256, 256, 256 }; // the four conv layers
    int embedding = 0; // 0: 512 for style (the reference's), 256 for content
};

struct ClassifierTrainOptions {
    ClassifierTarget target = ClassifierTarget::Style;
    ClassifierSizes sizes;
    int steps = 4000;
    int batch = 32;
    double learningRate = 2e-4;
    int minWindow = 32, maxWindow = 160; // crop lengths (rows), drawn uniformly, multiples of 8
    int validateEvery = 250;
    int logEvery = 50;
    unsigned long long seed = 1;
    int threads = 2;
    bool bf16 = false;
    bool resume = false;
    double maxMinutes = 0; // stop (with a checkpoint) after this wall time; 0 = no limit
    bool storeHalf = true; // weights as float16 in the file
    double dropout = 0.2;
    double gradClip = 0.5;
    std::filesystem::path out; // best model by validation loss; OUT.last.msm / OUT.opt.pt: resume state
    const std::atomic<bool>* stop = nullptr;
    // Data-parallel training (model/distributed.h): `batch` is the global batch, each rank trains on
    // batch / world items of it; only rank 0 writes files. Null: one process.
    std::shared_ptr<ProcessGroup> group;
};

struct ClassifierTrainReport {
    int steps = 0; // total, including earlier runs when resumed
    int bestStep = 0;
    double bestValLoss = 0;
    double bestValAccuracy = 0;
    double seconds = 0; // this run
    double totalSeconds = 0; // all runs
    long long parameters = 0;
    StepProfile profile; // this run's
};

// Trains on data.train (mirrors included) and selects on data.val. Labels: data.styleLabels or
// data.contentLabels (by target; derived from the clips when empty); every clip needs its label.
// Normalisation: data.norm when set, else computed from data.train.
Result<ClassifierTrainReport> trainClassifier(
    const TrainingSet& data, const ClassifierTrainOptions& options, const LogFn& log);

struct ClassifierOutput {
    std::vector<int> predicted; // argmax per clip
    Eigen::MatrixXf probabilities; // N x classes (softmax)
    Eigen::MatrixXf embeddings; // N x embeddingSize(), L2-normalised: the FID feature
};

class MotionClassifier
{
public:
    static Result<MotionClassifier> load(const std::filesystem::path& file, int threads = 2);
    // The shipped classifier of `t` in modelDirectory() (model/stylizer.h) or `folder`.
    static Result<MotionClassifier> loadShipped(
        ClassifierTarget t, int threads = 2, const std::filesystem::path& folder = {});
    // Random weights (tests).
    static MotionClassifier create(ClassifierTarget t, const std::vector<std::string>& labels,
        const ClassifierSizes& sizes = {}, unsigned long long seed = 1);

    MotionClassifier(MotionClassifier&&) noexcept;
    MotionClassifier& operator=(MotionClassifier&&) noexcept;
    ~MotionClassifier();

    ClassifierTarget target() const;
    const std::vector<std::string>& labels() const;
    int embeddingSize() const;
    long long parameterCount() const;
    const ModelFile& file() const; // header, labels (weights not kept here)
    int labelIndex(const std::string& name) const; // -1 if unknown

    // Raw (unnormalised) feature rows as in PoseFeatures::rows / FeatureClip::data: clips[i] points at
    // rowCounts[i] x 260 floats, at least kMinClassifierRows rows, any length. Clips of equal length
    // are batched together; the classifier's own normalisation is applied inside.
    Result<ClassifierOutput> classify(const std::vector<const float*>& clips, const std::vector<int>& rowCounts) const;

    // The model as a file with its weights (float32 unless storeHalf).
    ModelFile toFile(bool storeHalf = false) const;

private:
    struct Impl;
    explicit MotionClassifier(std::unique_ptr<Impl>);
    std::unique_ptr<Impl> m_impl;
};

// The label of a clip for a target (ClipEntry::style or ::content; empty when unlabelled).
const std::string& classifierLabel(const ClipEntry& entry, ClassifierTarget t);
// The label of a mirrored copy: "left" and "right" swapped ("wave-left-hand" -> "wave-right-hand")
// when that name is among `labels`, else the label itself (styles and symmetric actions keep theirs).
// The trainer labels FeatureClip::mirrored copies this way.
std::string mirroredLabel(const std::string& label, const std::vector<std::string>& labels);

// Accuracy on labelled clips: whole clips (crop 0) or one random crop of `crop` rows per clip (clips
// shorter than that are used whole), seeded. Clips shorter than kMinClassifierRows are skipped; a clip
// whose label the classifier does not know is an error. Mirrored copies count with mirroredLabel().
struct ClassifierAccuracy {
    int clips = 0;
    int correct = 0;
    int cropped = 0; // clips longer than the crop (the others were used whole)
    double accuracy = 0;
    std::vector<std::vector<int>> confusion; // [true][predicted], labels() order
};
Result<ClassifierAccuracy> measureAccuracy(const MotionClassifier& classifier,
    const std::vector<const FeatureClip*>& clips, int crop = 0, unsigned long long seed = 1);

} // namespace ms::model
