// motionstyle stylize --batch LIST_OR_DIR ... -o OUTDIR [--jobs N] [--shard K/M]
//
// Every clip goes through stylizeClip(), the single-clip command's own function, with the same seeds
// (sample i: --seed + i), so a batch, a shard of an array job or a worker of --jobs writes the bytes
// a single `stylize CLIP` would. Results keep the clips' folders under OUTDIR.
//
// Resume: a clip is done when every one of its sample files exists. The writers only ever create a
// result by renaming a complete, synced temporary sibling ("NAME.tmpDIGITS", a folder for glTF)
// into place, so an existing final name is a whole file and no separate done-marker is needed; a
// clip with some samples missing is redone, and the temporaries a stopped run left for it are removed
// (those beside a finished clip are ignored: no result name matches them).

#include "cli.h"
#include "stylize_clip.h"

#include "io/file_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace ms::cli {

namespace fs = std::filesystem;

namespace {

// A worker of --jobs reads clip indices (one a line) on stdin and answers on this descriptor, so that
// nothing a library prints on stdout can be taken for an answer.
constexpr int kReportFd = 3;

struct BatchClip {
    fs::path path; // as read: DIR/relative, or the list's folder / the entry
    fs::path outDir; // OUTDIR plus the clip's folder relative to the batch's base folder
};

struct Shard {
    int index = 0, count = 1;
};

bool isClipFile(const fs::path& p)
{
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".bvh" || ext == ".fbx" || ext == ".gltf" || ext == ".glb";
}

// Lexical, so that a symbolic link inside the batch's folder keeps its place (and its results stay
// under OUTDIR).
fs::path normalAbsolute(const fs::path& p)
{
    std::error_code ec;
    const fs::path a = fs::absolute(p, ec);
    return (ec ? p : a).lexically_normal();
}

fs::path canonicalOr(const fs::path& p)
{
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(p, ec);
    return ec ? normalAbsolute(p) : c;
}

bool isInside(const fs::path& p, const fs::path& folder)
{
    const fs::path rel = p.lexically_relative(folder);
    return !rel.empty() && *rel.begin() != "..";
}

// The deepest folder that holds both.
fs::path commonFolder(const fs::path& a, const fs::path& b)
{
    fs::path out;
    for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end() && *i == *j; ++i, ++j)
        out /= *i;
    return out;
}

