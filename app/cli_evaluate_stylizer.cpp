// motionstyle evaluate stylizer: the paper's protocol on our data (model/evaluation.h), as JSON, a
// markdown report and a CSV.

#include "cli.h"
#include "json_writer.h"

#include "model/evaluation.h"

#include "io/file_io.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle evaluate stylizer [--models DIR] [--model STYLIZER]... [--data DIR...] [--repeats N]\n"
      "                                     [--seed N] [--json] [--out results.md] [--csv results.csv]\n"
      "\n"
      "Scores the stylizers with the paper's protocol on the test split: every test clip is a content\n"
      "(a random crop of up to 160 frames), restyled from a random test clip of another style (motion-\n"
      "based), from that clip's style label (label-based), or from the prior (prior-based), and judged\n"
      "by the shipped style and content classifiers. Metrics: style and content accuracy, style and\n"
      "content FID of the classifiers' embeddings, geodesic distance (rad) of the local joint rotations\n"
      "to the content, diversity of samples, foot skating (cm/s), each as the mean and 95% confidence\n"
      "interval over the repeats. Clips of sources the supervised model was not trained on are zero-shot\n"
      "contents, reported apart.\n"
      "\n"
      "  --models DIR      the model folder (default: the shipped models)\n"
      "  --model FILE      a stylizer to score in place of the shipped one of its kind (repeatable)\n"
      "  --data DIR...     dataset folders, e.g. the Bandai-Namco dataset-1 and dataset-2 folders\n"
      "                    (default: $MOTIONSTYLE_DATA, folders separated by ':'; one of the two is needed)\n"
      "  --repeats N       repeats (default 30)\n"
      "  --seed N          seed of the crops, partners and style draws (default 1)\n"
      "  --crop N          crop length in frames (default 160)\n"
      "  --max-contents N  at most N contents per domain (quick runs)\n"
      "  --all-splits      every clip, not only the test split (small data sets)\n"
      "  --threads N       torch threads per worker (default 1: the networks run on one clip at a time)\n"
      "  --jobs N          repeats evaluated at once (default 2, one per core)\n"
      "  --json            print {\"rows\": [...]} on standard output\n"
      "  --out FILE        write the markdown report (docs/results.md is made this way)\n"
      "  --csv FILE        write the rows as CSV\n";

std::atomic<bool> g_stop { false };
extern "C" void onEvaluateSignal(int)
{
    g_stop = true;
}

// The folders MOTIONSTYLE_DATA names. Nothing is compiled in: an installed program cannot know where
// the data of the machine it was built on went.
std::vector<std::string> defaultDataFolders()
{
    std::vector<std::string> out;
    if (const char* env = std::getenv("MOTIONSTYLE_DATA"); env && *env) {
        std::istringstream in(env);
        std::string item;
        while (std::getline(in, item, ':'))
            if (!item.empty())
                out.push_back(item);
    }
    return out;
}

std::string cell(const std::optional<model::MeanCi>& v, int decimals)
{
    if (!v)
        return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, v->mean, decimals, v->ci95);
    return buf;
}

int decimalsOf(const std::string& key)
{
    return key == "foot_skating_cm_s" ? 2 : 3;
}

const model::EvaluationRow* findRow(
    const model::EvaluationReport& r, const std::string& domain, const std::string& name)
{
    for (const model::EvaluationRow& row : r.rows)
        if (row.domain == domain && row.name == name)
            return &row;
    return nullptr;
}

std::optional<double> meanOf(const model::EvaluationRow* row, const std::string& key)
{
    if (!row)
        return std::nullopt;
    const auto it = row->metrics.find(key);
    if (it == row->metrics.end() || !it->second)
        return std::nullopt;
    return it->second->mean;
}

// The two judges of style and content accuracy: the shipped classifiers and the kinematic judge.
struct Judge {
    const char* name;
    const char* suffix; // of the metric keys
};
constexpr Judge kJudges[] = { { "classifier", "" }, { "kinematic judge", "_kinematic" } };

