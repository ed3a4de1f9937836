#pragma once
// The clip library dock's list: a view of the document's ClipLibrary with each clip's colour as its
// icon. Rows drag onto viewports (as the row number, plus the file's URL for other applications);
// Delete or Backspace asks to remove the current row.

#include <QListView>

namespace ms::session {
class ClipLibrary;
}

namespace ms::widgets {

class LibraryPanel : public QListView
{
    Q_OBJECT

public:
    LibraryPanel(session::ClipLibrary& library, QWidget* parent = nullptr);

    // The current row (-1 without one).
    int currentRow() const;
    void setCurrentRow(int row);

signals:
    void removeRequested(int row);
    void showRequested(int row);

protected:
    void keyPressEvent(QKeyEvent* event) override;
};

} // namespace ms::widgets