std::string trim(const std::string& s)
{
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
        return {};
    return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

// The clips of a folder (recursive, by extension) or a list file, sorted by their path relative to the
// base folder (the folder itself; for a list, the deepest folder holding all its clips, so that a list
// of absolute paths gives short names too)
// and without repeats. The order is the same on every machine and in every shard.
Result<std::vector<BatchClip>> listClips(const std::string& listOrDir, const fs::path& outDir)
{
    std::error_code ec;
    std::vector<std::pair<fs::path, fs::path>> found; // absolute normal path, path as read
    fs::path base;
    if (fs::is_directory(listOrDir, ec)) {
        base = normalAbsolute(listOrDir);
        const fs::path outAbs = canonicalOr(outDir);
        fs::recursive_directory_iterator it(listOrDir, fs::directory_options::skip_permission_denied, ec), end;
        if (ec)
            return makeError(Error::Kind::Io, "cannot read the folder: " + ec.message(), listOrDir);
        for (; it != end; it.increment(ec)) {
            if (ec)
                return makeError(Error::Kind::Io, "cannot read the folder: " + ec.message(), it->path());
            const fs::path abs = normalAbsolute(it->path());
            if (it->is_directory(ec)) {
                const fs::path real = canonicalOr(it->path());
                if (real == outAbs || isInside(real, outAbs))
                    it.disable_recursion_pending(); // our own results are no input of a later run
                continue;
            }
            if (it->is_regular_file(ec) && isClipFile(it->path()))
                found.emplace_back(abs, it->path());
        }
    } else {
        std::ifstream in(listOrDir);
        if (!in)
            return makeError(Error::Kind::Io,
                fs::exists(listOrDir, ec) ? "cannot read the list" : "no such file or folder", listOrDir);
        const fs::path listFolder = fs::path(listOrDir).parent_path();
        std::string line;
        while (std::getline(in, line)) {
            line = trim(line);
            if (line.empty() || line[0] == '#')
                continue;
            const fs::path entry
                = fs::path(line).is_absolute() ? fs::path(line) : (listFolder / line).lexically_normal();
            const fs::path abs = normalAbsolute(entry);
            base = found.empty() ? abs.parent_path() : commonFolder(base, abs.parent_path());
            found.emplace_back(abs, entry);
        }
    }
    std::vector<std::pair<std::string, BatchClip>> keyed;
    std::set<fs::path> seen;
    for (const auto& [abs, asRead] : found) {
        if (!seen.insert(abs).second)
            continue;
        const fs::path rel = abs.lexically_relative(base);
        keyed.push_back({ rel.generic_string(), { asRead, (outDir / rel.parent_path()).lexically_normal() } });
    }
    std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<BatchClip> clips;
    for (auto& k : keyed)
        clips.push_back(std::move(k.second));
    return clips;
}

bool parseIndex(const std::string& s, int& out)
{
    if (s == "0") {
        out = 0;
        return true;
    }
    return parseCount(s, out);
}

// "K/M": this run takes the clips whose index i in the sorted list has i % M == K (K from 0).
int parseShard(const std::string& text, Shard& out)
{
    const auto slash = text.find('/');
    if (slash == std::string::npos || !parseIndex(text.substr(0, slash), out.index)
        || !parseCount(text.substr(slash + 1), out.count))
        return fail(
            "--shard needs K/M, whole numbers with 0 <= K < M (the 0-based shard K of M), not '" + text + "'", kUsage);
    if (out.index >= out.count)
        return fail("--shard " + text + ": K counts from 0, so it must be below M (" + std::to_string(out.count)
                + "); the shards of 4 are 0/4 to 3/4",
            kUsage);
    return kOk;
}

std::string csvField(const std::string& s)
{
    if (s.find_first_of(",\"\r\n") == std::string::npos)
        return s;
    std::string out = "\"";
    for (char c : s)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string oneLine(std::string s)
{
    std::replace(s.begin(), s.end(), '\n', ' ');
    std::replace(s.begin(), s.end(), '\r', ' ');
    return s;
}

bool allExist(const std::vector<fs::path>& files)
{
    std::error_code ec;
    for (const fs::path& f : files)
        if (!fs::is_regular_file(f, ec))
            return false;
    return true;
}

// Temporaries a stopped run left (io::leftoverTemporaryTarget), by the name they were for, per output
// folder (scanned once: a folder may hold thousands of results). A process only removes those of the
// clips it stylizes itself, which no other shard or worker writes.
class LeftoverTemporaries
{
public:
    void removeFor(const fs::path& output)
    {
        const fs::path folder = output.parent_path();
        if (m_scanned.insert(folder).second) {
            std::error_code ec;
            for (const auto& e : fs::directory_iterator(folder, ec))
                if (const fs::path target = io::leftoverTemporaryTarget(e.path()); !target.empty())
                    m_byTarget[target].push_back(e.path());
        }
        const auto it = m_byTarget.find(output);
        if (it == m_byTarget.end())
            return;
        std::error_code ec;
        for (const fs::path& p : it->second)
            fs::remove_all(p, ec);
        m_byTarget.erase(it);
    }

private:
    std::set<fs::path> m_scanned;
    std::map<fs::path, std::vector<fs::path>> m_byTarget;
};

enum class ClipStatus { Stylized, AlreadyDone, Failed };

struct ClipOutcome {
    ClipStatus status = ClipStatus::Failed;
    std::string reason;
};

ClipOutcome processClip(const StylizeSetup& setup, const BatchClip& clip, bool force, LeftoverTemporaries& leftovers)
{
    const std::vector<fs::path> outputs = stylizeOutputs(setup, clip.path, clip.outDir);
    if (!force && allExist(outputs))
        return { ClipStatus::AlreadyDone, {} };
    std::error_code ec;
    fs::create_directories(clip.outDir, ec);
    if (ec)
        return { ClipStatus::Failed, clip.outDir.string() + ": cannot create the folder: " + ec.message() };
    for (const fs::path& o : outputs)
        leftovers.removeFor(o);
    // Replace: a clip with some of its files missing is redone whole, its other files replaced.
    Result<StylizedFiles> done = stylizeClip(setup, clip.path, outputs, io::WriteMode::Replace);
    if (!done)
        return { ClipStatus::Failed, oneLine(done.error().message) };
    return { ClipStatus::Stylized, {} };
}

double seconds(std::chrono::steady_clock::time_point since)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string duration(double s)
{
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

// The counts on stderr: one line a second at most, and a summary at the end.
class Progress
{
public:
    explicit Progress(int total)
        : m_total(total)
        , m_start(std::chrono::steady_clock::now())
        , m_lastLine(m_start)
    { }
    // The clips/s count from now (the first worker has loaded its models).
    void restart() { m_start = m_lastLine = std::chrono::steady_clock::now(); }
    void add(ClipStatus s)
    {
        ++(s == ClipStatus::Stylized ? m_stylized : s == ClipStatus::AlreadyDone ? m_skipped : m_failed);
        if (seconds(m_lastLine) >= 1.0)
            line();
    }
    void line()
    {
        m_lastLine = std::chrono::steady_clock::now();
        const int finished = m_stylized + m_skipped + m_failed;
        const double rate = worked() / std::max(1e-9, seconds(m_start));
        std::string left = "?";
        if (worked() > 0)
            left = duration((m_total - finished) / rate);
        std::fprintf(stderr, "stylize: %d/%d clips, %.2f clips/s, %s left%s\n", finished, m_total, rate, left.c_str(),
            m_failed ? (" (" + std::to_string(m_failed) + " failed)").c_str() : "");
    }
    // `launched`: when the command started, before the models were loaded.
    void summary(const std::string& failedFile, std::chrono::steady_clock::time_point launched) const
    {
        const double s = seconds(m_start);
        std::fprintf(stderr,
            "stylize: %d clip%s in %.1f s: %d stylized, %d already done, %d failed%s; %.2f clips/s after %.1f s of "
            "start-up\n",
            m_total, m_total == 1 ? "" : "s", seconds(launched), m_stylized, m_skipped, m_failed,
            m_failed ? (" (listed in " + failedFile + ")").c_str() : "", worked() / std::max(1e-9, s),
            std::chrono::duration<double>(m_start - launched).count());
    }
    int failed() const { return m_failed; }

private:
    int worked() const { return m_stylized + m_failed; }
    int m_total = 0, m_stylized = 0, m_skipped = 0, m_failed = 0;
    std::chrono::steady_clock::time_point m_start, m_lastLine;
};

// Writes a "path,reason" row (header first) for each clip with a reason, in clip order, through a
// temporary sibling renamed into place.
bool writeFailed(
    const fs::path& file, const std::vector<BatchClip>& clips, const std::vector<std::optional<std::string>>& reasons)
{
    std::string text = "path,reason\n";
    for (std::size_t i = 0; i < clips.size(); ++i)
        if (reasons[i])
            text += csvField(clips[i].path.string()) + "," + csvField(*reasons[i]) + "\n";
    if (Status st = io::writeFileAtomically(file, text); !st) {
        fail(toDisplayString(st.error()));
        return false;
    }
    return true;
}

// --batch-worker: stylizes the clips whose indices (into `clips`) arrive on stdin and answers
// "ready" once, then "INDEX stylized|done|failed [REASON]" on kReportFd, one line each.
int runWorker(const StylizeSetup& setup, const std::vector<BatchClip>& clips, bool force)
{
    std::FILE* report = ::fdopen(kReportFd, "w");
    if (!report)
        return fail("--batch-worker is started by 'stylize --batch --jobs N', with its answers on descriptor 3");
    std::fprintf(report, "ready\n"); // the models are loaded: the parent's clips/s start here
    std::fflush(report);
    LeftoverTemporaries leftovers;
    char line[64];
    while (std::fgets(line, sizeof line, stdin)) {
        int index = -1;
        if (!parseIndex(trim(line), index) || index >= int(clips.size()))
            return fail("--batch-worker: not a clip index: '" + trim(line) + "'");
        const ClipOutcome o = processClip(setup, clips[std::size_t(index)], force, leftovers);
        const char* word = o.status == ClipStatus::Stylized ? "stylized"
            : o.status == ClipStatus::AlreadyDone           ? "done"
                                                            : "failed";
        std::fprintf(report, "%d %s %s\n", index, word, o.reason.c_str());
        std::fflush(report);
    }
    return kOk;
}

struct Worker {
    pid_t pid = -1;
    int toChild = -1, fromChild = -1;
    std::string buffer;
    int outstanding = -1; // the index being stylized, -1 when idle
};

bool sendIndex(Worker& w, int index)
{
    const std::string line = std::to_string(index) + "\n";
    w.outstanding = index;
    return ::write(w.toChild, line.data(), line.size()) == ssize_t(line.size());
}

void closeFd(int& fd)
{
    if (fd >= 0)
        ::close(fd);
    fd = -1;
}

Worker spawnWorker(const std::vector<std::string>& argv)
{
    Worker w;
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0)
        return w;
    if (::pipe2(out, O_CLOEXEC) != 0) {
        ::close(in[0]);
        ::close(in[1]);
        return w;
    }
    std::vector<char*> cargv;
    for (const std::string& a : argv)
        cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) { // the child: stdin from the parent, answers on descriptor 3, stdout and stderr shared
        ::dup2(in[0], STDIN_FILENO);
        ::dup2(out[1], kReportFd);
        ::execv("/proc/self/exe", cargv.data());
        std::fprintf(stderr, "motionstyle: error: cannot start a worker: %s\n", std::strerror(errno));
        ::_exit(kFailed);
    }
    ::close(in[0]);
    ::close(out[1]);
    if (pid < 0) {
        ::close(in[1]);
        ::close(out[0]);
        return w;
    }
    w.pid = pid;
    w.toChild = in[1];
    w.fromChild = out[0];
    return w;
}

std::string exitText(int status)
{
    if (WIFSIGNALED(status))
        return std::string("it was killed by signal ") + std::to_string(WTERMSIG(status)) + " ("
            + strsignal(WTERMSIG(status)) + ")";
    return "it exited with status " + std::to_string(WEXITSTATUS(status));
}

} // namespace

