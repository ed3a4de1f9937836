#include "widgets/style_controller.h"

#include "io/clip_file.h"
#include "render/scene_view.h"
#include "widgets/export_dialog.h"
#include "widgets/message_bar.h"
#include "widgets/mix_panel.h"
#include "widgets/results_panel.h"
#include "widgets/session/workspace.h"
#include "widgets/session/workspace_stylizer.h"
#include "widgets/style_map_view.h"
#include "widgets/style_panel.h"
#include "widgets/view_sync.h"

#include <QDir>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

#include <algorithm>
#include <filesystem>

namespace ms::widgets {

StyleController::StyleController(session::Document& doc, render::SceneView& view, ViewSync& sync, const Panels& panels,
    ContentOpener openContent, QObject* parent)
    : QObject(parent)
    , m_doc(doc)
    , m_view(view)
    , m_sync(sync)
    , m_panels(panels)
    , m_openContent(std::move(openContent))
{
    m_runner = new session::StylizeRunner(this);
    m_workspace = new session::Workspace(this);
    m_workspace->setAutosaveEnabled(true);
    m_stylizer = new session::WorkspaceStylizer(m_runner, this);
    StylePanel* style = m_panels.style;

    // The docks and the workspace.
    connect(style, &StylePanel::changed, this, &StyleController::onPanelEdited);
    connect(style, &StylePanel::liveChanged, this, &StyleController::restyleLive);
    connect(m_workspace, &session::Workspace::changed, this, &StyleController::applyWorkspace);
    connect(m_panels.mix, &MixPanel::changed, this, &StyleController::onMixEdited);
    // The slots: library rows are taken here, dropped files by the panel itself (the content's are read).
    connect(style, &StylePanel::contentDropped, this, [this](const QStringList& files, int row) {
        if (row >= 0)
            setContentRow(row);
        else if (!files.isEmpty())
            m_contentBatch = m_openContent(files.front());
    });
    connect(style->referenceSlot(), &ClipSlot::dropped, this, [this](const QStringList& files, int row) {
        if (row >= 0 && row < m_doc.library().count())
            m_panels.style->setReferences({ m_doc.library().at(row).path });
        else if (!files.isEmpty())
            m_panels.style->setReferences(files);
    });
    connect(style->towardsReferenceSlot(), &ClipSlot::dropped, this, [this](const QStringList&, int row) {
        if (row >= 0 && row < m_doc.library().count())
            m_panels.style->setTowardsReferences({ m_doc.library().at(row).path });
    });
    for (ClipSlot* slot : { style->contentSlot(), style->referenceSlot(), style->towardsReferenceSlot() })
        connect(slot, &ClipSlot::refused, this, &StyleController::showError);
    // Clicking a clip on the style map makes it the reference (the source becomes Reference;
    // changed() restyles).
    connect(m_panels.map, &StyleMapPanel::clipActivated, this, [this](const QString& file) {
        m_panels.style->setReferences({ file });
        showStatus(tr("Style reference: %1").arg(QFileInfo(file).fileName()));
    });
    // The results' actions.
    connect(m_panels.results, &ResultsPanel::favouriteToggled, this, &StyleController::toggleFavourite);
    connect(m_panels.results, &ResultsPanel::rerollRequested, this, &StyleController::rerollSample);
    connect(m_panels.results, &ResultsPanel::useAsContentRequested, this, &StyleController::useAsContent);

    // The jobs.
    connect(m_stylizer, &session::WorkspaceStylizer::busyChanged, style, &StylePanel::setBusy);
    connect(m_runner, &session::StylizeRunner::labelsReady, this, &StyleController::onLabelsReady);
    connect(m_stylizer, &session::WorkspaceStylizer::finished, this, &StyleController::onStylized);
    connect(m_runner, &session::StylizeRunner::updated, this,
        [this](int, const std::vector<session::StylizeResult>& results, double seconds) {
            onLiveUpdated(results, seconds);
        });
    connect(m_runner, &session::StylizeRunner::failed, this, [this](int, const QString& message) {
        m_panels.style->setStatus(tr("Stylizing failed: %1").arg(message));
        m_panels.messages->showMessage(tr("Stylizing failed: %1").arg(message), MessageBar::Kind::Error);
    });
    // The first time the cameras follow the figures, they are framed where they are once shown.
    connect(&m_sync, &ViewSync::synced, this, [this] {
        if (m_frameWhenSynced) {
            m_frameWhenSynced = false;
            m_view.frameAll();
        }
    });
}

StyleController::~StyleController() = default;

void StyleController::start(const Start& options)
{
    if (options.content.isEmpty())
        return;
    session::WorkspaceState s = m_workspace->state();
    session::StyleSettings& style = s.style;
    if (options.samples > 0)
        style.samples = options.samples;
    if (options.seed >= 0)
        style.seed = static_cast<unsigned long long>(options.seed);
    if (options.strength >= 0)
        style.strength = options.strength;
    style.cleanup = options.cleanup;
    if (!options.references.isEmpty()) {
        style.source = session::StyleSettings::Source::Reference;
        style.references.clear();
        for (const QString& r : options.references)
            style.references << QFileInfo(r).absoluteFilePath();
    } else if (options.prior) {
        style.source = session::StyleSettings::Source::Prior;
    } else if (!options.label.isEmpty()) {
        style.source = session::StyleSettings::Source::Label;
        style.label = options.label;
    }
    s.content = QFileInfo(options.content).absoluteFilePath();
    s.mix = options.mix;
    session::resetSeeds(s);
    m_workspace->reset(s);
}

void StyleController::preloadLabels()
{
    if (!m_preloaded) {
        m_preloaded = true;
        m_runner->preload();
    }
}

void StyleController::contentLoaded(int row)
{
    m_contentBatch = -1;
    const QString path = QFileInfo(m_doc.library().at(row).path).absoluteFilePath();
    if (path == m_loadingContent) { // the workspace's content, read
        m_loadingContent.clear();
        ensureContent();
        restyle();
    } else { // a file dropped on the content slot: the user's change
        setContentRow(row);
    }
}

void StyleController::contentFailed()
{
    m_contentBatch = -1;
    m_loadingContent.clear();
    m_panels.style->setStatus(tr("The content clip could not be read."));
}

void StyleController::showStatus(const QString& text)
{
    m_panels.status->showMessage(text);
}

void StyleController::showError(const QString& text)
{
    m_panels.messages->showMessage(text, MessageBar::Kind::Error);
    m_panels.status->showMessage(text);
}

// --- The docks and the workspace -----------------------------------------------------------------

// What the dock shows now, as the workspace's next state; the key names the one parameter changed so
// that a drag or typed digits make one undo step.
void StyleController::onPanelEdited()
{
    if (m_applying)
        return;
    session::WorkspaceState s = m_workspace->state();
    session::StyleSettings shown = m_panels.style->settings();
    // Labels the dock cannot show yet (the model is loading) stay as they are.
    if (shown.label.isEmpty())
        shown.label = s.style.label;
    if (shown.towardsLabel.isEmpty())
        shown.towardsLabel = s.style.towardsLabel;
    // A weight the sliders show at the same step keeps its exact value (from a project, say).
    if (session::sameWeight(shown.strength, s.style.strength))
        shown.strength = s.style.strength;
    if (session::sameWeight(shown.towardsWeight, s.style.towardsWeight))
        shown.towardsWeight = s.style.towardsWeight;
    const QStringList keys = session::changedSettings(s.style, shown);
    const bool reseed = s.style.samples != shown.samples || s.style.seed != shown.seed;
    s.style = shown;
    if (reseed)
        session::resetSeeds(s); // a new seed or count: every sample from seed + i again
    m_workspace->edit(s, keys.size() == 1 ? keys.front() : QString());
}

// The dock's choice as the workspace's next state (one undo step); applyWorkspace() remakes the mix.
void StyleController::onMixEdited()
{
    if (m_applying)
        return;
    session::WorkspaceState s = m_workspace->state();
    s.mix = m_panels.mix->bodyMix();
    m_workspace->edit(s);
}

// The workspace's state into the docks (their signals blocked), then the content and the results.
void StyleController::applyWorkspace()
{
    const session::WorkspaceState& s = m_workspace->state();
    {
        m_applying = true;
        m_panels.style->setSettings(s.style);
        m_panels.mix->setBodyMix(s.mix);
        m_applying = false;
    }
    ensureContent();
    restyle();
    showResultsList();
}

void StyleController::onLabelsReady(const QStringList& labels)
{
    {
        const QSignalBlocker block(m_panels.style);
        m_panels.style->setLabels(labels);
    }
    session::WorkspaceState s = m_workspace->state();
    if (s.style.label.isEmpty() && !labels.isEmpty()) {
        s.style.label = labels.front(); // what the dock shows first: not a user's change
        m_workspace->amend(s); // applies and restyles
        return;
    }
    // A known label restyled already (the job loads the model itself): only the dock follows.
    if (!s.style.label.isEmpty()) {
        const QSignalBlocker block(m_panels.style);
        if (!m_panels.style->setLabel(s.style.label))
            m_panels.messages->showMessage(
                tr("The model has no style label '%1'").arg(s.style.label), MessageBar::Kind::Error);
    }
}

void StyleController::showResultsList()
{
    const session::WorkspaceState& s = m_workspace->state();
    // Every result is of the one content: the list names them without it (a narrow dock would clip
    // the style and the seed, the part that tells them apart).
    const QString common = QFileInfo(m_contentPath).completeBaseName() + QStringLiteral(" \u00b7 ");
    auto shortName = [&common](QString name) {
        const bool star = name.startsWith(QStringLiteral("\u2605 "));
        if (star)
            name.remove(0, 2);
        if (name.startsWith(common))
            name.remove(0, common.size());
        return name;
    };
    std::vector<ResultsPanel::Row> samples, favourites;
    for (std::size_t i = 0; i < m_results.size(); ++i)
        samples.push_back({ shortName(m_results[i].clip.path),
            i < s.seeds.size() && session::favouriteIndex(s, session::favouriteOf(s, int(i))) >= 0 });
    for (const session::StylizeResult& r : m_favouriteResults)
        favourites.push_back({ shortName(r.clip.path), true });
    m_panels.results->setResults(samples, favourites);
}

// --- The content ---------------------------------------------------------------------------------

bool StyleController::setContentRow(int row)
{
    if (row < 0 || row >= m_doc.library().count())
        return false;
    session::WorkspaceState s = m_workspace->state();
    const QString path = QFileInfo(m_doc.library().at(row).path).absoluteFilePath();
    if (s.content == path) { // the same file: this row's clip, restyled
        attachContent(row);
        restyle();
        return true;
    }
    s.content = path;
    m_workspace->edit(s); // applyWorkspace() shows it
    return true;
}

// The content the workspace names: shown when it is in the library, else read (once).
void StyleController::ensureContent()
{
    const QString want = m_workspace->state().content;
    if (want.isEmpty()) {
        if (m_contentClip) {
            m_stylizer->cancel();
            removeResults();
            m_contentClip.reset();
            m_contentPath.clear();
            m_panels.style->setContentName(QString());
            showResultsList();
        }
        return;
    }
    if (want == m_contentPath && m_contentClip)
        return;
    for (int row = 0; row < m_doc.library().count(); ++row)
        if (QFileInfo(m_doc.library().at(row).path).absoluteFilePath() == want) {
            attachContent(row);
            return;
        }
    if (m_loadingContent == want)
        return;
    m_loadingContent = want;
    m_contentBatch = m_openContent(want);
    m_panels.style->setStatus(tr("Reading %1...").arg(QFileInfo(want).fileName()));
}

void StyleController::attachContent(int row)
{
    const std::shared_ptr<const io::Clip> clip = m_doc.library().at(row).clip; // rows move below
    if (clip != m_contentClip) {
        m_stylizer->cancel();
        removeResults();
        showResultsList();
    }
    const bool newContent = clip != m_contentClip;
    const int contentRow = m_doc.library().rowOf(clip.get());
    m_contentClip = m_doc.library().at(contentRow).clip;
    m_contentPath = QFileInfo(m_doc.library().at(contentRow).path).absoluteFilePath();
    m_panels.style->setContentName(QFileInfo(m_contentPath).fileName());
    showStyleLayout();
    if (newContent)
        m_view.frameAll(); // another clip, elsewhere on the floor: the cameras kept only for restyles
}

bool StyleController::showsStyling(int cell) const
{
    for (int row : m_doc.library().rowsIn(cell)) {
        const io::Clip* clip = m_doc.library().at(row).clip.get();
        if (clip == m_contentClip.get() || clip == m_mixClip
            || std::find(m_resultClips.begin(), m_resultClips.end(), clip) != m_resultClips.end())
            return true;
    }
    return false;
}

// --- The restyle routes --------------------------------------------------------------------------

void StyleController::restyle()
{
    const session::WorkspaceState& s = m_workspace->state();
    if (!readyToStyle(s.style, true))
        return;
    m_restyleTimer.start();
    m_stylizer->run(s, m_contentPath, m_contentClip); // may finish at once: everything kept
    if (m_stylizer->busy())
        m_panels.style->setStatus(tr("Restyling..."));
}

// While the strength or towards slider is dragged: the shown samples with the dock's two weights,
// on the runner's live path (not an undo step: the release is). Only a plain set of samples (seed
// + i, none re-rolled) with its results shown and nothing else running updates live; otherwise
// the release restyles.
void StyleController::restyleLive()
{
    if (m_results.empty() || m_stylizer->busy())
        return;
    session::WorkspaceState s = m_workspace->state();
    s.style.strength = m_panels.style->strength();
    s.style.towardsWeight = m_panels.style->towardsWeight();
    if (!readyToStyle(s.style, false))
        return;
    for (std::size_t i = 0; i < s.seeds.size(); ++i)
        if (s.seeds[i] != s.style.seed + i || (i < s.sampleAll.size() && s.sampleAll[i]))
            return;
    if (int(m_results.size()) != s.style.samples)
        return;
    m_restyleTimer.start();
    m_runner->requestLive(session::WorkspaceStylizer::requestFor(
        s.style, m_contentPath, m_contentClip, s.style.seed, s.style.samples, false));
}

// Whether `style` can run on the current content; else says what is missing (and, with `full`,
// fills in a label from before the labels came or starts loading them).
bool StyleController::readyToStyle(const session::StyleSettings& style, bool full)
{
    const session::WorkspaceState& s = m_workspace->state();
    StylePanel* panel = m_panels.style;
    if (s.content.isEmpty() || !m_contentClip || m_contentPath != s.content) {
        if (full && m_loadingContent.isEmpty())
            panel->setStatus(tr("Drop a content clip on the content slot."));
        return false;
    }
    switch (style.source) {
    case session::StyleSettings::Source::Reference:
        if (style.references.isEmpty()) {
            if (full)
                m_stylizer->cancel();
            panel->setStatus(tr("Drop reference clips or a folder on the reference slot."));
            return false;
        }
        if (style.interpolate && style.towardsReferences.isEmpty()) {
            if (full)
                m_stylizer->cancel();
            panel->setStatus(tr("Drop the second reference clips on the 'Towards' slot."));
            return false;
        }
        break;
    case session::StyleSettings::Source::Label:
        if (style.label.isEmpty()) {
            if (!full)
                return false;
            if (!m_runner->labels().isEmpty()) { // a state from before the labels came (undone to)
                session::WorkspaceState filled = s;
                filled.style.label = m_runner->labels().front();
                m_workspace->amend(filled); // comes back here
                return false;
            }
            panel->setStatus(tr("Loading the style labels..."));
            preloadLabels();
            return false; // labelsReady fills the list and comes back here
        }
        if (style.interpolate && style.towardsLabel.isEmpty()) {
            panel->setStatus(tr("Choose the second label to interpolate towards."));
            return false;
        }
        break;
    case session::StyleSettings::Source::Prior: break;
    }
    return true;
}

bool StyleController::restyling() const
{
    return m_stylizer->busy() || m_runner->busy() || !m_loadingContent.isEmpty();
}

void StyleController::onStylized(const session::WorkspaceResults& results, double seconds)
{
    // After a drag the release's samples take the live ones' places (favourites stay).
    const bool inPlace = m_liveShown && sameFavourites(results.favourites) && replaceResults(results.samples);
    m_liveShown = false;
    if (!inPlace) {
        m_sync.hold(); // the view sees the new results in place of the old, not an empty grid between
        removeResults();
        m_results = results.samples;
        m_favouriteResults = results.favourites;
        for (const std::vector<session::StylizeResult>* list : { &m_results, &m_favouriteResults })
            for (const session::StylizeResult& r : *list) {
                m_doc.library().add(r.clip);
                m_resultClips.push_back(r.clip.clip.get());
            }
        m_panels.mix->setSampleCount(int(m_results.size()));
        m_panels.mix->setFavouriteCount(int(m_favouriteResults.size()));
        updateMix(false);
        showStyleLayout();
        m_sync.release();
    }
    showResultsList();
    std::vector<session::StylizeResult> marked = m_results;
    marked.insert(marked.end(), m_favouriteResults.begin(), m_favouriteResults.end());
    m_panels.map->setResults(marked);
    m_lastRestyleSeconds = m_restyleTimer.isValid() ? double(m_restyleTimer.nsecsElapsed()) * 1e-9 : seconds;
    const QString text = tr("%n sample(s) in %1 s (stylizer %2 s)", nullptr, int(m_results.size()))
                             .arg(m_lastRestyleSeconds, 0, 'f', 2)
                             .arg(seconds, 0, 'f', 2);
    m_panels.style->setStatus(text);
    showStatus(text);
    // A success after a failure (a refused drop, a failed restyle): the newest action worked.
    if (m_panels.messages->isVisible() && m_panels.messages->kind() == MessageBar::Kind::Error)
        m_panels.messages->hide();
}

void StyleController::onLiveUpdated(const std::vector<session::StylizeResult>& results, double seconds)
{
    if (!replaceResults(results))
        return; // the shown samples changed meanwhile: the release restyles
    m_liveShown = true;
    ++m_liveUpdatesShown;
    m_lastRestyleSeconds = m_restyleTimer.isValid() ? double(m_restyleTimer.nsecsElapsed()) * 1e-9 : seconds;
    m_panels.style->setStatus(
        tr("Live: %n sample(s) in %1 ms", nullptr, int(results.size())).arg(seconds * 1000, 0, 'f', 0));
}

bool StyleController::sameFavourites(const std::vector<session::StylizeResult>& favourites) const
{
    if (favourites.size() != m_favouriteResults.size())
        return false;
    for (std::size_t i = 0; i < favourites.size(); ++i)
        if (favourites[i].clip.clip != m_favouriteResults[i].clip.clip)
            return false;
    return true;
}

// The samples are the first entries of m_resultClips, the favourites after them.
bool StyleController::replaceResults(const std::vector<session::StylizeResult>& results)
{
    if (results.empty() || results.size() != m_results.size() || m_resultClips.size() < results.size())
        return false;
    session::ClipLibrary& library = m_doc.library();
    for (std::size_t i = 0; i < results.size(); ++i)
        if (library.rowOf(m_resultClips[i]) < 0)
            return false;
    for (std::size_t i = 0; i < results.size(); ++i) {
        const int row = library.rowOf(m_resultClips[i]);
        library.replace(row, results[i].clip);
        m_resultClips[i] = results[i].clip.clip.get();
    }
    m_results = results;
    replaceMix();
    return true;
}

void StyleController::removeResults()
{
    for (const io::Clip* clip : m_resultClips) {
        const int row = m_doc.library().rowOf(clip);
        if (row >= 0)
            m_doc.library().remove(row);
    }
    m_resultClips.clear();
    m_results.clear();
    m_favouriteResults.clear();
    m_liveShown = false;
    removeMix();
}

// The content in viewport 1 and the results in the next ones, the grid grown to fit.
void StyleController::showStyleLayout()
{
    session::ClipLibrary& library = m_doc.library();
    const int contentRow = library.rowOf(m_contentClip.get());
    if (contentRow < 0)
        return;
    std::vector<const io::Clip*> shown = m_resultClips;
    if (m_mixClip)
        shown.push_back(m_mixClip); // after the samples
    std::vector<int> rows;
    for (const io::Clip* clip : shown)
        rows.push_back(library.rowOf(clip));
    const bool following = m_doc.options().followRoot();
    m_doc.showComparison(contentRow, rows);
    if (m_doc.options().followRoot() != following) { // the figures where they are, once shown
        if (m_sync.held())
            m_frameWhenSynced = true;
        else
            m_view.frameAll();
    }
}

// --- The body mix --------------------------------------------------------------------------------

void StyleController::removeMix()
{
    if (m_mixClip) {
        const int row = m_doc.library().rowOf(m_mixClip);
        if (row >= 0)
            m_doc.library().remove(row);
    }
    m_mixClip = nullptr;
    m_mix.reset();
}

// The mix made again from the shown results, in its own viewport (live updates: no new layout).
void StyleController::replaceMix()
{
    const session::BodyMix& mix = m_workspace->state().mix;
    const int row = m_mixClip ? m_doc.library().rowOf(m_mixClip) : -1;
    if (row < 0 || !mix.enabled || !m_contentClip)
        return;
    Result<session::StylizeResult> r = m_mixer.mix(m_contentPath, m_contentClip, m_results, mix, m_favouriteResults);
    if (!r)
        return; // the release's full update says why
    m_mix = std::move(r).value();
    m_doc.library().replace(row, m_mix->clip);
    m_mixClip = m_mix->clip.clip.get();
}

void StyleController::updateMix(bool relayout)
{
    removeMix();
    const session::BodyMix& mix = m_workspace->state().mix;
    m_panels.mix->setStatus(QString());
    if (mix.enabled && m_contentClip) {
        Result<session::StylizeResult> r
            = m_mixer.mix(m_contentPath, m_contentClip, m_results, mix, m_favouriteResults);
        if (r) {
            m_mix = std::move(r).value();
            m_doc.library().add(m_mix->clip);
            m_mixClip = m_mix->clip.clip.get();
        } else {
            m_panels.mix->setStatus(session::printable(toDisplayString(r.error())));
        }
    }
    if (relayout)
        showStyleLayout();
}

// --- The results' actions ------------------------------------------------------------------------

void StyleController::undo()
{
    m_workspace->undo();
}

void StyleController::redo()
{
    m_workspace->redo();
}

void StyleController::toggleFavourite(session::ResultRef result)
{
    const session::WorkspaceState& s = m_workspace->state();
    if (result.kind == session::ResultRef::Kind::Sample && result.index >= 0 && result.index < int(s.seeds.size()))
        m_workspace->edit(session::withFavouriteToggled(s, result.index));
    else if (result.kind == session::ResultRef::Kind::Favourite)
        m_workspace->edit(session::withoutFavourite(s, result.index));
}

void StyleController::rerollSample(int sample)
{
    const session::WorkspaceState& s = m_workspace->state();
    if (sample >= 0 && sample < int(s.seeds.size()))
        m_workspace->edit(session::rerolled(s, sample));
}

bool StyleController::useAsContent(session::ResultRef result)
{
    const std::vector<session::StylizeResult>* list = result.kind == session::ResultRef::Kind::Sample ? &m_results
        : result.kind == session::ResultRef::Kind::Favourite ? &m_favouriteResults
                                                             : nullptr;
    if (!list || result.index < 0 || result.index >= int(list->size()))
        return false;
    const session::StylizeResult& r = (*list)[std::size_t(result.index)];
    // A file of its own (not overwriting an earlier one), so that the project can reopen it.
    const QString folder = m_workspace->clipsFolder();
    QDir().mkpath(folder);
    QString path = folder + QLatin1Char('/') + r.fileStem + r.extension;
    for (int n = 2; QFileInfo::exists(path); ++n)
        path = folder + QLatin1Char('/') + r.fileStem + QStringLiteral("_%1").arg(n) + r.extension;
    io::Clip clip = *r.clip.clip;
    clip.sourcePath = m_contentClip ? m_contentClip->sourcePath : std::filesystem::path();
    if (Status st = io::writeClip(clip, std::filesystem::path(QFile::encodeName(path).toStdString())); !st) {
        const QString message = session::printable(toDisplayString(st.error()));
        m_panels.messages->showMessage(tr("Could not keep the result: %1").arg(message), MessageBar::Kind::Error);
        return false;
    }
    session::WorkspaceState s = m_workspace->state();
    s.content = QFileInfo(path).absoluteFilePath();
    m_workspace->edit(s);
    showStatus(tr("%1 is the content now").arg(r.clip.path));
    return true;
}

void StyleController::showResultMenu(int cell, const QPoint& globalPos)
{
    const int index = cell - 1; // viewport 1 holds the content
    const int samples = int(m_results.size());
    if (index < 0 || index >= samples + int(m_favouriteResults.size()))
        return;
    const session::ResultRef ref = index < samples
        ? session::ResultRef { session::ResultRef::Kind::Sample, index }
        : session::ResultRef { session::ResultRef::Kind::Favourite, index - samples };
    QMenu menu(m_panels.window);
    menu.setObjectName(QStringLiteral("resultMenu"));
    const bool kept = ref.kind == session::ResultRef::Kind::Favourite
        || session::favouriteIndex(m_workspace->state(), session::favouriteOf(m_workspace->state(), index)) >= 0;
    menu.addAction(kept ? tr("Drop Favourite") : tr("Keep as Favourite"), this, [this, ref] { toggleFavourite(ref); });
    if (ref.kind == session::ResultRef::Kind::Sample)
        menu.addAction(tr("Re-roll"), this, [this, ref] { rerollSample(ref.index); });
    menu.addAction(tr("Use as Content"), this, [this, ref] { useAsContent(ref); });
    menu.exec(globalPos);
}

// --- Export --------------------------------------------------------------------------------------

std::vector<const session::StylizeResult*> StyleController::exportableResults() const
{
    std::vector<const session::StylizeResult*> out;
    for (const std::vector<session::StylizeResult>* list : { &m_results, &m_favouriteResults })
        for (const session::StylizeResult& r : *list)
            out.push_back(&r);
    if (m_mix)
        out.push_back(&*m_mix);
    return out;
}

bool StyleController::exportResults(const QString& dir, const QString& extension, const std::vector<int>& which)
{
    const std::vector<const session::StylizeResult*> all = exportableResults();
    std::vector<const session::StylizeResult*> chosen;
    if (which.empty())
        chosen = all;
    for (int i : which)
        if (i >= 0 && i < int(all.size()))
            chosen.push_back(all[std::size_t(i)]);
    if (chosen.empty())
        return false;
    // A favourite of a shown sample is the same result under the same name: written once. Two
    // different results that would share a name (another strength, the clean-up) get _2, _3, ...
    std::vector<std::filesystem::path> paths;
    std::vector<const session::StylizeResult*> written;
    int sameAsAnother = 0;
    QStringList existing;
    const std::filesystem::path folder(QFile::encodeName(dir).toStdString());
    for (const session::StylizeResult* r : chosen) {
        const QString ext = extension.isEmpty() ? r->extension : extension;
        std::filesystem::path path = folder / QFile::encodeName(r->fileStem + ext).toStdString();
        const auto taken = std::find(paths.begin(), paths.end(), path);
        if (taken != paths.end()) {
            const session::StylizeResult* other = written[std::size_t(taken - paths.begin())];
            if (other->clip.sameResult(r->clip) && other->clip.clip->frameCount == r->clip.clip->frameCount) {
                ++sameAsAnother;
                continue;
            }
            for (int n = 2; std::find(paths.begin(), paths.end(), path) != paths.end(); ++n)
                path = folder / QFile::encodeName(r->fileStem + QStringLiteral("_%1").arg(n) + ext).toStdString();
        }
        paths.push_back(path);
        written.push_back(r);
        if (std::filesystem::exists(paths.back()))
            existing << QString::fromStdString(paths.back().filename().string());
    }
    chosen = written;
    if (!existing.isEmpty()) {
        QMessageBox box(QMessageBox::Question, tr("Export Results"),
            tr("%n file(s) already exist in %1:\n%2\nOverwrite them?", nullptr, int(existing.size()))
                .arg(dir, existing.join(QLatin1Char('\n'))),
            QMessageBox::Yes | QMessageBox::Cancel, m_panels.window);
        box.setObjectName(QStringLiteral("overwriteResultsQuestion"));
        box.setDefaultButton(QMessageBox::Cancel);
        if (box.exec() != QMessageBox::Yes)
            return false;
    }
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    QStringList formats;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        io::Clip clip = *chosen[i]->clip.clip;
        clip.sourcePath = m_contentClip ? m_contentClip->sourcePath : std::filesystem::path();
        if (Status st = io::writeClip(clip, paths[i]); !st) { // through a temporary: atomic
            const QString message = session::printable(toDisplayString(st.error()));
            m_panels.messages->showMessage(tr("Export failed: %1").arg(message), MessageBar::Kind::Error);
            showStatus(tr("Export failed after %n file(s): %1", nullptr, int(i)).arg(message));
            return false;
        }
        const std::string_view name = io::toString(io::formatFromPath(paths[i]));
        const QString format = QString::fromUtf8(name.data(), qsizetype(name.size()));
        if (!formats.contains(format))
            formats << format;
    }
    QString text
        = tr("Wrote %n file(s) as %1 to %2", nullptr, int(paths.size())).arg(formats.join(QStringLiteral(", ")), dir);
    if (sameAsAnother > 0)
        text += tr(" (%n favourite(s) the same as a sample, written once)", nullptr, sameAsAnother);
    showStatus(text);
    return true;
}

