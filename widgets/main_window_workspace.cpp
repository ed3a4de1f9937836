// MainWindow's workspace side: the Edit menu and the project actions, the style dock <-> workspace
// round trip, the results' actions, project files and the autosave offer (kept apart from
// main_window.cpp, which lays out the window).

#include "widgets/main_window.h"

#include "io/clip_file.h"
#include "widgets/document/workspace.h"
#include "widgets/document/workspace_stylizer.h"
#include "widgets/message_bar.h"
#include "widgets/mix_panel.h"
#include "widgets/results_panel.h"
#include "widgets/style_panel.h"

#include <QAction>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLocale>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

#include <algorithm>
#include <filesystem>

namespace ms::widgets {

// --- The workspace -------------------------------------------------------------------------------

void MainWindow::buildWorkspaceMenus(QDockWidget* results)
{
    // File: the project actions after Open Recent; Edit (undo, redo) between File and View.
    QMenu* file = menuBar()->actions().at(0)->menu();
    QAction* before = m_recentMenu->menuAction();
    const QList<QAction*> fileActions = file->actions();
    const int recentAt = int(fileActions.indexOf(before));
    if (recentAt >= 0 && recentAt + 1 < fileActions.size())
        before = fileActions.at(recentAt + 1);
    QAction* openProject = new QAction(tr("Open &Project..."), this);
    openProject->setObjectName(QStringLiteral("openProjectAction"));
    openProject->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
    connect(openProject, &QAction::triggered, this, &MainWindow::onOpenProjectTriggered);
    QAction* save = new QAction(tr("&Save Project"), this);
    save->setObjectName(QStringLiteral("saveProjectAction"));
    save->setShortcut(QKeySequence::Save);
    connect(save, &QAction::triggered, this, [this] { onSaveProjectTriggered(false); });
    QAction* saveAs = new QAction(tr("Save Project &As..."), this);
    saveAs->setObjectName(QStringLiteral("saveProjectAsAction"));
    saveAs->setShortcut(QKeySequence::SaveAs);
    connect(saveAs, &QAction::triggered, this, [this] { onSaveProjectTriggered(true); });
    file->insertSeparator(before);
    file->insertActions(before, { openProject, save, saveAs });
    file->insertSeparator(before);

    auto* edit = new QMenu(tr("&Edit"), this);
    m_undoAction = edit->addAction(tr("&Undo"), this, &MainWindow::undo);
    m_undoAction->setObjectName(QStringLiteral("undoAction"));
    m_undoAction->setShortcut(QKeySequence::Undo);
    m_redoAction = edit->addAction(tr("&Redo"), this, &MainWindow::redo);
    m_redoAction->setObjectName(QStringLiteral("redoAction"));
    m_redoAction->setShortcut(QKeySequence::Redo);
    const QList<QAction*> menus = menuBar()->actions();
    menuBar()->insertMenu(menus.size() > 1 ? menus.at(1) : nullptr, edit);
    if (menus.size() > 1)
        menus.at(1)->menu()->addAction(results->toggleViewAction()); // View
}

void MainWindow::undo()
{
    m_workspace->undo();
}

void MainWindow::redo()
{
    m_workspace->redo();
}

// What the dock shows now, as the workspace's next state; the key names the one parameter changed so
// that a drag or typed digits make one undo step.
void MainWindow::onPanelEdited()
{
    if (m_applying)
        return;
    document::WorkspaceState s = m_workspace->state();
    document::StyleSettings shown = m_stylePanel->settings();
    // Labels the dock cannot show yet (the model is loading) stay as they are.
    if (shown.label.isEmpty())
        shown.label = s.style.label;
    if (shown.towardsLabel.isEmpty())
        shown.towardsLabel = s.style.towardsLabel;
    // A weight the sliders show at the same step keeps its exact value (from a project, say).
    if (document::sameWeight(shown.strength, s.style.strength))
        shown.strength = s.style.strength;
    if (document::sameWeight(shown.towardsWeight, s.style.towardsWeight))
        shown.towardsWeight = s.style.towardsWeight;
    const QStringList keys = document::changedSettings(s.style, shown);
    const bool reseed = s.style.samples != shown.samples || s.style.seed != shown.seed;
    s.style = shown;
    if (reseed)
        document::resetSeeds(s); // a new seed or count: every sample from seed + i again
    m_workspace->edit(s, keys.size() == 1 ? keys.front() : QString());
}

// The workspace's state into the dock (its signals blocked), then the content and the results.
void MainWindow::applyWorkspace()
{
    const document::WorkspaceState& s = m_workspace->state();
    {
        m_applying = true;
        m_stylePanel->setSettings(s.style);
        m_mixPanel->setBodyMix(s.mix);
        m_applying = false;
    }
    ensureContent();
    restyle();
    showResultsList();
}

void MainWindow::updateTitle()
{
    setWindowTitle(tr("%1[*] - MotionStyle Studio").arg(m_workspace->projectName()));
    setWindowModified(m_workspace->isModified());
    if (m_undoAction) {
        m_undoAction->setEnabled(m_workspace->canUndo());
        m_redoAction->setEnabled(m_workspace->canRedo());
    }
}

void MainWindow::showResultsList()
{
    const document::WorkspaceState& s = m_workspace->state();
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
            i < s.seeds.size() && document::favouriteIndex(s, document::favouriteOf(s, int(i))) >= 0 });
    for (const document::StylizeResult& r : m_favouriteResults)
        favourites.push_back({ shortName(r.clip.path), true });
    m_resultsPanel->setResults(samples, favourites);
}

