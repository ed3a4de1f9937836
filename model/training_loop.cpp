// The one training loop (model/training_loop.h).

#include "model/training_loop.h"

#include "model/networks_impl.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <mutex>
#include <sstream>

namespace ms::model::detail {

namespace {

// "loss 0.01234  rec 0.00987": the values of a progress or validation line.
std::string formatValues(const std::vector<std::string>& names, const std::vector<double>& values)
{
    std::string s;
    for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.5f", i ? "  " : "", names[i].c_str(), values[i]);
        s += buf;
    }
    return s;
}

// Why a run stops before its last step: the caller's interrupt flag or the wall-time limit; nullptr
// to go on.
const char* stopReason(const LoopSettings& s, double elapsedSeconds)
{
    if (s.stop && s.stop->load())
        return "interrupted";
    if (s.maxMinutes > 0 && elapsedSeconds > s.maxMinutes * 60.0)
        return "time limit";
    return nullptr;
}

// Torch's CPU generator (initial weights, noise, dropout): its state goes into the checkpoint so that
// a resumed run draws what the uninterrupted run would have drawn.
const char* const kTorchGeneratorKey = "torch_generator";

torch::Tensor torchGeneratorState()
{
    at::Generator g = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(g.mutex());
    return g.get_state();
}

void setTorchGeneratorState(const torch::Tensor& state)
{
    at::Generator g = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(g.mutex());
    g.set_state(state);
}

// A value the checkpoint keeps to the last bit (a resumed run compares its validation with it).
std::string exactNumber(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

double since(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Adds the seconds of its scope to one phase of the profile.
class PhaseTimer
{
public:
    explicit PhaseTimer(double& phase)
        : m_phase(phase)
    { }
    ~PhaseTimer() { m_phase += since(m_start); }
    PhaseTimer(const PhaseTimer&) = delete;
    PhaseTimer& operator=(const PhaseTimer&) = delete;

private:
    double& m_phase;
    std::chrono::steady_clock::time_point m_start = std::chrono::steady_clock::now();
};

// "time per step over 40 steps: batch 1.2 ms, forward 10.3 ms, ...; validation 120 ms a pass (2)".
std::string formatProfile(const StepProfile& p)
{
    const double n = std::max(1, p.steps);
    char buf[384];
    std::snprintf(buf, sizeof buf,
        "time per step over %d steps: batch %.1f ms, forward %.1f ms, backward %.1f ms, allreduce %.1f ms, "
        "optimiser %.1f ms; validation %.0f ms a pass (%d), files %.0f ms a write (%d); CPU %.0f%% of the wall time",
        p.steps, 1e3 * p.batch / n, 1e3 * p.forward / n, 1e3 * p.backward / n, 1e3 * p.allreduce / n,
        1e3 * p.optimizer / n, p.validations ? 1e3 * p.validation / p.validations : 0.0, p.validations,
        p.writes ? 1e3 * p.files / p.writes : 0.0, p.writes, p.wall > 0 ? 100 * p.cpu / p.wall : 0.0);
    return buf;
}

} // namespace

void recordTrainingSet(ModelFile& f, const TrainingSet& data)
{
    std::string sources;
    for (std::size_t i = 0; i < data.sources.size(); ++i)
        sources += (i ? "|" : "") + data.sources[i];
    f.header["train.sources"] = sources;
    f.header["train.split_file"] = std::filesystem::path(data.splitFile).filename().string(); // no machine paths
    f.header["train.split_rule"] = "fnv1a64(stem) % 100: 0-79 train, 80-89 val, 90-99 test";
    f.header["train.clips_train"] = std::to_string(data.train.size());
    f.header["train.clips_val"] = std::to_string(data.val.size());
}

TrainingLoop::TrainingLoop(
    LoopSettings settings, torch::optim::Optimizer& optimizer, std::vector<torch::Tensor> parameters, LogFn log)
    : m_s(std::move(settings))
    , m_optimizer(optimizer)
    , m_parameters(std::move(parameters))
    , m_log(std::move(log))
    , m_rng(m_s.seed)
    , m_lastPath(m_s.out.string() + ".last.msm")
    , m_optPath(m_s.out.string() + ".opt.pt")
    , m_best(std::max<std::size_t>(1, m_s.bestKeys.size()), 0.0)
{
    m_best[0] = std::numeric_limits<double>::infinity();
}

Status TrainingLoop::start(const std::function<Status(const ModelFile& checkpoint)>& restore)
{
    if (m_s.resume) {
        Result<ModelFile> last = loadModelFile(m_lastPath);
        if (!last)
            return last.error();
        if (Status st = restore(*last); !st)
            return st;
        if (!std::filesystem::exists(m_optPath))
            return makeError(Error::Kind::Usage,
                "the optimiser's state is missing beside the checkpoint " + m_lastPath.string(), m_optPath);
        torch::serialize::InputArchive archive;
        archive.load_from(m_optPath.string());
        m_optimizer.load(archive);
        torch::Tensor generator;
        if (archive.try_read(kTorchGeneratorKey, generator, true))
            m_torchGenerator = generator;
        m_step = last->getInt("train.steps");
        m_bestStep = last->getInt("train.best_step");
        for (std::size_t i = 0; i < m_s.bestKeys.size(); ++i)
            m_best[i] = last->getDouble(m_s.bestKeys[i], m_best[i]);
        m_previousSeconds = last->getDouble("train.seconds_total");
        std::istringstream rs(last->get("train.rng"));
        rs >> m_rng;
        if (!m_torchGenerator.defined()) // a checkpoint without torch's generator: a fresh seed per resume point
            torch::manual_seed(m_s.seed + std::uint64_t(m_step));
        m_log("resumed from " + m_lastPath.string() + " at step " + std::to_string(m_step) + " (best val "
            + std::to_string(m_best[0]) + " at step " + std::to_string(m_bestStep) + ")");
    }
    if (m_s.group) // every rank steps from rank 0's weights (a resumed run's are the same file's anyway)
        broadcastFromRank0(*m_s.group, m_parameters);
    return Ok {};
}

void TrainingLoop::writeRecord(ModelFile& f, const ModelParts& parts, int atStep, double seconds, bool checkpoint) const
{
    parts.record(f, m_s.storeHalf && !checkpoint);
    f.header["train.batch"] = std::to_string(m_s.batch);
    f.header["train.lr"] = std::to_string(m_s.learningRate);
    f.header["train.seed"] = std::to_string(m_s.seed);
    f.header["train.precision"] = m_s.bf16 ? "bf16-autocast" : "fp32";
    f.header["train.threads"] = std::to_string(at::get_num_threads());
    f.header["train.ranks"] = std::to_string(m_s.share.world);
    f.header["train.steps"] = std::to_string(atStep);
    f.header["train.best_step"] = std::to_string(m_bestStep);
    for (std::size_t i = 0; i < m_s.bestKeys.size(); ++i)
        f.header[m_s.bestKeys[i]] = checkpoint ? exactNumber(m_best[i]) : std::to_string(m_best[i]);
    f.header["train.seconds_total"] = std::to_string(seconds);
}

Status TrainingLoop::checkpoint(const ModelParts& parts, int atStep, double seconds)
{
    if (!m_s.share.leader)
        return Ok {};
    ModelFile last;
    writeRecord(last, parts, atStep, seconds, true);
    std::ostringstream rs;
    rs << m_rng;
    last.header["train.rng"] = rs.str();
    if (Status st = saveModelFile(last, m_lastPath); !st)
        return st;
    torch::serialize::OutputArchive archive;
    m_optimizer.save(archive);
    archive.write(kTorchGeneratorKey, torchGeneratorState(), true);
    archive.save_to(m_optPath.string());
    return Ok {};
}

Status TrainingLoop::saveBest(const ModelParts& parts, double seconds)
{
    if (!m_s.share.leader)
        return Ok {};
    ModelFile best;
    writeRecord(best, parts, m_step, seconds, false);
    return saveModelFile(best, m_s.out);
}

Result<LoopReport> TrainingLoop::run(const ModelParts& parts)
{
    ProcessGroup* const group = m_s.group;
    const int world = m_s.share.world;
    if (m_torchGenerator.defined()) // the draws of the resumed steps are those of the uninterrupted run
        setTorchGeneratorState(m_torchGenerator);

    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpuStart = std::clock();
    auto elapsed = [&] { return since(start); };
    auto stopNow = [&] { return stopReason(m_s, elapsed()); };
    LoopReport report;
    StepProfile& profile = report.profile;
    auto save = [&](auto&& write) -> Status {
        const PhaseTimer timer(profile.files);
        ++profile.writes;
        return write();
    };

    auto validate = [&]() -> std::vector<double> {
        torch::NoGradGuard guard;
        parts.setTraining(false);
        std::vector<double> sums(parts.validationSums, 0.0);
        for (std::size_t i = std::size_t(group ? group->rank() : 0); i < parts.validationBatches;
             i += std::size_t(world)) {
            const std::vector<double> s = parts.scoreValidationBatch(i);
            for (std::size_t k = 0; k < sums.size(); ++k)
                sums[k] += s[k];
        }
        if (group)
            group->allreduceSum(sums);
        parts.setTraining(true);
        return parts.validationValues(sums);
    };

    if (parts.validationBatches == 0)
        m_log("no validation data: the weights of the last step are the result");
    parts.setTraining(true);
    auto lastLog = start;
    int lastLogStep = m_step;
    std::vector<double> interval(parts.stepNames.size(), 0.0);
    int intervalCount = 0;
    const BatchShardScope shardScope({ group ? group->rank() : 0, world });
    bool groupStops = false; // agreed by the ranks in the last step's allreduce
    while (m_step < m_s.steps) {
        const char* why = stopNow();
        if (group ? groupStops : why != nullptr) {
            m_log("stopping at step " + std::to_string(m_step) + " (" + (why ? why : "another rank stopped") + ")");
            break;
        }
        {
            const PhaseTimer timer(profile.batch);
            parts.nextBatch(m_rng);
        }
        StepLoss l = [&] {
            const PhaseTimer timer(profile.forward);
            return parts.forward(m_rng);
        }();
        {
            const PhaseTimer timer(profile.backward);
            m_optimizer.zero_grad();
            l.loss.backward();
        }
        std::vector<double>& v = l.values;
        if (group) {
            const PhaseTimer timer(profile.allreduce);
            v.push_back(stopNow() ? 1.0 : 0.0);
            averageGradients(*group, m_parameters, v);
            groupStops = v.back() > 0;
            v.pop_back();
        }
        {
            const PhaseTimer timer(profile.optimizer);
            parts.clipGradients();
            m_optimizer.step();
        }
        ++m_step;
        ++profile.steps;
        if (!std::isfinite(v[0]))
            return makeError(Error::Kind::Model,
                "the training loss became " + std::to_string(v[0]) + " at step " + std::to_string(m_step));
        for (std::size_t k = 0; k < interval.size(); ++k)
            interval[k] += v[k];
        ++intervalCount;
        report.lastStep = v;

        if (m_step % m_s.logEvery == 0 || m_step == m_s.steps) {
            std::vector<double> mean(interval.size());
            for (std::size_t k = 0; k < interval.size(); ++k)
                mean[k] = interval[k] / intervalCount;
            if (report.firstInterval.empty())
                report.firstInterval = mean;
            report.lastInterval = mean;
            const auto now = std::chrono::steady_clock::now();
            const double dt = std::chrono::duration<double>(now - lastLog).count();
            const double rate = dt > 0 ? (m_step - lastLogStep) / dt : 0;
            char buf[192];
            std::snprintf(buf, sizeof buf, "  %.2f steps/s  elapsed %s  ETA %s%s", rate,
                formatDuration(m_previousSeconds + elapsed()).c_str(),
                formatDuration(rate > 0 ? (m_s.steps - m_step) / rate : -1).c_str(),
                collectiveNote(group, m_step - lastLogStep).c_str());
            m_log("step " + std::to_string(m_step) + "/" + std::to_string(m_s.steps) + "  "
                + formatValues(parts.stepNames, mean) + buf);
            lastLog = now;
            lastLogStep = m_step;
            std::fill(interval.begin(), interval.end(), 0.0);
            intervalCount = 0;
        }
        if ((m_step % m_s.validateEvery == 0 || m_step == m_s.steps) && parts.validationBatches > 0) {
            const std::vector<double> val = [&] {
                const PhaseTimer timer(profile.validation);
                return validate();
            }();
            ++profile.validations;
            std::string line
                = "validation at step " + std::to_string(m_step) + ": " + formatValues(parts.validationNames, val);
            if (std::isfinite(val[0]) && val[0] < m_best[0]) {
                std::copy(
                    val.begin(), val.begin() + std::ptrdiff_t(std::min(val.size(), m_best.size())), m_best.begin());
                m_bestStep = m_step;
                if (Status st = save([&] { return saveBest(parts, m_previousSeconds + elapsed()); }); !st)
                    return st.error();
                line += " (best, saved " + m_s.out.string() + ")";
            } else {
                line += " (best " + formatValues({ parts.validationNames[0] }, m_best) + " at step "
                    + std::to_string(m_bestStep) + ")";
            }
            m_log(line);
        }
        if (m_step % m_s.validateEvery == 0)
            if (Status st = save([&] { return checkpoint(parts, m_step, m_previousSeconds + elapsed()); }); !st)
                return st.error();
    }
    if (Status st = save([&] { return checkpoint(parts, m_step, m_previousSeconds + elapsed()); }); !st)
        return st.error();
    if (m_bestStep == 0) // no validation happened (no validation data or a very short run)
        if (Status st = save([&] { return saveBest(parts, m_previousSeconds + elapsed()); }); !st)
            return st.error();
    if (group) // the other ranks end when rank 0's files are written
        group->barrier();
    profile.wall = elapsed();
    profile.cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    m_log(formatProfile(profile));
    report.steps = m_step;
    report.bestStep = m_bestStep;
    report.best = m_best;
    report.seconds = elapsed();
    report.totalSeconds = m_previousSeconds + report.seconds;
    return report;
}

} // namespace ms::model::detail
