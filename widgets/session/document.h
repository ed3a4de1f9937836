#pragma once
// The studio's document: the clip library, the one clock and the view options, and the rules that
// tie them (the clock's range follows the clips shown; each clip's frame follows the clock). The main
// window, the timeline and the viewport are views of it. Qt Core only: testable without a display.

#include "widgets/session/clip_library.h"
#include "widgets/session/clock.h"
#include "widgets/session/view_options.h"

#include <QObject>

namespace ms::session {

class Document : public QObject
{
    Q_OBJECT

public:
    explicit Document(QObject* parent = nullptr);

    ClipLibrary& library() { return m_library; }
    const ClipLibrary& library() const { return m_library; }
    Clock& clock() { return m_clock; }
    const Clock& clock() const { return m_clock; }
    ViewOptions& options() { return m_options; }
    const ViewOptions& options() const { return m_options; }

    // Rows shown in the viewports of the current grid, viewport by viewport (a row shown twice
    // appears twice).
    std::vector<int> visibleRows() const;
    // The frame of its own that library row `row` shows at the clock's time.
    int clipFrame(int row) const;
    // Clips that are shown only in viewports beyond the grid (kept, but not visible).
    int hiddenShowings() const;

    // Samples compared with their content: the content in viewport 1 and `results` (rows) in the
    // next ones, the grid grown to fit (at most kMaxCells; the rest stay listed). The first time a
    // content shows results the cameras start following the figures (Follow Root), since comparing
    // samples needs the figures rather than their whole paths; the user's later choice stays.
    void showComparison(int contentRow, const std::vector<int>& results);

private:
    void updateRange();

    ClipLibrary m_library;
    Clock m_clock;
    ViewOptions m_options;
    const io::Clip* m_comparedContent = nullptr; // the content whose results turned on Follow Root
};

// `text` with what is not printable (control bytes, invalid UTF-8) written as \xNN, so a message
// that quotes a binary file stays readable.
QString printable(const std::string& text);

} // namespace ms::session
