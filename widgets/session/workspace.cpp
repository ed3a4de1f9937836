#include "widgets/session/workspace.h"

#include "io/json.h"
#include "io/json_writer.h"
#include "io/limits.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLockFile>
#include <QSaveFile>
#include <QStandardPaths>
#include <QTimer>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace ms::session {

namespace {

using Source = StyleSettings::Source;

// Seeds: the range the command line and the studio share (io/limits.h); a run's first seed leaves room
// for seed + k of its last sample.
constexpr double kMaxSeed = double(limits::kMaxSeed);

std::filesystem::path toPath(const QString& s)
{
    return std::filesystem::path(QFile::encodeName(s).toStdString());
}

const char* sourceName(Source s)
{
    switch (s) {
    case Source::Reference: return "reference";
    case Source::Label: return "label";
    case Source::Prior: return "prior";
    }
    return "label";
}

const char* refKindName(ResultRef::Kind k)
{
    switch (k) {
    case ResultRef::Kind::Content: return "content";
    case ResultRef::Kind::Sample: return "sample";
    case ResultRef::Kind::Favourite: return "favourite";
    }
    return "content";
}

// A path as the project stores it: relative inside the project's folder, else absolute.
std::string storedPath(const QString& path, const QString& baseDir)
{
    if (path.isEmpty())
        return {};
    const QString absolute = QFileInfo(path).absoluteFilePath();
    if (!baseDir.isEmpty()) {
        const QString relative = QDir(baseDir).relativeFilePath(absolute);
        if (!relative.startsWith(QLatin1String("..")) && !QDir::isAbsolutePath(relative))
            return relative.toStdString();
    }
    return absolute.toStdString();
}

QString loadedPath(const std::string& stored, const QString& baseDir)
{
    if (stored.empty())
        return {};
    const QString p = QString::fromStdString(stored);
    if (QDir::isAbsolutePath(p) || baseDir.isEmpty())
        return QDir::cleanPath(p);
    return QDir::cleanPath(QDir(baseDir).absoluteFilePath(p));
}

void writePaths(io::JsonWriter& w, const QStringList& paths, const QString& baseDir)
{
    w.beginArray();
    for (const QString& p : paths)
        w.value(storedPath(p, baseDir));
    w.endArray();
}

void writeStyle(io::JsonWriter& w, const StyleSettings& s, const QString& baseDir)
{
    w.beginObject();
    w.key("source").value(sourceName(s.source));
    w.key("references");
    writePaths(w, s.references, baseDir);
    w.key("label").value(s.label.toStdString());
    w.key("samples").value(s.samples);
    w.key("seed").value(s.seed);
    w.key("strength").value(s.strength);
    w.key("cleanup").value(s.cleanup);
    w.key("interpolate").value(s.interpolate);
    w.key("towardsReferences");
    writePaths(w, s.towardsReferences, baseDir);
    w.key("towardsLabel").value(s.towardsLabel.toStdString());
    w.key("towardsSeed").value(s.towardsSeed);
    w.key("towardsWeight").value(s.towardsWeight);
    w.endObject();
}

void writeRef(io::JsonWriter& w, const ResultRef& r)
{
    w.beginObject();
    w.key("kind").value(refKindName(r.kind));
    w.key("index").value(r.index);
    w.endObject();
}

// --- Reading -----------------------------------------------------------------------------------

// A failed check, thrown inside this file only and returned as an Error.
struct Failure {
    Error error;
};

class Reader
{
public:
    Reader(std::filesystem::path file, QString baseDir)
        : m_file(std::move(file))
        , m_base(std::move(baseDir))
    { }

    [[noreturn]] void fail(const io::JsonValue& at, const std::string& what) const
    {
        throw Failure { makeError(Error::Kind::Parse, what, m_file, at.line) };
    }

