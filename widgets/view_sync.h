#pragma once
// The document shown in a SceneView: which clips each viewport holds, the frame each clip shows by
// the one clock, the frame stamp and the view options. The main window and the headless
// `motionstyle-studio --screenshot` both show the document through it, so a screenshot is what the
// window shows.

#include <QObject>

#include <vector>

namespace ms::render {
class SceneView;
}

namespace ms::session {
class Document;
}

namespace ms::widgets {

class ViewSync : public QObject
{
    Q_OBJECT

public:
    // Follows `doc`'s library, clock and options from now on (and shows them once).
    ViewSync(session::Document& doc, render::SceneView& view, QObject* parent = nullptr);

    // The library's viewports into the view. A viewport that keeps its number of clips gets the new
    // ones in place (a restyle's results): its camera stays where the user left it.
    void sync();
    // Each clip's frame and the stamp, from the clock.
    void showFrames();
    // The grid, cameras and overlays from the view options.
    void applyOptions();
    // While held, sync() waits; release() syncs once (a restyle swaps every result at once).
    void hold() { ++m_held; }
    void release();
    bool held() const { return m_held > 0; }

    // The library rows the view shows, in the view's order (global clip indices).
    const std::vector<int>& viewOrder() const { return m_viewOrder; }

signals:
    // After every sync(): the view's clips changed.
    void synced();

private:
    session::Document& m_doc;
    render::SceneView& m_view;
    // Library rows shown in each viewport of the view.
    std::vector<std::vector<int>> m_viewRows;
    std::vector<int> m_viewOrder;
    int m_held = 0;
};

} // namespace ms::widgets