void MainWindow::toggleFavourite(document::ResultRef result)
{
    const document::WorkspaceState& s = m_workspace->state();
    if (result.kind == document::ResultRef::Kind::Sample && result.index >= 0 && result.index < int(s.seeds.size()))
        m_workspace->edit(document::withFavouriteToggled(s, result.index));
    else if (result.kind == document::ResultRef::Kind::Favourite)
        m_workspace->edit(document::withoutFavourite(s, result.index));
}

void MainWindow::rerollSample(int sample)
{
    const document::WorkspaceState& s = m_workspace->state();
    if (sample >= 0 && sample < int(s.seeds.size()))
        m_workspace->edit(document::rerolled(s, sample));
}

bool MainWindow::useAsContent(document::ResultRef result)
{
    const std::vector<document::StylizeResult>* list = result.kind == document::ResultRef::Kind::Sample ? &m_results
        : result.kind == document::ResultRef::Kind::Favourite ? &m_favouriteResults
                                                              : nullptr;
    if (!list || result.index < 0 || result.index >= int(list->size()))
        return false;
    const document::StylizeResult& r = (*list)[std::size_t(result.index)];
    // A file of its own (not overwriting an earlier one), so that the project can reopen it.
    const QString folder = m_workspace->clipsFolder();
    QDir().mkpath(folder);
    QString path = folder + QLatin1Char('/') + r.fileStem + r.extension;
    for (int n = 2; QFileInfo::exists(path); ++n)
        path = folder + QLatin1Char('/') + r.fileStem + QStringLiteral("_%1").arg(n) + r.extension;
    io::Clip clip = *r.clip.clip;
    clip.sourcePath = m_contentClip ? m_contentClip->sourcePath : std::filesystem::path();
    if (Status st = io::writeClip(clip, std::filesystem::path(QFile::encodeName(path).toStdString())); !st) {
        const QString message = document::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not keep the result: %1").arg(message), MessageBar::Kind::Error);
        return false;
    }
    document::WorkspaceState s = m_workspace->state();
    s.content = QFileInfo(path).absoluteFilePath();
    m_workspace->edit(s);
    statusBar()->showMessage(tr("%1 is the content now").arg(r.clip.path));
    return true;
}

bool MainWindow::saveProject(const QString& path)
{
    if (Status st = m_workspace->saveProject(path); !st) {
        const QString message = document::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not save the project: %1").arg(message), MessageBar::Kind::Error);
        statusBar()->showMessage(tr("Could not save the project: %1").arg(message));
        return false;
    }
    statusBar()->showMessage(tr("Saved %1").arg(m_workspace->projectPath()));
    return true;
}

bool MainWindow::openProject(const QString& path)
{
    if (Status st = m_workspace->openProject(path); !st) {
        m_lastError = document::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not open the project: %1").arg(m_lastError), MessageBar::Kind::Error);
        statusBar()->showMessage(tr("Could not open the project: %1").arg(m_lastError));
        return false;
    }
    m_lastError.clear();
    statusBar()->showMessage(tr("Opened %1").arg(m_workspace->projectPath()));
    return true;
}