    const io::JsonValue& object(const io::JsonValue& v, const std::string& what) const
    {
        if (v.type != io::JsonValue::Type::Object)
            fail(v, "expected " + what + " as an object { ... }");
        return v;
    }
    // A member; null when absent and optional.
    const io::JsonValue* member(const io::JsonValue& obj, const char* key, bool required) const
    {
        const io::JsonValue* v = obj.find(key);
        if (!v && required)
            fail(obj, std::string("expected a member \"") + key + "\" in this object");
        return v;
    }
    std::string text(const io::JsonValue& obj, const char* key, bool required = false) const
    {
        const io::JsonValue* v = member(obj, key, required);
        if (!v)
            return {};
        if (v->type != io::JsonValue::Type::String)
            fail(*v, std::string("expected \"") + key + "\" to be a string in quotes");
        return v->text;
    }
    bool flag(const io::JsonValue& obj, const char* key, bool fallback) const
    {
        const io::JsonValue* v = member(obj, key, false);
        if (!v)
            return fallback;
        if (v->type != io::JsonValue::Type::Bool)
            fail(*v, std::string("expected \"") + key + "\" to be true or false");
        return v->number != 0;
    }
    double number(const io::JsonValue& obj, const char* key, double lo, double hi, double fallback) const
    {
        const io::JsonValue* v = member(obj, key, false);
        if (!v)
            return fallback;
        return numberIn(*v, key, lo, hi);
    }
    double numberIn(const io::JsonValue& v, const std::string& what, double lo, double hi) const
    {
        if (v.type != io::JsonValue::Type::Number || !std::isfinite(v.number) || v.number < lo || v.number > hi)
            fail(v, "expected \"" + what + "\" to be a number from " + shortNumber(lo) + " to " + shortNumber(hi));
        return v.number;
    }
    long long whole(const io::JsonValue& v, const std::string& what, double lo, double hi) const
    {
        if (v.type != io::JsonValue::Type::Number || v.number != std::floor(v.number) || v.number < lo || v.number > hi)
            fail(
                v, "expected \"" + what + "\" to be a whole number from " + shortNumber(lo) + " to " + shortNumber(hi));
        return static_cast<long long>(v.number);
    }
    long long whole(const io::JsonValue& obj, const char* key, double lo, double hi, long long fallback) const
    {
        const io::JsonValue* v = member(obj, key, false);
        return v ? whole(*v, key, lo, hi) : fallback;
    }
    const io::JsonValue* array(const io::JsonValue& obj, const char* key, bool required = false) const
    {
        const io::JsonValue* v = member(obj, key, required);
        if (v && v->type != io::JsonValue::Type::Array)
            fail(*v, std::string("expected \"") + key + "\" to be an array [ ... ]");
        return v;
    }
    QStringList paths(const io::JsonValue& obj, const char* key) const
    {
        QStringList out;
        if (const io::JsonValue* a = array(obj, key))
            for (const io::JsonValue& item : a->items) {
                if (item.type != io::JsonValue::Type::String || item.text.empty())
                    fail(item, std::string("expected the entries of \"") + key + "\" to be file paths in quotes");
                out << loadedPath(item.text, m_base);
            }
        return out;
    }

    StyleSettings style(const io::JsonValue& v) const
    {
        object(v, "a style");
        StyleSettings s;
        const std::string source = text(v, "source", true);
        if (source == "reference")
            s.source = Source::Reference;
        else if (source == "label")
            s.source = Source::Label;
        else if (source == "prior")
            s.source = Source::Prior;
        else
            fail(*v.find("source"),
                "expected \"source\" to be \"reference\", \"label\" or \"prior\", not \"" + source + "\"");
        s.references = paths(v, "references");
        s.label = QString::fromStdString(text(v, "label"));
        s.samples = int(whole(v, "samples", 1, kMaxSamples, s.samples));
        s.seed = static_cast<unsigned long long>(whole(v, "seed", 0, kMaxSeed - (s.samples - 1), (long long)s.seed));
        s.strength = number(v, "strength", 0, 1, s.strength);
        s.cleanup = flag(v, "cleanup", s.cleanup);
        s.interpolate = flag(v, "interpolate", s.interpolate);
        s.towardsReferences = paths(v, "towardsReferences");
        s.towardsLabel = QString::fromStdString(text(v, "towardsLabel"));
        s.towardsSeed = static_cast<unsigned long long>(
            whole(v, "towardsSeed", 0, kMaxSeed - (s.samples - 1), (long long)s.towardsSeed));
        s.towardsWeight = number(v, "towardsWeight", 0, 1, s.towardsWeight);
        if (s.source == Source::Reference && s.references.isEmpty())
            fail(v, "expected \"references\" to name at least one clip for a reference style");
        return s;
    }

