#pragma once
// Comparing the trained weights of two model files, and training interrupted and resumed, for the
// model suites.

#include "model/model_file.h"

#include <QTest>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace ms::test {

// max |a - b| over the weight tensors of two model files of the same networks (`diff`), and max |a|
// (`scale`); false when the files do not load or hold other tensors.
inline bool weightDifference(
    const std::filesystem::path& a, const std::filesystem::path& b, double& diff, double& scale)
{
    Result<model::ModelFile> fa = model::loadModelFile(a), fb = model::loadModelFile(b);
    if (!fa || !fb || fa->tensors.size() != fb->tensors.size())
        return false;
    diff = scale = 0;
    for (std::size_t i = 0; i < fa->tensors.size(); ++i) {
        const model::NamedTensor &ta = fa->tensors[i], &tb = fb->tensors[i];
        if (ta.name != tb.name || ta.values.size() != tb.values.size())
            return false;
        if (ta.name.rfind("norm.", 0) == 0) // the data's statistics, not trained
            continue;
        for (std::size_t k = 0; k < ta.values.size(); ++k) {
            diff = std::max(diff, double(std::abs(ta.values[k] - tb.values[k])));
            scale = std::max(scale, double(std::abs(ta.values[k])));
        }
    }
    return true;
}

// A training run of o.steps steps into DIR/whole.msm, and the same run into DIR/parts.msm
// interrupted once its progress line "step `stopStep`/N" is logged (the loop stops before the next
// step and writes its checkpoint) and resumed from that checkpoint. `train(options, log)` runs one
// (train, trainStylizer, trainClassifier). What the two ends are compared by:
template <typename Report> struct ResumeTrial {
    std::string error; // empty when all three runs succeeded
    Report whole, interrupted, resumed;
    bool stopLogged = false, resumeLogged = false; // "stopping at step S (interrupted)", "resumed ... at step S"
    // max |a - b| over the trained weights: of the two checkpoints at the end, of the two best models,
    // and of the whole run's end against the checkpoint of the interrupt (how far the resumed steps
    // moved the weights); `scale` max |w|.
    double lastDiff = -1, bestDiff = -1, moved = -1, scale = 0;
};

template <typename Options, typename Train>
auto interruptAndResume(Options o, const std::filesystem::path& dir, int stopStep, Train train)
{
    using Report = std::decay_t<decltype(*train(o, std::function<void(const std::string&)>()))>;
    ResumeTrial<Report> t;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto run = [&](Report& into, const std::function<void(const std::string&)>& log) {
        auto r = train(o, log);
        if (!r)
            t.error = r.error().message;
        else
            into = *r;
        return bool(r);
    };
    o.out = dir / "whole.msm";
    if (!run(t.whole, [](const std::string&) {}))
        return t;

    std::atomic<bool> stop { false };
    const std::string stopLine = "step " + std::to_string(stopStep) + "/" + std::to_string(o.steps);
    const std::string at = "at step " + std::to_string(stopStep);
    o.out = dir / "parts.msm";
    o.stop = &stop;
    if (!run(t.interrupted, [&](const std::string& l) {
            stop = stop || l.rfind(stopLine, 0) == 0;
            t.stopLogged |= l.find("stopping " + at + " (interrupted)") != std::string::npos;
        }))
        return t;
    std::filesystem::copy_file(dir / "parts.msm.last.msm", dir / "interrupted.msm");
    o.stop = nullptr;
    o.resume = true;
    if (!run(t.resumed, [&](const std::string& l) {
            t.resumeLogged |= l.rfind("resumed from", 0) == 0 && l.find(at) != std::string::npos;
        }))
        return t;
    if (!weightDifference(dir / "whole.msm.last.msm", dir / "parts.msm.last.msm", t.lastDiff, t.scale)
        || !weightDifference(dir / "whole.msm", dir / "parts.msm", t.bestDiff, t.scale)
        || !weightDifference(dir / "whole.msm.last.msm", dir / "interrupted.msm", t.moved, t.scale))
        t.error = "the model files of the runs do not compare";
    return t;
}

// The checks every kind's interrupted run must pass: it stopped where told and resumed there, ended
// at the same step count, with the same best step and best loss and the same weights (within 1e-6
// of the largest), where the resumed steps moved the weights by more than 1e-3 of it.
#define MS_VERIFY_RESUMED_EXACTLY(trial, stopStep)                                                                     \
    do {                                                                                                               \
        const auto& t_ = (trial);                                                                                      \
        QVERIFY2(t_.error.empty(), t_.error.c_str());                                                                  \
        QCOMPARE(t_.interrupted.steps, (stopStep));                                                                    \
        QVERIFY(t_.stopLogged&& t_.resumeLogged);                                                                      \
        QCOMPARE(t_.resumed.steps, t_.whole.steps);                                                                    \
        QCOMPARE(t_.resumed.bestStep, t_.whole.bestStep);                                                              \
        QCOMPARE(t_.resumed.bestValLoss, t_.whole.bestValLoss);                                                        \
        QVERIFY2(t_.lastDiff <= 1e-6 * t_.scale,                                                                       \
            qPrintable(QString("the last weights differ by %1 (max |w| %2)").arg(t_.lastDiff).arg(t_.scale)));         \
        QVERIFY2(                                                                                                      \
            t_.bestDiff <= 1e-6 * t_.scale, qPrintable(QString("the best models differ by %1").arg(t_.bestDiff)));     \
        QVERIFY2(t_.moved > 1e-3 * t_.scale,                                                                           \
            qPrintable(QString("the resumed steps moved the weights by %1 only").arg(t_.moved)));                      \
    } while (false)

} // namespace ms::test