int runStylizeBatch(const Arguments& args, const std::vector<std::string>& raw, const StylizeRequest& request)
{
    const auto launched = std::chrono::steady_clock::now();
    const fs::path outDir = args.value("--out");
    const bool force = args.has("--force");
    if (args.has("--json"))
        return fail("--json describes one clip; a batch lists its failures in OUTDIR/failed.csv", kUsage);
    Shard shard;
    if (args.has("--shard") && parseShard(args.value("--shard"), shard) != kOk)
        return kUsage;
    int jobs = 1;
    if (args.has("--jobs") && (!parseCount(args.value("--jobs"), jobs) || jobs > 256))
        return fail("--jobs needs a number of worker processes from 1 to 256", kUsage);
    const bool worker = args.has("--batch-worker");

    const std::string listOrDir = args.value("--batch");
    Result<std::vector<BatchClip>> all = listClips(listOrDir, outDir);
    if (!all)
        return fail(toDisplayString(all.error()));
    if (all->empty())
        return fail(listOrDir + ": no BVH, FBX, glTF or GLB clips to stylize");
    // Clips whose results would have the same names (clip.bvh, clip.fbx and clip.glb with --format bvh,
    // or walk.dae beside walk.bvh): the first in order is stylized, the others are failures with the
    // reason, in every shard alike, instead of "already done".
    std::vector<std::optional<std::string>> collisions(all->size());
    {
        std::map<std::pair<fs::path, std::string>, std::size_t> first;
        for (std::size_t i = 0; i < all->size(); ++i) {
            const BatchClip& c = (*all)[i];
            const auto key
                = std::make_pair(c.outDir, model::resultStem(c.path, "", 0) + resultExtensionFor(request, c.path));
            const auto [at, fresh] = first.emplace(key, i);
            if (!fresh)
                collisions[i] = "its results would have the same names as those of " + (*all)[at->second].path.string()
                    + "; rename one of the two clips (or give --format another format)";
        }
    }
    std::vector<BatchClip> clips;
    std::vector<std::optional<std::string>> clipCollisions;
    for (std::size_t i = 0; i < all->size(); ++i)
        if (int(i % std::size_t(shard.count)) == shard.index) {
            clips.push_back((*all)[i]);
            clipCollisions.push_back(collisions[i]);
        }

    if (worker) {
        StylizeSetup setup;
        if (const int code = loadStylizeSetup(request, setup); code != kOk)
            return code;
        return runWorker(setup, clips, force);
    }

    if (const Status writable = io::checkWritableFolder(outDir); !writable)
        return fail(toDisplayString(writable.error()));
    // One file per shard, so that the tasks of an array job never write the same file.
    const fs::path failedFile
        = outDir / (args.has("--shard") ? "failed-" + std::to_string(shard.index) + ".csv" : std::string("failed.csv"));
    jobs = std::max(1, std::min(jobs, int(clips.size())));
    std::fprintf(stderr, "stylize: %zu clip%s%s%s\n", clips.size(), clips.size() == 1 ? "" : "s",
        args.has("--shard") ? (" (shard " + args.value("--shard") + " of " + std::to_string(all->size()) + ")").c_str()
                            : "",
        jobs > 1 ? (", " + std::to_string(jobs) + " workers").c_str() : "");
    std::vector<std::optional<std::string>> failures(clips.size()); // by clip index: the file lists them in order

    int workersBroken = 0;
    if (jobs == 1) {
        StylizeSetup setup;
        if (const int code = loadStylizeSetup(request, setup); code != kOk)
            return code;
        Progress progress(int(clips.size()));
        LeftoverTemporaries leftovers;
        for (std::size_t i = 0; i < clips.size(); ++i) {
            if (clipCollisions[i]) {
                failures[i] = clipCollisions[i];
                progress.add(ClipStatus::Failed);
                continue;
            }
            const ClipOutcome o = processClip(setup, clips[i], force, leftovers);
            if (o.status == ClipStatus::Failed)
                failures[i] = o.reason;
            progress.add(o.status);
        }
        if (!writeFailed(failedFile, clips, failures))
            return kFailed;
        progress.summary(failedFile.string(), launched);
        return progress.failed() ? kSomeFailed : kOk;
    }

    // --jobs N: N copies of this program, each with its own stylizer (LibTorch and its OpenMP pool are
    // not to be shared across fork), handed one clip at a time so that long clips do not hold up a
    // fixed share. Every worker gets the same arguments, so it lists the same clips.
    std::vector<std::string> workerArgs = { "motionstyle", "stylize" };
    for (std::size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] == "--jobs") {
            ++i;
            continue;
        }
        if (raw[i].rfind("--jobs=", 0) == 0)
            continue;
        workerArgs.push_back(raw[i]);
    }
    if (!args.has("--threads")) { // N workers of 1 LibTorch thread each, unless asked otherwise
        workerArgs.push_back("--threads");
        workerArgs.push_back("1");
    }
    workerArgs.push_back("--batch-worker");
    std::signal(SIGPIPE, SIG_IGN); // a worker that died is seen by its closed pipe, not by a signal here

    std::vector<Worker> workers;
    for (int j = 0; j < jobs; ++j) {
        Worker w = spawnWorker(workerArgs);
        if (w.pid < 0)
            return fail(std::string("cannot start a worker process: ") + std::strerror(errno));
        workers.push_back(std::move(w));
    }
    Progress progress(int(clips.size()));
    std::size_t next = 0;
    auto skipCollisions = [&] {
        for (; next < clips.size() && clipCollisions[next]; ++next) {
            failures[next] = clipCollisions[next];
            progress.add(ClipStatus::Failed);
        }
    };
    auto feed = [&](Worker& w) {
        skipCollisions();
        if (next < clips.size()) {
            if (!sendIndex(w, int(next)))
                w.outstanding = int(next); // its answer never comes: counted when its pipe closes
            ++next;
        } else {
            w.outstanding = -1;
            closeFd(w.toChild); // end of input: the worker exits
        }
    };
    for (Worker& w : workers)
        feed(w);
    auto failClip = [&](int index, const std::string& reason) {
        failures[std::size_t(index)] = reason;
        progress.add(ClipStatus::Failed);
    };

    std::size_t alive = workers.size();
    bool anyReady = false;
    while (alive > 0) {
        std::vector<pollfd> fds;
        std::vector<std::size_t> owner;
        for (std::size_t j = 0; j < workers.size(); ++j)
            if (workers[j].fromChild >= 0) {
                fds.push_back({ workers[j].fromChild, POLLIN, 0 });
                owner.push_back(j);
            }
        const int ready = ::poll(fds.data(), nfds_t(fds.size()), 1000);
        if (ready < 0 && errno != EINTR)
            return fail(std::string("poll: ") + std::strerror(errno));
        for (std::size_t f = 0; ready > 0 && f < fds.size(); ++f) {
            if (!(fds[f].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            Worker& w = workers[owner[f]];
            char buf[4096];
            const ssize_t n = ::read(w.fromChild, buf, sizeof buf);
            if (n > 0) {
                w.buffer.append(buf, std::size_t(n));
                for (auto nl = w.buffer.find('\n'); nl != std::string::npos; nl = w.buffer.find('\n')) {
                    const std::string line = w.buffer.substr(0, nl);
                    w.buffer.erase(0, nl + 1);
                    if (line == "ready") {
                        if (!anyReady)
                            progress.restart();
                        anyReady = true;
                        continue;
                    }
                    const auto s1 = line.find(' ');
                    const auto s2 = line.find(' ', s1 == std::string::npos ? s1 : s1 + 1);
                    int index = -1;
                    if (s1 == std::string::npos || !parseIndex(line.substr(0, s1), index) || index != w.outstanding)
                        continue; // not an answer to what it was asked
                    const std::string word = line.substr(s1 + 1, s2 == std::string::npos ? s2 : s2 - s1 - 1);
                    if (word == "failed")
                        failClip(index, s2 == std::string::npos ? std::string() : line.substr(s2 + 1));
                    else
                        progress.add(word == "stylized" ? ClipStatus::Stylized : ClipStatus::AlreadyDone);
                    feed(w);
                }
                continue;
            }
            if (n < 0 && errno == EINTR)
                continue;
            // The worker is gone: its clip in hand failed with it.
            closeFd(w.fromChild);
            closeFd(w.toChild);
            int status = 0;
            ::waitpid(w.pid, &status, 0);
            --alive;
            const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            if (!clean)
                ++workersBroken;
            if (w.outstanding >= 0)
                failClip(w.outstanding, "the worker stylizing it stopped: " + exitText(status));
            w.outstanding = -1;
        }
    }
    for (; next < clips.size(); ++next) // every worker stopped before the end
        failClip(
            int(next), clipCollisions[next] ? *clipCollisions[next] : "not stylized: every worker process stopped");
    if (!writeFailed(failedFile, clips, failures))
        return kFailed;
    progress.summary(failedFile.string(), launched);
    if (workersBroken)
        return fail(std::to_string(workersBroken) + " of " + std::to_string(jobs) + " worker processes failed");
    return progress.failed() ? kSomeFailed : kOk;
}

} // namespace ms::cli