    ResultRef ref(const io::JsonValue& v, int samples, int favourites) const
    {
        object(v, "a result reference");
        ResultRef r;
        const std::string kind = text(v, "kind", true);
        if (kind == "content")
            r.kind = ResultRef::Kind::Content;
        else if (kind == "sample")
            r.kind = ResultRef::Kind::Sample;
        else if (kind == "favourite")
            r.kind = ResultRef::Kind::Favourite;
        else
            fail(*v.find("kind"), "expected \"kind\" to be \"content\", \"sample\" or \"favourite\"");
        const int count = r.kind == ResultRef::Kind::Sample ? samples
            : r.kind == ResultRef::Kind::Favourite          ? favourites
                                                            : 1;
        r.index = int(whole(v, "index", 0, std::max(0, count - 1), 0));
        return r;
    }

    ProjectFile project(const io::JsonValue& doc) const
    {
        object(doc, "a MotionStyle project");
        if (text(doc, "format", true) != kProjectFormat)
            fail(*doc.find("format"), std::string("expected \"format\": \"") + kProjectFormat + "\"");
        const io::JsonValue* version = member(doc, "version", true);
        if (version->type == io::JsonValue::Type::Number && version->number > kProjectVersion
            && version->number == std::floor(version->number))
            fail(*version,
                "expected a project of version " + std::to_string(kProjectVersion)
                    + " or older; this one was written by a newer MotionStyle (version "
                    + std::to_string((long long)version->number) + ")");
        whole(*version, "version", 1, kProjectVersion);

        ProjectFile out;
        WorkspaceState& st = out.state;
        st.content = loadedPath(text(doc, "content"), m_base);
        st.style = style(*member(doc, "style", true));
        const int samples = st.style.samples;
        if (const io::JsonValue* seeds = array(doc, "seeds")) {
            if (int(seeds->items.size()) != samples)
                fail(*seeds,
                    "expected \"seeds\" to hold one seed per sample (" + std::to_string(samples) + "), not "
                        + std::to_string(seeds->items.size()));
            for (const io::JsonValue& s : seeds->items)
                st.seeds.push_back(static_cast<unsigned long long>(whole(s, "seeds", 0, kMaxSeed)));
        }
        if (const io::JsonValue* draws = array(doc, "sampleAll")) {
            if (int(draws->items.size()) != samples)
                fail(*draws,
                    "expected \"sampleAll\" to hold one flag per sample (" + std::to_string(samples) + "), not "
                        + std::to_string(draws->items.size()));
            for (const io::JsonValue& d : draws->items) {
                if (d.type != io::JsonValue::Type::Bool)
                    fail(d, "expected the entries of \"sampleAll\" to be true or false");
                st.sampleAll.push_back(d.number != 0);
            }
        }
        fitSeeds(st);
        if (const io::JsonValue* favourites = array(doc, "favourites"))
            for (const io::JsonValue& f : favourites->items) {
                object(f, "a favourite");
                Favourite fav;
                fav.style = style(*member(f, "style", true));
                fav.seed = static_cast<unsigned long long>(whole(*member(f, "seed", true), "seed", 0, kMaxSeed));
                fav.sampleAll = flag(f, "sampleAll", false);
                st.favourites.push_back(std::move(fav));
            }
        if (const io::JsonValue* mix = member(doc, "mix", false)) {
            object(*mix, "\"mix\"");
            st.mix.enabled = flag(*mix, "enabled", false);
            const int favourites = int(st.favourites.size());
            if (const io::JsonValue* upper = member(*mix, "upper", false))
                st.mix.upper = ref(*upper, samples, favourites);
            if (const io::JsonValue* lower = member(*mix, "lower", false))
                st.mix.lower = ref(*lower, samples, favourites);
        }
        out.project = loadedPath(text(doc, "project"), {});
        out.modified = flag(doc, "modified", false);
        return out;
    }

private:
    static std::string shortNumber(double v) { return QString::number(v, 'g', 12).toStdString(); }

    std::filesystem::path m_file;
    QString m_base;
};

// Autosave file names: one per workspace of this process.
std::atomic<int> g_nextAutosave { 0 };
const QString kAutosavePrefix = QStringLiteral("workspace-");

QString lockPathOf(const QString& autosave)
{
    return autosave.left(autosave.size() - 5) + QStringLiteral(".lock"); // .json -> .lock
}

} // namespace

// --- Edits ---------------------------------------------------------------------------------------

void fitSeeds(WorkspaceState& state)
{
    const std::size_t n = std::size_t(std::clamp(state.style.samples, 1, kMaxSamples));
    for (std::size_t i = state.seeds.size(); i < n; ++i)
        state.seeds.push_back(state.style.seed + i);
    state.seeds.resize(n);
    state.sampleAll.resize(n, false);
}

void resetSeeds(WorkspaceState& state)
{
    state.seeds.clear();
    state.sampleAll.clear();
    fitSeeds(state);
}

