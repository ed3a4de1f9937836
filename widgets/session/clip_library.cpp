#include "widgets/session/clip_library.h"

#include "render/colour_index.h"

#include <QFileInfo>
#include <QMimeData>
#include <QUrl>

#include <algorithm>

namespace ms::session {

ClipLibrary::ClipLibrary(QObject* parent)
    : QAbstractListModel(parent)
    , m_cells(kMaxCells)
{ }

int ClipLibrary::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : count();
}

QVariant ClipLibrary::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= count())
        return {};
    const LibraryClip& c = at(index.row());
    switch (role) {
    case Qt::DisplayRole: return QFileInfo(c.path).fileName();
    case Qt::ToolTipRole: return QFileInfo(c.path).absoluteFilePath();
    case PathRole: return c.path;
    case ColourIndexRole: return c.colourIndex;
    case FramesRole: return c.clip->frameCount;
    case FpsRole: return c.clip->fps();
    case CellsRole: {
        QList<int> cells;
        for (int cell : cellsOf(index.row()))
            cells << cell;
        return QVariant::fromValue(cells);
    }
    default: return {};
    }
}

Qt::ItemFlags ClipLibrary::flags(const QModelIndex& index) const
{
    return QAbstractListModel::flags(index) | (index.isValid() ? Qt::ItemIsDragEnabled : Qt::NoItemFlags);
}

QStringList ClipLibrary::mimeTypes() const
{
    return { QString::fromLatin1(kMimeType), QStringLiteral("text/uri-list") };
}

QMimeData* ClipLibrary::mimeData(const QModelIndexList& indexes) const
{
    if (indexes.isEmpty() || !indexes.front().isValid())
        return nullptr;
    const int row = indexes.front().row();
    auto* mime = new QMimeData;
    mime->setData(QString::fromLatin1(kMimeType), QByteArray::number(row));
    mime->setUrls({ QUrl::fromLocalFile(QFileInfo(at(row).path).absoluteFilePath()) });
    return mime;
}

int ClipLibrary::add(LibraryClip clip)
{
    clip.colourIndex = clip.origin.isEmpty() ? render::loadedColourIndex(m_nextColour++)
                                             : render::resultColourIndex(clip.origin, clip.seed);
    const int row = count();
    beginInsertRows({}, row, row);
    m_clips.push_back(std::move(clip));
    endInsertRows();
    return row;
}

bool ClipLibrary::replace(int row, LibraryClip clip)
{
    if (row < 0 || row >= count())
        return false;
    clip.colourIndex = clip.origin.isEmpty() ? m_clips[std::size_t(row)].colourIndex
                                             : render::resultColourIndex(clip.origin, clip.seed);
    m_clips[std::size_t(row)] = std::move(clip);
    emit dataChanged(index(row), index(row));
    emit cellsChanged();
    return true;
}

bool ClipLibrary::remove(int row)
{
    if (row < 0 || row >= count())
        return false;
    beginRemoveRows({}, row, row);
    m_clips.erase(m_clips.begin() + row);
    for (std::vector<int>& cell : m_cells) {
        cell.erase(std::remove(cell.begin(), cell.end(), row), cell.end());
        for (int& r : cell)
            if (r > row)
                --r;
    }
    endRemoveRows();
    emit cellsChanged();
    return true;
}

int ClipLibrary::rowOf(const io::Clip* clip) const
{
    for (int r = 0; r < count(); ++r)
        if (m_clips[std::size_t(r)].clip.get() == clip)
            return r;
    return -1;
}

bool ClipLibrary::show(int row, int cell)
{
    if (row < 0 || row >= count() || cell < 0 || cell >= kMaxCells)
        return false;
    m_cells[std::size_t(cell)].push_back(row);
    const QModelIndex i = index(row);
    emit dataChanged(i, i, { CellsRole });
    emit cellsChanged();
    return true;
}

void ClipLibrary::clearCell(int cell)
{
    if (cell < 0 || cell >= kMaxCells || m_cells[std::size_t(cell)].empty())
        return;
    m_cells[std::size_t(cell)].clear();
    if (count() > 0)
        emit dataChanged(index(0), index(count() - 1), { CellsRole });
    emit cellsChanged();
}

void ClipLibrary::setLayout(const std::vector<std::vector<int>>& layout)
{
    std::vector<std::vector<int>> cells(static_cast<std::size_t>(kMaxCells));
    for (std::size_t c = 0; c < layout.size() && c < cells.size(); ++c)
        for (int row : layout[c])
            if (row >= 0 && row < count())
                cells[c].push_back(row);
    if (cells == m_cells)
        return;
    m_cells = std::move(cells);
    if (count() > 0)
        emit dataChanged(index(0), index(count() - 1), { CellsRole });
    emit cellsChanged();
}

const std::vector<int>& ClipLibrary::rowsIn(int cell) const
{
    static const std::vector<int> none;
    return cell >= 0 && cell < kMaxCells ? m_cells[std::size_t(cell)] : none;
}

std::vector<int> ClipLibrary::cellsOf(int row) const
{
    std::vector<int> out;
    for (int c = 0; c < kMaxCells; ++c)
        if (std::find(m_cells[std::size_t(c)].begin(), m_cells[std::size_t(c)].end(), row)
            != m_cells[std::size_t(c)].end())
            out.push_back(c);
    return out;
}

} // namespace ms::session