// The stylizer rows with the clean-up (the shipped defaults) that a quality target covers.
constexpr const char* kStyleTargetRows[][2]
    = { { "ours motion-based supervised", "0.95" }, { "ours label-based supervised", "0.93" } };
constexpr const char* kContentTargetRows[] = { "ours motion-based supervised", "ours label-based supervised",
    "ours motion-based unsupervised", "ours prior-based unsupervised" };
constexpr double kContentTarget = 0.90, kPerActionTarget = 0.80;

std::string verdict(double value, double target)
{
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s %.3f", value >= target ? "met by" : "missed by", std::abs(value - target));
    return buf;
}

// The quality targets, checked on the in-domain rows: one line each, saying by how much.
std::vector<std::string> targetLines(const model::EvaluationReport& r, const std::string& domain)
{
    std::vector<std::string> out;
    char buf[400];
    const model::EvaluationRow* real = findRow(r, domain, "real");
    auto ratio = [&](const Judge& judge, const char* rowName, const std::string& key, const char* what, double target) {
        const model::EvaluationRow* row = findRow(r, domain, rowName);
        const std::optional<double> a = meanOf(row, key), b = meanOf(real, key);
        if (!a || !b || *b <= 0)
            return;
        const double q = *a / *b;
        std::snprintf(buf, sizeof buf, "- %s, %s, %s: %.3f against real %.3f, %.3f of real (target %.2f): %s", what,
            judge.name, rowName + 5, *a, *b, q, target, verdict(q, target).c_str());
        out.push_back(buf);
    };
    for (const Judge& judge : kJudges) {
        for (const auto& [rowName, target] : kStyleTargetRows)
            ratio(judge, rowName, std::string("style_accuracy") + judge.suffix, "Style accuracy", std::atof(target));
        for (const char* rowName : kContentTargetRows)
            ratio(judge, rowName, std::string("content_accuracy") + judge.suffix, "Content accuracy", kContentTarget);
    }
    // Every action against real, per judge and row: the worst action and how many miss.
    for (const Judge& judge : kJudges)
        for (const char* rowName : kContentTargetRows) {
            const model::EvaluationRow* row = findRow(r, domain, rowName);
            if (!row || !real)
                continue;
            const std::string key = std::string("content_accuracy") + judge.suffix;
            std::string worst;
            double worstRatio = 1e9;
            int actions = 0, below = 0;
            for (const auto& [action, byKey] : real->perAction) {
                const auto b = byKey.find(key);
                const auto ra = row->perAction.find(action);
                if (b == byKey.end() || !b->second || b->second->mean <= 0 || ra == row->perAction.end())
                    continue;
                const auto a = ra->second.find(key);
                if (a == ra->second.end() || !a->second)
                    continue;
                const double q = a->second->mean / b->second->mean;
                ++actions;
                below += q < kPerActionTarget;
                if (q < worstRatio) {
                    worstRatio = q;
                    worst = action;
                }
            }
            if (!actions)
                continue;
            std::snprintf(buf, sizeof buf,
                "- Every action >= %.2f of real, %s, %s: %d of %d actions below; the worst, %s, at %.3f of real: %s",
                kPerActionTarget, judge.name, rowName + 5, below, actions, worst.c_str(), worstRatio,
                verdict(worstRatio, kPerActionTarget).c_str());
            out.push_back(buf);
        }
    const std::optional<double> own = meanOf(real, "foot_skating_cm_s");
    for (const model::EvaluationRow& row : r.rows) {
        if (row.domain != domain || row.name.rfind("ours", 0) != 0 || row.name.find("no clean-up") != std::string::npos)
            continue;
        const std::optional<double> fs = meanOf(&row, "foot_skating_cm_s");
        if (!fs || !own)
            continue;
        std::snprintf(buf, sizeof buf, "- Foot skating, %s: %.2f cm/s against the contents' own %.2f: %s (%.2fx)",
            row.name.c_str(), *fs, *own, *fs <= *own ? "met" : "missed", *fs / *own);
        out.push_back(buf);
    }
    for (const char* setting : { "motion-based supervised", "label-based supervised" }) {
        const model::EvaluationRow* ours = findRow(r, domain, std::string("ours ") + setting);
        const model::EvaluationRow* plain = findRow(r, domain, std::string("without latent ") + setting);
        if (!ours || !plain)
            continue;
        for (const char* key :
            { "style_accuracy", "style_accuracy_kinematic", "content_accuracy", "content_accuracy_kinematic" }) {
            const std::optional<double> a = meanOf(ours, key), b = meanOf(plain, key);
            if (!a || !b)
                continue;
            std::snprintf(buf, sizeof buf, "- Latent beats without latent, %s, %s: %.3f against %.3f: %s", setting, key,
                *a, *b, *a > *b ? "met" : "missed");
            out.push_back(buf);
        }
    }
    return out;
}

