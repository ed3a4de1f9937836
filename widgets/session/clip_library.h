#pragma once
// The clips the studio has open, as a list model: each loaded file once, with its colour, unit,
// foot contacts and the viewports it is shown in. Qt Core only (views add icons and fonts).

#include "io/clip.h"
#include "render/grid_layout.h"
#include "render/motion_analysis.h"
#include "render/skeleton_geometry.h"

#include <QAbstractListModel>
#include <QString>

#include <memory>
#include <vector>

namespace ms::session {

// A clip as the studio holds it once it is loaded: everything derived from the whole clip is
// computed by the loader, so the views only read it.
struct LibraryClip {
    QString path;
    std::shared_ptr<const io::Clip> clip;
    std::shared_ptr<const render::SkeletonGeometry> geometry; // unit, scale, drawn bones
    std::shared_ptr<const render::ClipAnalysis> analysis; // root path, foot contacts, bounds
    QString unitName; // "cm", "CMU units", "unknown unit (shown 1.75 m tall)"
    int colourIndex = 0; // into the studio's palette (render/palette.h); set by ClipLibrary::add()
    // What made a result: its content and style ("content · style", resultOrigin()) and its seed (0
    // for the mix); its colour comes from them. Empty for opened files, which take the next of the
    // opened clips' colours.
    QString origin;
    unsigned long long seed = 0;
    bool sameResult(const LibraryClip& o) const { return origin == o.origin && seed == o.seed; }
};

class ClipLibrary : public QAbstractListModel
{
    Q_OBJECT

public:
    static constexpr int kMaxCells = render::kMaxCells;
    // MIME type of a dragged row: the row number as text.
    static constexpr const char* kMimeType = "application/x-motionstyle-clip";

    enum Role { PathRole = Qt::UserRole + 1, ColourIndexRole, FramesRole, FpsRole, CellsRole };

    explicit ClipLibrary(QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    QStringList mimeTypes() const override;
    QMimeData* mimeData(const QModelIndexList& indexes) const override;
    Qt::DropActions supportedDragActions() const override { return Qt::CopyAction; }

    int count() const { return int(m_clips.size()); }
    // Appends a clip and returns its row; its colour is the next opened clip's, or its origin's and seed's.
    int add(LibraryClip clip);
    // Puts `clip` in row `row` in place of the clip there, with its viewports (a live restyle's new
    // result): rows and cells stay as they are; the colour follows the new clip's origin and seed.
    bool replace(int row, LibraryClip clip);
    // Removes row `row` and every viewport's showing of it.
    bool remove(int row);
    const LibraryClip& at(int row) const { return m_clips.at(std::size_t(row)); }
    // Row of a clip object (-1 if not in the library).
    int rowOf(const io::Clip* clip) const;

    // Which rows each viewport shows, in the order they were put there. Assignments of viewports
    // beyond the grid are kept, so a grid that shrinks and grows again shows them again.
    bool show(int row, int cell);
    void clearCell(int cell);
    // Every viewport's rows at once (cells beyond `layout` emptied), with one cellsChanged(): the clock's
    // range never passes through an empty grid, so its time and playing stay.
    void setLayout(const std::vector<std::vector<int>>& layout);
    const std::vector<int>& rowsIn(int cell) const;
    std::vector<int> cellsOf(int row) const;

signals:
    // A viewport's rows changed (also after remove()).
    void cellsChanged();

private:
    std::vector<LibraryClip> m_clips;
    std::vector<std::vector<int>> m_cells;
    int m_nextColour = 0;
};

} // namespace ms::session
