// MainWindow's project side: the project actions in File and the Edit menu, the window title, project
// files and the autosave offer (the workspace itself is the StyleController's).

#include "widgets/main_window.h"

#include "widgets/message_bar.h"
#include "widgets/session/workspace.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QLocale>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

namespace ms::widgets {

void MainWindow::buildProjectMenus()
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
    m_undoAction = edit->addAction(tr("&Undo"), m_styling, &StyleController::undo);
    m_undoAction->setObjectName(QStringLiteral("undoAction"));
    m_undoAction->setShortcut(QKeySequence::Undo);
    m_redoAction = edit->addAction(tr("&Redo"), m_styling, &StyleController::redo);
    m_redoAction->setObjectName(QStringLiteral("redoAction"));
    m_redoAction->setShortcut(QKeySequence::Redo);
    const QList<QAction*> menus = menuBar()->actions();
    menuBar()->insertMenu(menus.size() > 1 ? menus.at(1) : nullptr, edit);
    // The title and the actions follow the workspace's history.
    connect(m_styling->workspace(), &session::Workspace::historyChanged, this, &MainWindow::updateTitle);
}

void MainWindow::updateTitle()
{
    setWindowTitle(tr("%1[*] - MotionStyle Studio").arg(m_styling->workspace()->projectName()));
    setWindowModified(m_styling->workspace()->isModified());
    if (m_undoAction) {
        m_undoAction->setEnabled(m_styling->workspace()->canUndo());
        m_redoAction->setEnabled(m_styling->workspace()->canRedo());
    }
}

bool MainWindow::saveProject(const QString& path)
{
    if (Status st = m_styling->workspace()->saveProject(path); !st) {
        const QString message = session::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not save the project: %1").arg(message), MessageBar::Kind::Error);
        statusBar()->showMessage(tr("Could not save the project: %1").arg(message));
        return false;
    }
    statusBar()->showMessage(tr("Saved %1").arg(m_styling->workspace()->projectPath()));
    return true;
}

bool MainWindow::openProject(const QString& path)
{
    if (Status st = m_styling->workspace()->openProject(path); !st) {
        m_lastError = session::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not open the project: %1").arg(m_lastError), MessageBar::Kind::Error);
        statusBar()->showMessage(tr("Could not open the project: %1").arg(m_lastError));
        return false;
    }
    m_lastError.clear();
    statusBar()->showMessage(tr("Opened %1").arg(m_styling->workspace()->projectPath()));
    return true;
}

void MainWindow::onSaveProjectTriggered(bool saveAs)
{
    QString path = m_styling->workspace()->projectPath();
    if (saveAs || path.isEmpty()) {
        QSettings settings;
        path = QFileDialog::getSaveFileName(this, tr("Save Project"),
            settings.value(QStringLiteral("lastProjectDir")).toString(),
            tr("MotionStyle projects (*.%1)").arg(QLatin1String(session::kProjectSuffix)));
        if (path.isEmpty())
            return;
        if (QFileInfo(path).suffix().isEmpty())
            path += QLatin1Char('.') + QLatin1String(session::kProjectSuffix);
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
        tr("MotionStyle projects (*.%1);;All files (*)").arg(QLatin1String(session::kProjectSuffix)));
    if (path.isEmpty())
        return;
    settings.setValue(QStringLiteral("lastProjectDir"), QFileInfo(path).absolutePath());
    openProject(path);
}

bool MainWindow::maybeKeepChanges()
{
    if (!m_styling->workspace()->isModified() || m_styling->workspace()->state().content.isEmpty())
        return true;
    QMessageBox box(QMessageBox::Question, tr("Unsaved Changes"),
        tr("Save the changes to %1?").arg(m_styling->workspace()->projectName()),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
    box.setObjectName(QStringLiteral("unsavedChangesQuestion"));
    box.setDefaultButton(QMessageBox::Save);
    switch (box.exec()) {
    case QMessageBox::Save: onSaveProjectTriggered(false); return !m_styling->workspace()->isModified();
    case QMessageBox::Discard: return true;
    default: return false;
    }
}

void MainWindow::offerAutosaveRestore()
{
    const std::vector<session::Workspace::Leftover> leftovers = session::Workspace::leftoverAutosaves();
    if (leftovers.empty())
        return;
    const session::Workspace::Leftover& newest = leftovers.front();
    Result<session::ProjectFile> read = session::readProject(newest.path);
    const QString project = read && !read->project.isEmpty() ? QFileInfo(read->project).fileName() : tr("Untitled");
    QMessageBox box(QMessageBox::Question, tr("Restore Workspace"),
        tr("MotionStyle Studio did not close cleanly. Restore the workspace (%1) autosaved at %2?")
            .arg(project, QLocale().toString(newest.saved, QLocale::ShortFormat)),
        QMessageBox::Yes | QMessageBox::Discard, this);
    box.setObjectName(QStringLiteral("restoreAutosaveQuestion"));
    box.setDefaultButton(QMessageBox::Yes);
    if (box.exec() != QMessageBox::Yes) {
        session::Workspace::removeLeftovers();
        return;
    }
    if (Status st = m_styling->workspace()->restoreAutosave(newest.path); !st) {
        const QString message = session::printable(toDisplayString(st.error()));
        m_messageBar->showMessage(tr("Could not restore the autosave: %1").arg(message), MessageBar::Kind::Error);
        return;
    }
    statusBar()->showMessage(tr("Restored the autosaved workspace"));
}

} // namespace ms::widgets