bool drawsFromSpread(const StyleSettings& style, int sample, bool sampleAll)
{
    return style.source != Source::Reference || sample > 0 || sampleAll;
}

unsigned long long freshSeed(const WorkspaceState& state)
{
    unsigned long long top = state.style.seed + std::uint64_t(std::max(0, state.style.samples - 1));
    for (unsigned long long s : state.seeds)
        top = std::max(top, s);
    for (const Favourite& f : state.favourites)
        top = std::max(top, f.seed);
    return top + 1;
}

WorkspaceState rerolled(const WorkspaceState& state, int sample)
{
    WorkspaceState out = state;
    fitSeeds(out);
    if (sample < 0 || sample >= int(out.seeds.size()))
        return out;
    out.seeds[std::size_t(sample)] = freshSeed(out);
    out.sampleAll[std::size_t(sample)] = out.style.source == Source::Reference;
    return out;
}

Favourite favouriteOf(const WorkspaceState& state, int sample)
{
    WorkspaceState s = state;
    fitSeeds(s);
    const std::size_t i = std::size_t(std::clamp(sample, 0, int(s.seeds.size()) - 1));
    Favourite f;
    f.style = s.style;
    // The favourite stands alone: samples and seed of its style no longer matter.
    f.style.samples = 1;
    f.style.seed = s.seeds[i];
    f.seed = s.seeds[i];
    f.sampleAll = s.style.source == Source::Reference && drawsFromSpread(s.style, int(i), s.sampleAll[i]);
    return f;
}

int favouriteIndex(const WorkspaceState& state, const Favourite& favourite)
{
    const auto it = std::find(state.favourites.begin(), state.favourites.end(), favourite);
    return it == state.favourites.end() ? -1 : int(it - state.favourites.begin());
}

WorkspaceState withFavouriteToggled(const WorkspaceState& state, int sample)
{
    const Favourite f = favouriteOf(state, sample);
    const int index = favouriteIndex(state, f);
    if (index >= 0)
        return withoutFavourite(state, index);
    WorkspaceState out = state;
    out.favourites.push_back(f);
    return out;
}

WorkspaceState withoutFavourite(const WorkspaceState& state, int index)
{
    WorkspaceState out = state;
    if (index < 0 || index >= int(out.favourites.size()))
        return out;
    out.favourites.erase(out.favourites.begin() + index);
    // A mix that used it, or a later one, follows.
    for (ResultRef* r : { &out.mix.upper, &out.mix.lower })
        if (r->kind == ResultRef::Kind::Favourite) {
            if (r->index == index)
                *r = ResultRef { ResultRef::Kind::Content, 0 };
            else if (r->index > index)
                --r->index;
        }
    return out;
}

// --- Project files -------------------------------------------------------------------------------

std::string projectJson(const WorkspaceState& state, const QString& baseDir, const QString* project, bool modified)
{
    WorkspaceState st = state;
    fitSeeds(st);
    io::JsonWriter w(2);
    w.beginObject();
    w.key("format").value(kProjectFormat);
    w.key("version").value(kProjectVersion);
    if (project) {
        w.key("project").value(
            project->isEmpty() ? std::string() : QFileInfo(*project).absoluteFilePath().toStdString());
        w.key("modified").value(modified);
    }
    w.key("content").value(storedPath(st.content, baseDir));
    w.key("style");
    writeStyle(w, st.style, baseDir);
    w.key("seeds").beginArray();
    for (unsigned long long s : st.seeds)
        w.value(s);
    w.endArray();
    w.key("sampleAll").beginArray();
    for (bool b : st.sampleAll)
        w.value(b);
    w.endArray();
    w.key("favourites").beginArray();
    for (const Favourite& f : st.favourites) {
        w.beginObject();
        w.key("style");
        writeStyle(w, f.style, baseDir);
        w.key("seed").value(f.seed);
        w.key("sampleAll").value(f.sampleAll);
        w.endObject();
    }
    w.endArray();
    w.key("mix").beginObject();
    w.key("enabled").value(st.mix.enabled);
    w.key("upper");
    writeRef(w, st.mix.upper);
    w.key("lower");
    writeRef(w, st.mix.lower);
    w.endObject();
    w.endObject();
    return w.str() + "\n";
}