void MainWindow::onSaveProjectTriggered(bool saveAs)
{
    QString path = m_workspace->projectPath();
    if (saveAs || path.isEmpty()) {
        QSettings settings;
        path = QFileDialog::getSaveFileName(this, tr("Save Project"),
            settings.value(QStringLiteral("lastProjectDir")).toString(),
            tr("MotionStyle projects (*.%1)").arg(QLatin1String(document::kProjectSuffix)));
        if (path.isEmpty())
            return;
        if (QFileInfo(path).suffix().isEmpty())
            path += QLatin1Char('.') + QLatin1String(document::kProjectSuffix);
        settings.setValue(QStringLiteral("lastProjectDir"), QFileInfo(path).absolutePath());
    }
    saveProject(path);
}

void MainWindow::onOpenProjectTriggered()
{
    if (!maybeKeepChanges())
        return;
    QSettings settings;
    const QString path = QFileDialog::getOpenFileName(this, tr("Open Project"),
        settings.value(QStringLiteral("lastProjectDir")).toString(),
        tr("MotionStyle projects (*.%1);;All files (*)").arg(QLatin1String(document::kProjectSuffix)));
    if (path.isEmpty())
        return;
    settings.setValue(QStringLiteral("lastProjectDir"), QFileInfo(path).absolutePath());
    openProject(path);
}

bool MainWindow::maybeKeepChanges()
{
    if (!m_workspace->isModified() || m_workspace->state().content.isEmpty())
        return true;
    QMessageBox box(QMessageBox::Question, tr("Unsaved Changes"),
        tr("Save the changes to %1?").arg(m_workspace->projectName()),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
    box.setObjectName(QStringLiteral("unsavedChangesQuestion"));
    box.setDefaultButton(QMessageBox::Save);
    switch (box.exec()) {
    case QMessageBox::Save: onSaveProjectTriggered(false); return !m_workspace->isModified();
    case QMessageBox::Discard: return true;
    default: return false;
    }
}

void MainWindow::offerAutosaveRestore()
{
    const std::vector<document::Workspace::Leftover> leftovers = document::Workspace::leftoverAutosaves();
    if (leftovers.empty())
        return;
    const document::Workspace::Leftover& newest = leftovers.front();
    Result<document::ProjectFile> read = document::readProject(newest.path);
    const QString project = read && !read->project.isEmpty() ? QFileInfo(read->project).fileName() : tr("Untitled");
    QMessageBox box(QMessageBox::Question, tr("Restore Workspace"),
        tr("MotionStyle Studio did not close cleanly. Restore the workspace (%1) autosaved at %2?")
            .arg(project, QLocale().toString(newest.saved, QLocale::ShortFormat)),
        QMessageBox::Yes | QMessageBox::Discard, this);
    box.setObjectName(QStringLiteral("restoreAutosaveQuestion"));
    box.setDefaultButton(QMessageBox::Yes);
    if (box.exec() != QMessageBox::Yes) {
        document::Workspace::removeLeftovers();
        return;
    }
    if (Status st = m_workspace->restoreAutosave(newest.path); !st) {
        const QString message = document::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not restore the autosave: %1").arg(message), MessageBar::Kind::Error);
        return;
    }
    statusBar()->showMessage(tr("Restored the autosaved workspace"));
}

void MainWindow::showResultMenu(int cell, const QPoint& globalPos)
{
    const int index = cell - 1; // viewport 1 holds the content
    const int samples = int(m_results.size());
    if (index < 0 || index >= samples + int(m_favouriteResults.size()))
        return;
    const document::ResultRef ref = index < samples
        ? document::ResultRef { document::ResultRef::Kind::Sample, index }
        : document::ResultRef { document::ResultRef::Kind::Favourite, index - samples };
    QMenu menu(this);
    menu.setObjectName(QStringLiteral("resultMenu"));
    const bool kept = ref.kind == document::ResultRef::Kind::Favourite
        || document::favouriteIndex(m_workspace->state(), document::favouriteOf(m_workspace->state(), index)) >= 0;
    menu.addAction(kept ? tr("Drop Favourite") : tr("Keep as Favourite"), this, [this, ref] { toggleFavourite(ref); });
    if (ref.kind == document::ResultRef::Kind::Sample)
        menu.addAction(tr("Re-roll"), this, [this, ref] { rerollSample(ref.index); });
    menu.addAction(tr("Use as Content"), this, [this, ref] { useAsContent(ref); });
    menu.exec(globalPos);
}

} // namespace ms::widgets