// Content accuracy per action (rows: the domain's rows; columns: the actions), both judges, each cell
// the accuracy as a fraction of the real row's on that action (the real row: its own accuracy).
std::string perActionTable(const model::EvaluationReport& r, const std::string& domain)
{
    const model::EvaluationRow* real = findRow(r, domain, "real");
    if (!real || real->perAction.empty())
        return {};
    std::ostringstream md;
    char buf[64];
    for (const Judge& judge : kJudges) {
        const std::string key = std::string("content_accuracy") + judge.suffix;
        bool any = false;
        for (const auto& [action, byKey] : real->perAction)
            any = any || (byKey.count(key) && byKey.at(key));
        if (!any)
            continue;
        md << "\nContent accuracy per action, " << judge.name
           << " (real: its accuracy; other rows: their accuracy as a fraction of real's):\n\n| row |";
        for (const auto& [action, byKey] : real->perAction)
            md << " " << action << " |";
        md << "\n|---|";
        for (std::size_t i = 0; i < real->perAction.size(); ++i)
            md << "---|";
        md << "\n";
        for (const model::EvaluationRow& row : r.rows) {
            if (row.domain != domain || row.name == "identity")
                continue;
            md << "| " << row.name << " |";
            for (const auto& [action, byKey] : real->perAction) {
                const auto b = byKey.find(key);
                const auto ra = row.perAction.find(action);
                std::optional<double> a;
                if (ra != row.perAction.end())
                    if (const auto it = ra->second.find(key); it != ra->second.end() && it->second)
                        a = it->second->mean;
                if (!a || b == byKey.end() || !b->second) {
                    md << " – |";
                    continue;
                }
                if (&row == real)
                    std::snprintf(buf, sizeof buf, " %.3f |", *a);
                else if (b->second->mean > 0)
                    std::snprintf(buf, sizeof buf, " %.2f |", *a / b->second->mean);
                else
                    std::snprintf(buf, sizeof buf, " – |");
                md << buf;
            }
            md << "\n";
        }
    }
    return md.str();
}

