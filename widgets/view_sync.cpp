#include "widgets/view_sync.h"

#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/session/document.h"

namespace ms::widgets {

ViewSync::ViewSync(session::Document& doc, render::SceneView& view, QObject* parent)
    : QObject(parent)
    , m_doc(doc)
    , m_view(view)
    , m_viewRows(session::ClipLibrary::kMaxCells)
{
    connect(&doc.library(), &session::ClipLibrary::cellsChanged, this, &ViewSync::sync);
    connect(&doc.clock(), &session::Clock::timeChanged, this, &ViewSync::showFrames);
    connect(&doc.clock(), &session::Clock::loopChanged, this, &ViewSync::showFrames);
    connect(&doc.clock(), &session::Clock::rangeChanged, this, &ViewSync::showFrames);
    connect(&doc.clock(), &session::Clock::playingChanged, &view, &render::SceneView::setPlaying);
    connect(&doc.options(), &session::ViewOptions::changed, this, &ViewSync::applyOptions);
    applyOptions();
    sync();
}

void ViewSync::release()
{
    if (m_held > 0 && --m_held == 0)
        sync();
}

void ViewSync::sync()
{
    if (m_held > 0)
        return;
    const int grid = m_doc.options().gridSize();
    if (m_view.gridSize() != grid) {
        m_view.setGridSize(grid); // drops the view's clips of cells that go
        for (int c = grid; c < int(m_viewRows.size()); ++c)
            m_viewRows[std::size_t(c)].clear();
    }
    const session::ClipLibrary& library = m_doc.library();
    auto colour = [](const session::LibraryClip& clip) { return render::clipColour(clip.colourIndex); };
    // Cell by cell: where the view shows other rows than the document, show the document's.
    int base = 0;
    for (int c = 0; c < grid; ++c) {
        const std::vector<int>& want = library.rowsIn(c);
        std::vector<int>& have = m_viewRows[std::size_t(c)];
        if (have.size() == want.size()) {
            for (std::size_t i = 0; i < want.size(); ++i) {
                const session::LibraryClip& clip = library.at(want[i]);
                if (m_view.clip(base + int(i)) != clip.clip.get())
                    m_view.replaceClip(base + int(i), clip.geometry, clip.analysis, colour(clip));
            }
            have = want;
        }
        // How many of the view's clips already are the document's (rows renumber when one is
        // removed: compare the clips); the rest is shown anew. Adding a clip keeps the others.
        std::size_t kept = 0;
        while (kept < have.size() && kept < want.size() && have[kept] == want[kept]
            && m_view.clip(base + int(kept)) == library.at(want[kept]).clip.get())
            ++kept;
        if (kept < have.size() || kept < want.size()) {
            for (int i = int(have.size()) - 1; i >= int(kept); --i)
                m_view.removeClip(base + i);
            for (std::size_t i = kept; i < want.size(); ++i) {
                const session::LibraryClip& clip = library.at(want[i]);
                m_view.addClipToCell(c, clip.geometry, clip.analysis, colour(clip));
            }
            have = want;
        }
        base += int(have.size());
    }
    m_viewOrder = m_doc.visibleRows();
    showFrames();
    emit synced();
}

void ViewSync::showFrames()
{
    std::vector<int> frames;
    frames.reserve(m_viewOrder.size());
    for (int row : m_viewOrder)
        frames.push_back(m_doc.clipFrame(row));
    m_view.setClipFrames(frames);
    const session::Clock& clock = m_doc.clock();
    m_view.setStamp(clock.duration() > 0
            ? tr("frame %1 / %2   %3 s").arg(clock.frame()).arg(clock.frameCount() - 1).arg(clock.time(), 0, 'f', 3)
            : QString());
}

void ViewSync::applyOptions()
{
    const session::ViewOptions& o = m_doc.options();
    if (m_view.gridSize() != o.gridSize())
        sync();
    if (m_view.linkedCameras() != o.linkedCameras())
        m_view.setLinkedCameras(o.linkedCameras());
    if (m_view.followRoot() != o.followRoot())
        m_view.setFollowRoot(o.followRoot());
    if (m_view.inPlace() != o.inPlace())
        m_view.setInPlace(o.inPlace());
    m_view.setTrajectoryVisible(o.trajectoryVisible());
    m_view.setContactsVisible(o.contactsVisible());
    m_view.setPlaybackResolution(o.halfResolutionWhilePlaying() ? 0.5 : 1.0);
}

} // namespace ms::widgets