Result<ProjectFile> parseProject(std::string_view text, const std::filesystem::path& file, const QString& baseDir)
{
    Result<io::JsonValue> doc = io::parseJson(text, file);
    if (!doc)
        return doc.error();
    try {
        return Reader(file, baseDir).project(*doc);
    } catch (const Failure& f) {
        return f.error;
    }
}

Result<ProjectFile> readProject(const QString& path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return makeError(Error::Kind::Io, "cannot open the project: " + f.errorString().toStdString(), toPath(path));
    const QByteArray bytes = f.readAll();
    return parseProject(
        std::string_view(bytes.constData(), std::size_t(bytes.size())), toPath(path), QFileInfo(path).absolutePath());
}

namespace {

Status writeText(const QString& path, const std::string& text)
{
    QDir().mkpath(QFileInfo(path).absolutePath());
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(text.data(), qint64(text.size())) != qint64(text.size())
        || !f.commit())
        return makeError(Error::Kind::Io, "cannot write: " + f.errorString().toStdString(), toPath(path));
    return Ok {};
}

} // namespace

Status writeProject(const WorkspaceState& state, const QString& path)
{
    return writeText(path, projectJson(state, QFileInfo(path).absolutePath()));
}

// --- Workspace -----------------------------------------------------------------------------------

Workspace::Workspace(QObject* parent)
    : QObject(parent)
    , m_history(1)
{
    fitSeeds(m_history[0].state);
    m_autosaveTimer = new QTimer(this);
    m_autosaveTimer->setSingleShot(true);
    connect(m_autosaveTimer, &QTimer::timeout, this, &Workspace::writeAutosave);
}

Workspace::~Workspace()
{
    discardAutosave();
}

void Workspace::edit(WorkspaceState state, const QString& key)
{
    fitSeeds(state);
    if (state == this->state())
        return;
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    Entry& top = m_history[std::size_t(m_index)];
    const bool merge = !key.isEmpty() && key == top.key && !canRedo() && m_index > 0 && m_index != m_cleanIndex
        && now - top.time <= m_mergeWindow;
    if (merge) {
        top.state = std::move(state);
        top.time = now;
        if (top.state == m_history[std::size_t(m_index) - 1].state) { // dragged back where it started
            m_history.pop_back();
            --m_index;
        }
    } else {
        m_history.resize(std::size_t(m_index) + 1);
        if (m_cleanIndex > m_index)
            m_cleanIndex = -1; // the saved state was undone and is now overwritten
        m_history.push_back({ std::move(state), key, now });
        ++m_index;
        if (int(m_history.size()) > kMaxHistory) {
            m_history.erase(m_history.begin());
            --m_index;
            m_cleanIndex = m_cleanIndex > 0 ? m_cleanIndex - 1 : -1;
        }
    }
    afterChange();
}

void Workspace::amend(WorkspaceState state)
{
    fitSeeds(state);
    if (state == this->state())
        return;
    m_history[std::size_t(m_index)].state = std::move(state);
    emit changed();
}

void Workspace::reset(WorkspaceState state)
{
    fitSeeds(state);
    m_history.assign(1, Entry { std::move(state), {}, 0 });
    m_index = 0;
    m_cleanIndex = 0;
    m_projectPath.clear();
    discardAutosave();
    emit changed();
    emit historyChanged();
}

void Workspace::undo()
{
    if (!canUndo())
        return;
    --m_index;
    afterChange();
}

void Workspace::redo()
{
    if (!canRedo())
        return;
    ++m_index;
    afterChange();
}

void Workspace::afterChange()
{
    // Whatever follows starts a step of its own (an undo ends a drag).
    for (Entry& e : m_history)
        e.time = 0;
    m_history[std::size_t(m_index)].time = QDateTime::currentMSecsSinceEpoch();
    emit changed();
    emit historyChanged();
    scheduleAutosave();
}

QString Workspace::projectName() const
{
    return m_projectPath.isEmpty() ? tr("Untitled") : QFileInfo(m_projectPath).completeBaseName();
}

QString Workspace::clipsFolder() const
{
    if (m_projectPath.isEmpty())
        return autosaveFolder() + QStringLiteral("/clips");
    const QFileInfo info(m_projectPath);
    return info.absolutePath() + QLatin1Char('/') + info.completeBaseName() + QStringLiteral("_clips");
}

