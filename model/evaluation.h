#pragma once
// The stylizer evaluation (`motionstyle evaluate stylizer`), torch-free: the paper's protocol (its
// Tables 2, 3 and 9) on Bandai-Namco clips, judged by our own style and content classifiers.
//
// Per repeat, every test clip of the in-domain data (the sources the supervised stylizer was trained
// on) is a content: a random crop of up to `crop` frames. Its style partner is a crop of a random
// in-domain test clip of another style, and the target label is that clip's style. Each setting
// restyles the content (motion-based: from the partner; label-based: from the target label;
// prior-based: a prior draw, seeded), and each output is scored:
//   style_accuracy     the style classifier's argmax against the target label
//   style_accuracy_kinematic    the same by the second judge (model/kinematic_judge.h: logistic
//                      regression on kinematic statistics, trained on the in-domain training split
//                      when the evaluation starts)
//   style_fid          Frechet distance of style-classifier embeddings: partners vs outputs
//   content_accuracy   the content classifier's argmax against the content's action label
//   content_accuracy_kinematic  the same by the second judge; both content accuracies are also
//                      reported per action (EvaluationRow::perAction)
//   content_fid        Frechet distance of content-classifier embeddings: contents vs outputs
//   geodesic           mean angle (rad) between the local joint rotations of output and content
//   diversity          (label- and prior-based) every `diversityEvery`-th content gets
//                      `diversitySamples` samples; the mean embedding distance of `diversityPairs`
//                      pairs of distinct samples
//   foot_skating_cm_s  mean horizontal speed of a foot in contact (cm/s; model/foot_cleanup.h)
// Each metric is the mean over repeats with a 95% confidence interval (model/metrics.h).
//
// Rows: "real" (the partners scored as outputs; FIDs against a second independent draw: the noise
// floor), "identity" (output = content), the shipped supervised and unsupervised models in their
// settings with the foot clean-up and without it, and the "without latent" ablation (the same
// stylizer trained on pose features) when its model file is present. Clips of other sources are
// contents too (zero shot, styles from the in-domain partners), reported apart; their actions that
// the content classifier does not know get no content accuracy.

#include "model/metrics.h"
#include "model/motion_model.h"

#include <atomic>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ms::model {

// The metric keys, in table order.
inline constexpr const char* kMetricKeys[] = { "style_accuracy", "style_accuracy_kinematic", "style_fid",
    "content_accuracy", "content_accuracy_kinematic", "content_fid", "geodesic", "diversity", "foot_skating_cm_s" };
// The keys reported per action (EvaluationRow::perAction).
inline constexpr const char* kPerActionKeys[] = { "content_accuracy", "content_accuracy_kinematic" };

struct EvaluationOptions {
    std::filesystem::path models; // the model folder (default: modelDirectory())
    // Stylizer files scored in place of the folder's of the same kind (supervised, unsupervised or
    // without latent, read from their headers).
    std::vector<std::filesystem::path> stylizers;
    std::vector<std::filesystem::path> data; // dataset folders
    bool allSplits = false; // every clip, not only the test split (small data sets, tests)
    int repeats = 30;
    unsigned long long seed = 1;
    int crop = 160; // content and partner crops, frames
    int diversityEvery = 10;
    int diversitySamples = 30;
    int diversityPairs = 10;
    int maxContents = 0; // per domain, for quick runs (0: all)
    int threads = 1; // torch threads per call: the calls are small, and spinning OpenMP threads cost more
    int workers = 2; // repeats evaluated at once (one per core)
    const std::atomic<bool>* stop = nullptr;
};

struct EvaluationRow {
    std::string name; // "real", "identity", "ours motion-based supervised", ...
    std::string domain; // "dataset-2 test", "dataset-1 test, zero shot", ...
    std::map<std::string, std::optional<MeanCi>> metrics; // every key of kMetricKeys; nullopt: n/a
    // action -> key of kPerActionKeys -> the accuracy on that action's contents (every action the
    // content classifier knows that the domain's contents have).
    std::map<std::string, std::map<std::string, std::optional<MeanCi>>> perAction;
};

// The second judge of one target: what it was trained on and its accuracy on real test motion.
struct JudgeSummary {
    std::string target; // "style", "content"
    int trainWindows = 0, testWindows = 0;
    double trainAccuracy = 0, testAccuracy = 0;
    int iterations = 0;
    double seconds = 0;
};

struct EvaluationReport {
    std::vector<EvaluationRow> rows;
    int repeats = 0;
    std::map<std::string, int> contents; // per domain
    std::map<std::string, std::string> models; // role -> file name
    std::vector<JudgeSummary> judges; // the kinematic judges, style then content
    double seconds = 0;
};

Result<EvaluationReport> evaluateStylizers(const EvaluationOptions& options, const LogFn& log);

} // namespace ms::model
