#pragma once
// The studio's stylizing workspace as one undoable value: a WorkspaceState with a history of whole
// states (consecutive changes of one parameter within a moment, a slider drag, are one step), its
// project file (JSON, io/json.h reads it with line numbers, paths relative to the project where they
// lie inside its folder) and an autosave written shortly after each change and removed on a clean
// exit, so that a crash leaves it behind to restore. Qt Core only: the studio's Edit menu and style
// dock are views of it.

#include "io/error.h"
#include "widgets/session/workspace_state.h"

#include <QDateTime>
#include <QObject>
#include <QString>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

class QLockFile;
class QTimer;

namespace ms::session {

// --- Edits of a state (pure functions) -----------------------------------------------------------

// The seeds and draw flags sized to style.samples; a new entry is style.seed + i, not drawn.
void fitSeeds(WorkspaceState& state);
// Every sample back to style.seed + i, none drawn from the spread.
void resetSeeds(WorkspaceState& state);
// Whether a sample of `style` with that flag draws from the spread: reference styles give the mean
// code for sample 0 unless re-rolled, and draw for the others. Labels and the prior always draw.
bool drawsFromSpread(const StyleSettings& style, int sample, bool sampleAll);
// A seed no sample or favourite uses: one past the largest of theirs and of seed + samples - 1.
unsigned long long freshSeed(const WorkspaceState& state);
// Sample `sample` with a fresh seed (reference styles: drawn from the spread).
WorkspaceState rerolled(const WorkspaceState& state, int sample);
// What keeping sample `sample` as a favourite keeps.
Favourite favouriteOf(const WorkspaceState& state, int sample);
int favouriteIndex(const WorkspaceState& state, const Favourite& favourite); // -1: not kept
// Keeps sample `sample` as a favourite, or drops it when it is one already.
WorkspaceState withFavouriteToggled(const WorkspaceState& state, int sample);
WorkspaceState withoutFavourite(const WorkspaceState& state, int index);

// --- Project files -------------------------------------------------------------------------------

constexpr const char* kProjectFormat = "motionstyle-project";
constexpr int kProjectVersion = 1;
constexpr const char* kProjectSuffix = "msproj";

// The project document. Paths inside `baseDir` are written relative to it; "" writes them absolute.
// `project`: only in autosaves, the project file the workspace belonged to.
std::string projectJson(
    const WorkspaceState& state, const QString& baseDir, const QString* project = nullptr, bool modified = false);
struct ProjectFile {
    WorkspaceState state;
    QString project; // autosaves: the project file the workspace belonged to ("" if none)
    bool modified = false; // autosaves: whether it had unsaved changes
};
// Reads a project document; relative paths are taken from `baseDir`. Errors name the file, the line
// and what was expected there.
Result<ProjectFile> parseProject(std::string_view text, const std::filesystem::path& file, const QString& baseDir);
Result<ProjectFile> readProject(const QString& path);
// Written through a temporary (QSaveFile): a failed write leaves the old file.
Status writeProject(const WorkspaceState& state, const QString& path);

// --- The workspace -------------------------------------------------------------------------------

class Workspace : public QObject
{
    Q_OBJECT

public:
    static constexpr int kMaxHistory = 200;

    explicit Workspace(QObject* parent = nullptr);
    ~Workspace() override; // a clean end: the autosave goes

    const WorkspaceState& state() const { return m_history[m_index].state; }

    // A user's change, one undo step; `key` names the parameter changed ("style.strength"): a change
    // of the same key as the step before, within mergeWindow() ms, joins that step. Empty: never
    // joins. No step when nothing changed. Emits changed().
    void edit(WorkspaceState state, const QString& key = {});
    // Replaces the current state without a step or a modification (filling in what was unknown,
    // e.g. the first label once the model's labels arrive).
    void amend(WorkspaceState state);
    // A new workspace: this state, no history, no project, unmodified.
    void reset(WorkspaceState state);

    bool canUndo() const { return m_index > 0; }
    bool canRedo() const { return m_index + 1 < int(m_history.size()); }
    int undoCount() const { return m_index; }
    int redoCount() const { return int(m_history.size()) - 1 - m_index; }
    void undo();
    void redo();
    void setMergeWindow(int ms) { m_mergeWindow = ms; }
    int mergeWindow() const { return m_mergeWindow; }

    // The project file ("" until saved or opened) and whether the state differs from it.
    QString projectPath() const { return m_projectPath; }
    bool isModified() const { return m_index != m_cleanIndex; }
    // "walk study" from walk study.msproj, "Untitled" without a file.
    QString projectName() const;
    // Writes the project; content clips kept in the scratch folder (results sent to the content
    // slot before there was a project) are copied beside it first.
    Status saveProject(const QString& path);
    Status openProject(const QString& path);
    // Where a result sent to the content slot is written: "NAME_clips" beside the project, or the
    // scratch folder inside the autosave folder without a project.
    QString clipsFolder() const;

    // --- Autosave ---
    // $MS_AUTOSAVE_DIR when set (tests), else the application's local data folder + "/autosave".
    static QString autosaveFolder();
    // Starts writing an autosave `delay` ms after the last change while the workspace differs from
    // its project (or has none); the file is locked (QLockFile) while this process lives.
    void setAutosaveEnabled(bool on, int delayMs = 2000);
    QString autosavePath() const { return m_autosavePath; }
    // Writes the autosave now (what the timer does); false when it could not.
    bool writeAutosave();
    // Removes this workspace's autosave (a clean end, or a saved project).
    void discardAutosave();
    struct Leftover {
        QString path;
        QDateTime saved;
    };
    // Autosaves of workspaces whose process is gone (a crash), newest first.
    static std::vector<Leftover> leftoverAutosaves();
    // Takes a leftover autosave as the workspace (the project it belonged to, modified), then
    // removes every leftover.
    Status restoreAutosave(const QString& path);
    static void removeLeftovers();

signals:
    // The state changed (an edit, undo, redo, reset, open, restore).
    void changed();
    // The history, the project file or the modified mark changed.
    void historyChanged();

private:
    struct Entry {
        WorkspaceState state;
        QString key;
        qint64 time = 0;
    };
    void afterChange();
    void scheduleAutosave();

    std::vector<Entry> m_history;
    int m_index = 0;
    int m_cleanIndex = 0; // -1: no entry equals the project file
    int m_mergeWindow = 1500;
    QString m_projectPath;
    bool m_autosave = false;
    QTimer* m_autosaveTimer = nullptr;
    QString m_autosavePath;
    std::unique_ptr<QLockFile> m_lock;
};

} // namespace ms::session