std::string markdown(const model::EvaluationReport& r, const std::string& command)
{
    std::ostringstream md;
    md << "# Stylizer evaluation\n\n"
       << "Made by `" << command << "` (" << r.repeats << " repeats, " << std::lround(r.seconds / 60.0)
       << " min on this machine). Each cell is the mean over the repeats ± the 95% confidence half-width. "
       << "Accuracy and FID come from our own classifiers (see `resources/models/README.md`), so absolute "
       << "values are not the paper's; compare rows with each other. Geodesic distance in radians, foot "
       << "skating in cm/s. `–`: the metric does not apply.\n\n";
    md << "Models:";
    for (const auto& [role, file] : r.models)
        md << " " << role << " `" << file << "`;";
    md << "\n\n";
    if (!r.judges.empty()) {
        md << "The kinematic judge (`model/kinematic_judge.h`: logistic regression on per-joint height, speed, "
              "angle and offset statistics, trained when the evaluation starts on the in-domain training split, "
              "mirrors included, in windows of 160 rows) is the second judge of style and content accuracy. On "
              "real motion:";
        char buf[200];
        for (const model::JudgeSummary& j : r.judges) {
            std::snprintf(buf, sizeof buf, " %s %.3f on %d test windows (%.3f on its %d training windows);",
                j.target.c_str(), j.testAccuracy, j.testWindows, j.trainAccuracy, j.trainWindows);
            md << buf;
        }
        md << "\n\n";
    }
    std::vector<std::string> domains;
    for (const model::EvaluationRow& row : r.rows)
        if (std::find(domains.begin(), domains.end(), row.domain) == domains.end())
            domains.push_back(row.domain);
    for (const std::string& d : domains) {
        const auto n = r.contents.find(d);
        md << "## " << d << " (" << (n == r.contents.end() ? 0 : n->second) << " contents)\n\n";
        md << "| row | style acc | style acc, kinematic | style FID | content acc | content acc, kinematic | content "
              "FID | geodesic | diversity | foot skating |\n"
           << "|---|---|---|---|---|---|---|---|---|---|\n";
        for (const model::EvaluationRow& row : r.rows) {
            if (row.domain != d)
                continue;
            md << "| " << row.name;
            for (const char* key : model::kMetricKeys)
                md << " | " << cell(row.metrics.at(key), decimalsOf(key));
            md << " |\n";
        }
        md << perActionTable(r, d);
        const std::vector<std::string> targets = targetLines(r, d);
        if (!targets.empty() && d.find("zero shot") == std::string::npos) {
            md << "\nTargets:\n";
            for (const std::string& t : targets)
                md << t << "\n";
        }
        md << "\n";
    }
    return md.str();
}

std::string csv(const model::EvaluationReport& r)
{
    std::ostringstream out;
    out << "domain,row";
    for (const char* key : model::kMetricKeys)
        out << "," << key << "," << key << "_ci95";
    out << "\n";
    char buf[64];
    for (const model::EvaluationRow& row : r.rows) {
        out << '"' << row.domain << "\",\"" << row.name << '"';
        for (const char* key : model::kMetricKeys) {
            const std::optional<model::MeanCi>& v = row.metrics.at(key);
            if (v) {
                std::snprintf(buf, sizeof buf, ",%.6g,%.6g", v->mean, v->ci95);
                out << buf;
            } else {
                out << ",,";
            }
        }
        out << "\n";
    }
    return out.str();
}

// {"mean": m, "ci95": c}, or null for a metric that does not apply.
void writeMeanCi(JsonWriter& w, const std::optional<model::MeanCi>& v)
{
    if (!v) {
        w.null();
        return;
    }
    w.beginObject();
    w.key("mean").value(v->mean);
    w.key("ci95").value(v->ci95);
    w.endObject();
}

std::string json(const model::EvaluationReport& r)
{
    JsonWriter w;
    w.beginObject();
    w.key("rows").beginArray();
    for (const model::EvaluationRow& row : r.rows) {
        w.beginObject();
        w.key("name").value(row.name);
        w.key("domain").value(row.domain);
        for (const char* key : model::kMetricKeys)
            writeMeanCi(w.key(key), row.metrics.at(key));
        w.key("per_action").beginObject();
        for (const auto& [action, byKey] : row.perAction) {
            w.key(action).beginObject();
            for (const auto& [key, v] : byKey)
                writeMeanCi(w.key(key), v);
            w.endObject();
        }
        w.endObject();
        w.endObject();
    }
    w.endArray();
    w.key("kinematic_judges").beginArray();
    for (const model::JudgeSummary& j : r.judges) {
        w.beginObject();
        w.key("target").value(j.target);
        w.key("train_windows").value(j.trainWindows);
        w.key("train_accuracy").value(j.trainAccuracy);
        w.key("test_windows").value(j.testWindows);
        w.key("test_accuracy").value(j.testAccuracy);
        w.key("iterations").value(j.iterations);
        w.key("seconds").value(j.seconds);
        w.endObject();
    }
    w.endArray();
    w.key("repeats").value(r.repeats);
    w.key("contents").beginObject();
    for (const auto& [d, n] : r.contents)
        w.key(d).value(n);
    w.endObject();
    w.key("seconds").value(r.seconds);
    w.endObject();
    return w.str();
}

} // namespace

