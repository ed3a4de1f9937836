#include "widgets/library_panel.h"

#include "render/palette.h"
#include "widgets/session/clip_library.h"

#include <QIdentityProxyModel>
#include <QKeyEvent>
#include <QPixmap>

namespace ms::widgets {

namespace {

// The library's rows with the clip's colour as an icon (the model itself is Qt Core only).
class LibraryIcons : public QIdentityProxyModel
{
public:
    using QIdentityProxyModel::QIdentityProxyModel;
    QVariant data(const QModelIndex& index, int role) const override
    {
        if (role != Qt::DecorationRole)
            return QIdentityProxyModel::data(index, role);
        QPixmap pixmap(14, 14);
        pixmap.fill(render::clipColour(index.data(session::ClipLibrary::ColourIndexRole).toInt()));
        return QIcon(pixmap);
    }
};

} // namespace

LibraryPanel::LibraryPanel(session::ClipLibrary& library, QWidget* parent)
    : QListView(parent)
{
    setObjectName(QStringLiteral("clipList"));
    setToolTip(tr("Drag a clip onto a viewport to show it there; Delete removes it"));
    auto* icons = new LibraryIcons(this);
    icons->setSourceModel(&library);
    setModel(icons);
    setDragEnabled(true);
    setDragDropMode(QAbstractItemView::DragOnly);
    setDefaultDropAction(Qt::CopyAction); // a drop shows the clip; the library keeps it
    setSelectionMode(QAbstractItemView::SingleSelection);
    connect(this, &QListView::doubleClicked, this, [this](const QModelIndex& i) { emit showRequested(i.row()); });
}

int LibraryPanel::currentRow() const
{
    return currentIndex().isValid() ? currentIndex().row() : -1;
}

void LibraryPanel::setCurrentRow(int row)
{
    setCurrentIndex(model()->index(row, 0));
}

void LibraryPanel::keyPressEvent(QKeyEvent* event)
{
    if ((event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) && currentRow() >= 0) {
        emit removeRequested(currentRow());
        event->accept();
        return;
    }
    QListView::keyPressEvent(event);
}

} // namespace ms::widgets
