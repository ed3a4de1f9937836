#include "widgets/session/document.h"

#include <algorithm>

namespace ms::session {

Document::Document(QObject* parent)
    : QObject(parent)
{
    connect(&m_library, &ClipLibrary::cellsChanged, this, &Document::updateRange);
    connect(&m_options, &ViewOptions::gridSizeChanged, this, &Document::updateRange);
}

std::vector<int> Document::visibleRows() const
{
    std::vector<int> rows;
    for (int cell = 0; cell < m_options.gridSize(); ++cell)
        for (int row : m_library.rowsIn(cell))
            rows.push_back(row);
    return rows;
}

int Document::clipFrame(int row) const
{
    if (row < 0 || row >= m_library.count())
        return -1;
    const io::Clip& c = *m_library.at(row).clip;
    return Clock::clipFrameAt(m_clock.time(), c.frameTime, c.frameCount, m_clock.loop());
}

int Document::hiddenShowings() const
{
    int n = 0;
    for (int cell = m_options.gridSize(); cell < ClipLibrary::kMaxCells; ++cell)
        n += int(m_library.rowsIn(cell).size());
    return n;
}

void Document::showComparison(int contentRow, const std::vector<int>& results)
{
    if (contentRow < 0 || contentRow >= m_library.count())
        return;
    const int cells = std::min(ClipLibrary::kMaxCells, 1 + int(results.size()));
    std::vector<std::vector<int>> layout(static_cast<std::size_t>(cells));
    layout[0].push_back(contentRow);
    for (std::size_t i = 0; i + 1 < std::size_t(cells); ++i)
        layout[i + 1].push_back(results[i]);
    // All viewports at once: the clock keeps its time and playing (an empty grid would stop it at 0).
    m_library.setLayout(layout);
    if (results.empty())
        return;
    m_options.setGridSize(cells);
    const io::Clip* content = m_library.at(contentRow).clip.get();
    if (content != m_comparedContent) {
        m_comparedContent = content;
        m_options.setFollowRoot(true);
    }
}

void Document::updateRange()
{
    double duration = 0.0, frameTime = 0.0;
    for (int row : visibleRows()) {
        const io::Clip& c = *m_library.at(row).clip;
        duration = std::max(duration, c.duration());
        if (c.frameTime > 0 && (frameTime == 0.0 || c.frameTime < frameTime))
            frameTime = c.frameTime;
    }
    m_clock.setRange(duration, frameTime);
}

QString printable(const std::string& text)
{
    // Valid UTF-8 sequences pass; every other byte below 0x20 (but tab and newline), 0x7f, and each
    // byte of an invalid sequence becomes \xNN.
    QString out;
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    auto hex = [&](unsigned char b) { out += QStringLiteral("\\x%1").arg(int(b), 2, 16, QLatin1Char('0')); };
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = s[i];
        if (c < 0x80) {
            if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f)
                hex(c);
            else
                out += QLatin1Char(char(c));
            ++i;
            continue;
        }
        const std::size_t len = (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3 : (c & 0xf8) == 0xf0 ? 4 : 0;
        bool ok = len > 0 && i + len <= n && c >= 0xc2;
        for (std::size_t k = 1; ok && k < len; ++k)
            ok = (s[i + k] & 0xc0) == 0x80;
        if (ok) {
            const QString decoded = QString::fromUtf8(text.data() + i, qsizetype(len));
            ok = decoded.size() > 0 && !decoded.contains(QChar::ReplacementCharacter);
            if (ok)
                out += decoded;
        }
        if (ok) {
            i += len;
        } else {
            hex(c);
            ++i;
        }
    }
    return out;
}

} // namespace ms::session
