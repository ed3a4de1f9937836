#pragma once
// Internal: the one training loop of every network (autoencoder and regressor, stylizer,
// classifier). A model brings its parts (one step on a batch, validation batches, what its file
// records); the loop owns the rest: step counting and the stop reasons, the progress and validation
// lines, keeping the best model by validation loss, the checkpoint (OUT.last.msm, OUT.opt.pt) and
// --resume, the data-parallel collectives and the time each phase of a step takes. Torch inside:
// included only by model/*.cpp.

#include "model/distributed_impl.h"
#include "model/model_file.h"
#include "model/motion_model.h"

#include <torch/torch.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace ms::model::detail {

// What the loop is told by the caller's options (settingsOf reads any of the training option structs).
struct LoopSettings {
    int steps = 0; // the last step (a resumed run goes on from its checkpoint's)
    int validateEvery = 1; // validate, keep the best and write the checkpoint every this many steps
    int logEvery = 1; // a progress line every this many steps
    unsigned long long seed = 1;
    bool resume = false;
    double maxMinutes = 0; // stop (with a checkpoint) after this wall time; 0 = no limit
    const std::atomic<bool>* stop = nullptr; // polled every step
    std::filesystem::path out; // the best model; OUT.last.msm and OUT.opt.pt hold the resume state
    int batch = 0; // the global batch (recorded)
    double learningRate = 0; // recorded
    bool bf16 = false; // recorded
    bool storeHalf = false; // MODEL's weights as float16 (the checkpoint's stay float32, to resume exactly)
    ProcessGroup* group = nullptr; // data-parallel training; null: one process
    RankShare share; // this rank's part of every batch
    // Header keys of the best model's validation values, written to every file and read back on
    // --resume: the first is the selection loss ("train.best_val"), further ones the following values.
    std::vector<std::string> bestKeys { "train.best_val" };
};

template <typename Options> LoopSettings settingsOf(const Options& o, const RankShare& share)
{
    LoopSettings s;
    s.steps = o.steps;
    s.validateEvery = o.validateEvery;
    s.logEvery = o.logEvery;
    s.seed = o.seed;
    s.resume = o.resume;
    s.maxMinutes = o.maxMinutes;
    s.stop = o.stop;
    s.out = o.out;
    s.batch = o.batch;
    s.learningRate = o.learningRate;
    s.bf16 = o.bf16;
    s.storeHalf = o.storeHalf;
    s.group = o.group.get();
    s.share = share;
    return s;
}

// One training step's forward pass: the loss to differentiate and the values for the log (the
// model's stepNames, the loss first), on this rank's slice of the batch.
struct StepLoss {
    torch::Tensor loss;
    std::vector<double> values;
};

// A model's part of the loop.
struct ModelParts {
    // Draws the next global batch with `rng` (in full on every rank, so the generators stay in step)
    // and keeps this rank's slice of it, ready for `forward`.
    std::function<void(std::mt19937_64& rng)> nextBatch;
    // The forward pass on the batch nextBatch drew; `rng` for what the loss itself draws (the
    // regressor's input noise).
    std::function<StepLoss(std::mt19937_64& rng)> forward;
    std::vector<std::string> stepNames; // e.g. { "loss", "rec" }
    // After the gradients are averaged over the ranks, before the optimiser's step.
    std::function<void()> clipGradients;
    // Validation on a fixed set of batches: 0 batches, no validation data (then the last weights are
    // the result). Rank r scores batches r, r + W, ...; each batch's sums are added up over the
    // batches and ranks and validationValues turns the totals into the values (validationNames; the
    // first is the loss the best model is chosen by).
    std::size_t validationBatches = 0;
    std::size_t validationSums = 0; // how many sums a batch's score holds
    std::function<std::vector<double>(std::size_t batch)> scoreValidationBatch;
    std::function<std::vector<double>(const std::vector<double>& sums)> validationValues;
    std::vector<std::string> validationNames;
    std::function<void(bool training)> setTraining; // dropout and the like on or off
    // Writes the weights (float16 when `storeHalf`) and the model's own header keys (the loop adds
    // the training record).
    std::function<void(ModelFile& file, bool storeHalf)> record;
};

struct LoopReport {
    int steps = 0; // total, including earlier runs when resumed
    int bestStep = 0; // 0: no validation happened
    std::vector<double> best; // the best's validation values (validationNames)
    std::vector<double> lastStep; // the values of the last step (stepNames)
    std::vector<double> firstInterval, lastInterval; // means over the first and the last progress line's steps
    double seconds = 0; // this run
    double totalSeconds = 0; // all runs
    StepProfile profile; // this run's
};

// The loop's part of a model's report (TrainReport, StylizerTrainReport, ClassifierTrainReport).
template <typename Report> void fillReport(Report& r, const LoopReport& l)
{
    r.steps = l.steps;
    r.bestStep = l.bestStep;
    r.bestValLoss = l.best[0];
    r.seconds = l.seconds;
    r.totalSeconds = l.totalSeconds;
    r.profile = l.profile;
}

class TrainingLoop
{
public:
    // `parameters`: what the optimiser trains (broadcast from rank 0 and averaged over the ranks).
    TrainingLoop(
        LoopSettings settings, torch::optim::Optimizer& optimizer, std::vector<torch::Tensor> parameters, LogFn log);

    // With --resume: reads OUT.last.msm, lets `restore` check that it is this model and copy its
    // weights, then restores the optimiser, the step count, the best, the time so far and the batch
    // generator (torch's generator is restored when run() starts, so that whatever the model draws
    // from it between start() and run() does not shift the steps' draws). Then every rank takes rank
    // 0's weights. Call once, before run().
    Status start(const std::function<Status(const ModelFile& checkpoint)>& restore);

    // The generator of the batches (seeded with the seed; restored on resume).
    std::mt19937_64& rng() { return m_rng; }

    // Trains up to the last step or a stop reason; writes the files (rank 0) and waits for the ranks.
    Result<LoopReport> run(const ModelParts& parts);

private:
    // The training record; `checkpoint`: float32 weights and the best values to the last bit.
    void writeRecord(ModelFile& f, const ModelParts& parts, int atStep, double seconds, bool checkpoint) const;
    Status checkpoint(const ModelParts& parts, int atStep, double seconds); // rank 0
    Status saveBest(const ModelParts& parts, double seconds); // MODEL at this step (rank 0)

    LoopSettings m_s;
    torch::optim::Optimizer& m_optimizer;
    std::vector<torch::Tensor> m_parameters;
    LogFn m_log;
    std::mt19937_64 m_rng;
    std::filesystem::path m_lastPath, m_optPath;
    int m_step = 0;
    int m_bestStep = 0;
    std::vector<double> m_best; // bestKeys' values; the selection loss starts at infinity
    double m_previousSeconds = 0;
    torch::Tensor m_torchGenerator; // the checkpoint's state of torch's CPU generator (undefined: none)
};

// The header keys every model records of its training data (sources, split, clip counts).
void recordTrainingSet(ModelFile& f, const TrainingSet& data);

} // namespace ms::model::detail