void StyleController::openExportDialog(bool activeOnly)
{
    const std::vector<const session::StylizeResult*> results = exportableResults();
    if (results.empty()) {
        showStatus(tr("No results to export: drop a content clip on the style panel first."));
        return;
    }
    int active = -1;
    if (activeOnly) {
        for (int row : m_doc.library().rowsIn(m_view.activeCell()))
            for (std::size_t i = 0; i < results.size(); ++i)
                if (results[i]->clip.clip == m_doc.library().at(row).clip)
                    active = int(i);
        if (active < 0) {
            showStatus(tr("Viewport %1 shows no result to export.").arg(m_view.activeCell() + 1));
            return;
        }
    }
    std::vector<ExportDialog::Item> items;
    for (std::size_t i = 0; i < results.size(); ++i)
        items.push_back({ results[i]->clip.path, results[i]->fileStem, !activeOnly || int(i) == active });
    QSettings settings;
    ExportDialog dialog(items,
        settings.value(QStringLiteral("lastExportFormat"), results.front()->extension).toString(),
        settings.value(QStringLiteral("lastExportDir")).toString(), m_panels.window);
    if (dialog.exec() != QDialog::Accepted)
        return;
    settings.setValue(QStringLiteral("lastExportDir"), dialog.folder());
    settings.setValue(QStringLiteral("lastExportFormat"), dialog.extension());
    exportResults(dialog.folder(), dialog.extension(), dialog.checkedItems());
}

} // namespace ms::widgets