int runEvaluateStylizer(const std::vector<std::string>& argv)
{
    const Arguments args(std::vector<std::string>(argv.begin() + 1, argv.end()),
        { "--help", "-h", "--json", "--all-splits" },
        { "--models", "--model", "--data", "--repeats", "--seed", "--crop", "--max-contents", "--threads", "--jobs",
            "--out", "--csv" });
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle evaluate stylizer --help')", kUsage);
    model::EvaluationOptions o;
    o.models = args.value("--models");
    o.allSplits = args.has("--all-splits");
    for (const std::string& m : args.values("--model"))
        o.stylizers.emplace_back(m);
    struct IntFlag {
        const char* name;
        int* target;
    };
    int seed = 1;
    for (const IntFlag& f :
        { IntFlag { "--repeats", &o.repeats }, IntFlag { "--seed", &seed }, IntFlag { "--crop", &o.crop },
            IntFlag { "--max-contents", &o.maxContents }, IntFlag { "--threads", &o.threads } }) {
        if (!args.has(f.name))
            continue;
        double d = 0;
        if (!parsePositive(args.value(f.name), d) || d != std::floor(d) || d > 1e6)
            return fail(std::string(f.name) + " needs a positive integer, not '" + args.value(f.name) + "'", kUsage);
        *f.target = int(d);
    }
    o.seed = static_cast<unsigned long long>(seed);
    // Every --data value and every positional (argv[0], "stylizer", is already dropped).
    std::vector<std::string> data = args.values("--data");
    data.insert(data.end(), args.positionals().begin(), args.positionals().end());
    const bool fromEnvironment = data.empty();
    if (fromEnvironment)
        data = defaultDataFolders();
    if (data.empty())
        return fail("no data to evaluate on: give --data DIR... (e.g. the Bandai-Namco dataset-1 and dataset-2 "
                    "folders) or set MOTIONSTYLE_DATA to them, separated by ':'",
            kUsage);
    for (const std::string& d : data) {
        std::error_code ec;
        if (!std::filesystem::exists(d, ec)) // a folder, or a CSV/JSON manifest of clips
            return fail(
                d + ": no such data folder or manifest" + (fromEnvironment ? " (named by MOTIONSTYLE_DATA)" : ""));
        o.data.emplace_back(d);
    }
    o.stop = &g_stop;
    std::signal(SIGINT, onEvaluateSignal);
    std::signal(SIGTERM, onEvaluateSignal);

    auto log = [](const std::string& line) {
        std::time_t t = std::time(nullptr);
        char stamp[32];
        std::strftime(stamp, sizeof stamp, "%H:%M:%S", std::gmtime(&t));
        std::fprintf(stderr, "[%s] %s\n", stamp, line.c_str());
    };
    Result<model::EvaluationReport> r = model::evaluateStylizers(o, log);
    if (!r)
        return fail(toDisplayString(r.error()));

    std::string command = "motionstyle evaluate stylizer";
    for (std::size_t i = 1; i < argv.size(); ++i)
        if (argv[i] != "--json")
            command += " " + argv[i];
    if (args.has("--out"))
        if (Status st = io::writeFileAtomically(args.value("--out"), markdown(*r, command)); !st)
            return fail(toDisplayString(st.error()));
    if (args.has("--csv"))
        if (Status st = io::writeFileAtomically(args.value("--csv"), csv(*r)); !st)
            return fail(toDisplayString(st.error()));
    if (args.has("--json")) {
        std::printf("%s\n", json(*r).c_str());
    } else {
        std::fputs(markdown(*r, command).c_str(), stdout);
    }
    return std::fflush(stdout) == 0 && !std::ferror(stdout) ? kOk : fail("cannot write the output");
}

} // namespace ms::cli