Status Workspace::saveProject(const QString& path)
{
    const QString absolute = QFileInfo(path).absoluteFilePath();
    // Content clips in the scratch folder move beside the project (every step of the history that
    // names one), so that the project reopens without the autosave folder.
    const QString scratch = QDir::cleanPath(autosaveFolder() + QStringLiteral("/clips")) + QLatin1Char('/');
    const QFileInfo info(absolute);
    const QString target = info.absolutePath() + QLatin1Char('/') + info.completeBaseName() + QStringLiteral("_clips");
    for (Entry& e : m_history) {
        if (!e.state.content.startsWith(scratch))
            continue;
        const QString moved = target + QLatin1Char('/') + QFileInfo(e.state.content).fileName();
        if (!QFileInfo::exists(moved)) {
            QDir().mkpath(target);
            if (!QFile::copy(e.state.content, moved))
                return makeError(
                    Error::Kind::Io, "cannot copy the content clip beside the project", toPath(e.state.content));
        }
        e.state.content = moved;
    }
    if (Status st = writeProject(state(), absolute); !st)
        return st;
    m_projectPath = absolute;
    m_cleanIndex = m_index;
    discardAutosave();
    emit historyChanged();
    return Ok {};
}

Status Workspace::openProject(const QString& path)
{
    Result<ProjectFile> read = readProject(path);
    if (!read)
        return read.error();
    reset(std::move(read->state));
    m_projectPath = QFileInfo(path).absoluteFilePath();
    emit historyChanged();
    return Ok {};
}

QString Workspace::autosaveFolder()
{
    const QString env = qEnvironmentVariable("MS_AUTOSAVE_DIR");
    if (!env.isEmpty())
        return QDir::cleanPath(env);
    return QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + QStringLiteral("/autosave");
}

void Workspace::setAutosaveEnabled(bool on, int delayMs)
{
    m_autosave = on;
    m_autosaveTimer->setInterval(delayMs);
    if (!on) {
        m_autosaveTimer->stop();
        discardAutosave();
    }
}

void Workspace::scheduleAutosave()
{
    if (!m_autosave)
        return;
    if (isModified())
        m_autosaveTimer->start();
    else
        discardAutosave(); // back to what the project file holds
}

bool Workspace::writeAutosave()
{
    m_autosaveTimer->stop();
    if (m_autosavePath.isEmpty()) {
        const QString folder = autosaveFolder();
        QDir().mkpath(folder);
        const QString base = folder + QLatin1Char('/') + kAutosavePrefix
            + QString::number(QCoreApplication::applicationPid()) + QLatin1Char('-')
            + QString::number(g_nextAutosave++);
        m_lock = std::make_unique<QLockFile>(base + QStringLiteral(".lock"));
        m_lock->setStaleLockTime(0); // only a dead process makes it stale, not its age
        if (!m_lock->tryLock(0)) {
            m_lock.reset();
            return false;
        }
        m_autosavePath = base + QStringLiteral(".json");
    }
    return writeText(m_autosavePath, projectJson(state(), {}, &m_projectPath, isModified())).ok();
}

void Workspace::discardAutosave()
{
    if (m_autosaveTimer)
        m_autosaveTimer->stop();
    if (!m_autosavePath.isEmpty())
        QFile::remove(m_autosavePath);
    m_autosavePath.clear();
    m_lock.reset(); // unlocks: removes the lock file
}

std::vector<Workspace::Leftover> Workspace::leftoverAutosaves()
{
    std::vector<Leftover> out;
    const QDir folder(autosaveFolder());
    for (const QFileInfo& f : folder.entryInfoList({ kAutosavePrefix + QStringLiteral("*.json") }, QDir::Files)) {
        // A live process holds the lock of its autosave; a crashed one's lock is stale (or gone).
        QLockFile lock(lockPathOf(f.absoluteFilePath()));
        lock.setStaleLockTime(0);
        if (!lock.tryLock(0))
            continue;
        lock.unlock();
        out.push_back({ f.absoluteFilePath(), f.lastModified() });
    }
    std::sort(out.begin(), out.end(), [](const Leftover& a, const Leftover& b) { return a.saved > b.saved; });
    return out;
}

void Workspace::removeLeftovers()
{
    for (const Leftover& l : leftoverAutosaves())
        QFile::remove(l.path);
}

Status Workspace::restoreAutosave(const QString& path)
{
    Result<ProjectFile> read = readProject(path);
    if (!read)
        return read.error();
    removeLeftovers();
    reset(read->state);
    m_projectPath = read->project;
    if (read->modified || m_projectPath.isEmpty())
        m_cleanIndex = -1; // unsaved changes, as before the crash
    emit historyChanged();
    scheduleAutosave();
    return Ok {};
}

} // namespace ms::session
