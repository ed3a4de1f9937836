#include "widgets/style_map_view.h"

#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontMetricsF>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QToolTip>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>

namespace ms::widgets {

namespace {

// Tableau 10 without its grey (as `motionstyle map --png`, which marks clips without a label), then
// Tableau 20's light tones of the same hues, so that up to 18 labels get colours of their own.
const QColor kPalette[] = { QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
    QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(188, 189, 34), QColor(23, 190, 207),
    QColor(174, 199, 232), QColor(255, 187, 120), QColor(152, 223, 138), QColor(255, 152, 150), QColor(197, 176, 213),
    QColor(196, 156, 148), QColor(247, 182, 210), QColor(219, 219, 141), QColor(158, 218, 229) };
const QColor kNoLabel(150, 150, 150);
const QColor kResultFill(255, 214, 0);
const QColor kInk(40, 40, 40);
// The status's tooltip lists this many clips without a style label at most.
constexpr int kUnlabelledInToolTip = 40;

QPainterPath star(const QPointF& c, double outer)
{
    QPainterPath path;
    const double inner = outer * 0.45;
    for (int k = 0; k < 10; ++k) {
        const double r = k % 2 == 0 ? outer : inner;
        const double a = -M_PI / 2 + k * M_PI / 5;
        const QPointF p(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
        if (k == 0)
            path.moveTo(p);
        else
            path.lineTo(p);
    }
    path.closeSubpath();
    return path;
}

QString fromPath(const std::filesystem::path& p)
{
    return QFile::decodeName(QByteArray::fromStdString(p.string()));
}

} // namespace

QString styleMapSummary(const session::StyleMapData& map)
{
    QString s = QObject::tr("%1 clips of %2 files").arg(map.clips.size()).arg(map.files);
    if (!map.skipped.isEmpty())
        s += QObject::tr(" (%1 skipped)").arg(map.skipped.size());
    if (!map.extras.empty())
        s += QObject::tr(", %n result(s) marked", nullptr, int(map.extras.size()));
    if (map.codeSeconds > 0 || map.tsneSeconds > 0)
        s += QObject::tr("; style codes %1 s, t-SNE %2 s (%3)")
                 .arg(map.codeSeconds, 0, 'f', 1)
                 .arg(map.tsneSeconds, 0, 'f', 1)
                 .arg(map.exact ? QObject::tr("exact") : QObject::tr("Barnes-Hut"));
    if (const std::string unlabelled = model::unlabelledSummary(map.clips); !unlabelled.empty())
        s += QStringLiteral("; ") + QString::fromStdString(unlabelled);
    return s;
}

// --- StyleMapView ------------------------------------------------------------------------------

StyleMapView::StyleMapView(QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("styleMapView"));
    setMouseTracking(true);
    setMinimumSize(240, 200);
    m_message = tr("Choose a library folder to map its clips' styles.");
}

void StyleMapView::setMap(std::shared_ptr<const session::StyleMapData> map)
{
    m_map = std::move(map);
    m_hover = -1;
    rebuildColours();
    update();
}

void StyleMapView::setMessage(const QString& text)
{
    m_message = text;
    update();
}

void StyleMapView::rebuildColours()
{
    m_labels.clear();
    m_counts.clear();
    m_colours.clear();
    m_labelOf.clear();
    if (!m_map)
        return;
    std::map<std::string, int> counts; // name order, "" first
    for (const model::StyleMapClip& c : m_map->clips)
        ++counts[c.label];
    std::map<std::string, int> index;
    int next = 0;
    for (const auto& [label, n] : counts) {
        index[label] = int(m_labels.size());
        m_labels.push_back(QString::fromStdString(label));
        m_counts.push_back(n);
        m_colours.push_back(label.empty() ? kNoLabel : kPalette[next++ % int(sizeof kPalette / sizeof kPalette[0])]);
    }
    for (const model::StyleMapClip& c : m_map->clips)
        m_labelOf.push_back(index[c.label]);
}

QColor StyleMapView::labelColour(const QString& label) const
{
    for (std::size_t i = 0; i < m_labels.size(); ++i)
        if (m_labels[i] == label)
            return m_colours[i];
    return kNoLabel;
}

QPointF StyleMapView::Layout::at(double x, double y) const
{
    return { plot.center().x() + (x - midX) * scale, plot.center().y() - (y - midY) * scale }; // y up
}

QString StyleMapView::resultsContent() const
{
    // Results of one content ("walk · label elderly · seed 2") are named without it; the legend says it.
    if (!m_map || m_map->extras.empty())
        return {};
    const QString sep = QStringLiteral(" \u00b7 ");
    const QString content = m_map->extras.front().name.section(sep, 0, 0);
    for (const auto& e : m_map->extras)
        if (!e.name.contains(sep) || e.name.section(sep, 0, 0) != content)
            return {};
    return content;
}

std::vector<StyleMapView::LegendEntry> StyleMapView::legendEntries(bool oneLine) const
{
    std::vector<LegendEntry> out;
    for (std::size_t k = 0; k < m_labels.size(); ++k)
        out.push_back({ m_colours[k],
            tr("%1 (%2)").arg(m_labels[k].isEmpty() ? tr("no label") : m_labels[k]).arg(m_counts[k]), false });
    if (m_map && !m_map->extras.empty()) {
        QString text = tr("current results (%1)").arg(m_map->extras.size());
        const QString content = resultsContent();
        if (oneLine && !content.isEmpty())
            text += tr(" of %1").arg(content);
        out.push_back({ kResultFill, text, true });
    }
    return out;
}

QStringList StyleMapView::legendTexts() const
{
    QStringList texts;
    for (const LegendEntry& e : legendEntries(false))
        texts << e.text;
    return texts;
}

StyleMapView::Layout StyleMapView::layoutFor(const QRectF& rect) const
{
    Layout l;
    l.unit = std::clamp(std::min(rect.width(), rect.height() * 1.4) / 1100.0, 0.55, 2.0);
    l.font = font();
    l.font.setPixelSize(std::max(10, int(std::lround(15 * l.unit))));
    l.titleFont = l.font;
    l.titleFont.setPixelSize(std::max(11, int(std::lround(19 * l.unit))));
    l.titleFont.setBold(true);
    l.line = l.font.pixelSize() * 1.7;
    l.swatch = std::max(5.0, 7 * l.unit);
    const double margin = 14 * l.unit;
    l.title = QRectF(rect.left() + margin, rect.top() + margin * 0.5, rect.width() - 2 * margin,
        std::max(30 * l.unit, l.titleFont.pixelSize() * 1.5));
    const double top = l.title.bottom() + margin * 0.5;
    // A narrow view (a dock) has its legend below the plot, its entries flowing in rows.
    l.below = rect.width() < 560;
    if (l.below) {
        const QFontMetricsF metrics(l.font);
        const double width = rect.width() - 2 * margin;
        double x = 0;
        int rows = 1;
        for (const LegendEntry& e : legendEntries(true)) {
            const double w = 3 * l.swatch + 6 + metrics.horizontalAdvance(e.text) + 12;
            if (x > 0 && x + w > width) {
                ++rows;
                x = 0;
            }
            x += w;
        }
        const double height = rows * l.line;
        l.legend = QRectF(rect.left() + margin, rect.bottom() - margin * 0.5 - height, width, height);
        l.plot = QRectF(rect.left() + margin, top, width, std::max(20.0, l.legend.top() - margin * 0.5 - top));
    } else {
        const double legendWidth = std::clamp(rect.width() * 0.24, 120.0, 320.0 * l.unit);
        l.legend = QRectF(rect.right() - margin - legendWidth, top, legendWidth, rect.bottom() - top - margin);
        l.plot = QRectF(
            rect.left() + margin, top, l.legend.left() - margin - rect.left() - margin, rect.bottom() - margin - top);
    }
    const std::size_t n = m_map ? m_map->clips.size() : 0;
    l.radius = (n > 1500 ? 2.6 : n > 300 ? 3.5 : 5.0) * std::max(1.0, l.unit);
    if (!m_map || n == 0)
        return l;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int i = 0; i < int(m_map->points.rows()); ++i) {
        x0 = std::min(x0, m_map->points(i, 0));
        x1 = std::max(x1, m_map->points(i, 0));
        y0 = std::min(y0, m_map->points(i, 1));
        y1 = std::max(y1, m_map->points(i, 1));
    }
    // One scale for both axes (t-SNE distances mean the same either way), 4 % padding.
    const double sx = std::max(x1 - x0, 1e-12), sy = std::max(y1 - y0, 1e-12);
    l.scale = std::min(l.plot.width() / sx, l.plot.height() / sy) * 0.92;
    l.midX = (x0 + x1) / 2;
    l.midY = (y0 + y1) / 2;
    return l;
}

int StyleMapView::pointCount() const
{
    return m_map ? int(m_map->clips.size()) : 0;
}

QPointF StyleMapView::pointPosition(int i) const
{
    if (i < 0 || i >= pointCount())
        return {};
    return layoutFor(QRectF(rect())).at(m_map->points(i, 0), m_map->points(i, 1));
}

int StyleMapView::extraCount() const
{
    return m_map ? int(m_map->extras.size()) : 0;
}

QPointF StyleMapView::extraPosition(int i) const
{
    if (i < 0 || i >= extraCount())
        return {};
    const auto& e = m_map->extras[std::size_t(i)];
    return layoutFor(QRectF(rect())).at(e.x, e.y);
}

int StyleMapView::pointAt(const QPointF& pos) const
{
    if (!m_map)
        return -1;
    const Layout l = layoutFor(QRectF(rect()));
    const double reach = l.radius + 3;
    int best = -1;
    double bestD = reach * reach;
    for (int i = 0; i < pointCount(); ++i) {
        const QPointF d = l.at(m_map->points(i, 0), m_map->points(i, 1)) - pos;
        const double d2 = d.x() * d.x() + d.y() * d.y();
        if (d2 <= bestD) {
            bestD = d2;
            best = i;
        }
    }
    return best;
}

QString StyleMapView::toolTipFor(int i) const
{
    if (i < 0 || i >= pointCount())
        return {};
    const model::StyleMapClip& c = m_map->clips[std::size_t(i)];
    return tr("%1\nlabel: %2\nclick: use as the style reference")
        .arg(QString::fromStdString(c.name), c.label.empty() ? tr("none") : QString::fromStdString(c.label));
}

QImage StyleMapView::renderImage(const QSize& size) const
{
    QImage image(size, QImage::Format_RGB32);
    image.fill(Qt::white);
    QPainter p(&image);
    paintMap(p, QRectF(QPointF(0, 0), QSizeF(size)));
    return image;
}

void StyleMapView::paintMap(QPainter& p, const QRectF& rect) const
{
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect, Qt::white);
    const Layout l = layoutFor(rect);
    const double unit = l.unit;
    const QFont& font = l.font;

    p.setPen(QColor(205, 205, 205));
    p.setBrush(QColor(250, 250, 250));
    p.drawRect(l.plot);
    if (!m_map || m_map->clips.empty()) {
        p.setFont(font);
        p.setPen(kInk);
        p.drawText(l.plot.adjusted(10, 10, -10, -10), Qt::AlignCenter | Qt::TextWordWrap, m_message);
        return;
    }
    const session::StyleMapData& map = *m_map;
    p.setFont(l.titleFont);
    p.setPen(kInk);
    // A dock's title bar already says "Style Map".
    const QString title
        = (l.below ? tr("%1 clips, t-SNE %2, perplexity %3") : tr("Style map: %1 clips, t-SNE %2, perplexity %3"))
              .arg(map.clips.size())
              .arg(map.exact ? tr("exact") : tr("Barnes-Hut"))
              .arg(map.perplexity, 0, 'g', 3);
    p.drawText(l.title, Qt::AlignLeft | Qt::AlignVCenter,
        QFontMetricsF(l.titleFont).elidedText(title, Qt::ElideRight, l.title.width()));

    // The points, label by label (the unlabelled first, underneath), a little translucent so that
    // dense islands show their density.
    p.save();
    p.setClipRect(l.plot);
    p.setPen(Qt::NoPen);
    for (std::size_t k = 0; k < m_labels.size(); ++k) {
        QColor c = m_colours[k];
        c.setAlphaF(0.8);
        p.setBrush(c);
        for (int i = 0; i < int(map.clips.size()); ++i)
            if (m_labelOf[std::size_t(i)] == int(k))
                p.drawEllipse(l.at(map.points(i, 0), map.points(i, 1)), l.radius, l.radius);
    }
    if (m_hover >= 0 && m_hover < int(map.clips.size())) {
        p.setPen(QPen(kInk, 1.5));
        p.setBrush(Qt::NoBrush);
        const double r = l.radius + 3;
        p.drawEllipse(l.at(map.points(m_hover, 0), map.points(m_hover, 1)), r, r);
    }
    // The results: outlined stars with their names on a white halo; a name that would cover another
    // moves down a line (samples of one reference often lie together).
    const double starSize = std::max(9.0, 11 * unit);
    p.setFont(font);
    const QFontMetricsF metrics(font);
    const QString content = resultsContent();
    const QString sep = QStringLiteral(" \u00b7 ");
    std::vector<QRectF> taken;
    for (const auto& e : map.extras) {
        const QString name = content.isEmpty() ? e.name : e.name.section(sep, 1);
        const QPointF c = l.at(e.x, e.y);
        p.setPen(QPen(Qt::black, std::max(1.5, 2 * unit)));
        p.setBrush(kResultFill);
        p.drawPath(star(c, starSize));
        QRectF box(
            c.x() + starSize + 3, c.y() - metrics.height() / 2, metrics.horizontalAdvance(name), metrics.height());
        for (int tries = 0;
             tries < 20 && std::any_of(taken.begin(), taken.end(), [&](const QRectF& t) { return t.intersects(box); });
             ++tries)
            box.translate(0, metrics.height());
        taken.push_back(box);
        const QPointF baseline(box.left(), box.top() + metrics.ascent());
        QPainterPath halo;
        halo.addText(baseline, font, name);
        p.setPen(QPen(QColor(255, 255, 255, 220), 4 * unit, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
        p.setBrush(Qt::NoBrush);
        p.drawPath(halo);
        p.setPen(Qt::black);
        p.drawText(baseline, name);
    }
    p.restore();

    // The legend: a swatch, the label and its count; then the results' star. A line each beside the
    // plot, in rows below it.
    p.setFont(font);
    auto entry = [&](const LegendEntry& e, const QPointF& at) { // at: the swatch's left, the line's middle
        if (e.star) {
            p.setPen(QPen(Qt::black, std::max(1.5, 2 * unit)));
            p.setBrush(kResultFill);
            p.drawPath(star(QPointF(at.x() + l.swatch + 2, at.y()), l.swatch * 1.5));
        } else {
            p.setPen(Qt::NoPen);
            p.setBrush(e.colour);
            p.drawEllipse(QPointF(at.x() + l.swatch + 2, at.y()), l.swatch, l.swatch);
        }
        p.setPen(kInk);
        p.drawText(QPointF(at.x() + 3 * l.swatch + 6, at.y() + font.pixelSize() * 0.35), e.text);
    };
    const std::vector<LegendEntry> entries = legendEntries(l.below);
    if (l.below) {
        double x = 0, y = l.legend.top() + l.line * 0.5;
        for (const LegendEntry& e : entries) {
            const double w = 3 * l.swatch + 6 + metrics.horizontalAdvance(e.text) + 12;
            if (x > 0 && x + w > l.legend.width()) {
                x = 0;
                y += l.line;
            }
            entry(e, QPointF(l.legend.left() + x, y));
            x += w;
        }
        return;
    }
    double y = l.legend.top() + l.line * 0.6;
    for (const LegendEntry& e : entries) {
        if (y > l.legend.bottom() - l.line)
            break;
        if (e.star)
            y += l.line * 0.3;
        entry(e, QPointF(l.legend.left(), y));
        if (e.star && !content.isEmpty())
            p.drawText(QRectF(l.legend.left() + 3 * l.swatch + 6, y + l.line * 0.45,
                           l.legend.width() - 3 * l.swatch - 6, l.line * 2),
                Qt::TextWordWrap, tr("of %1").arg(content));
        y += l.line;
    }
}

void StyleMapView::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    paintMap(p, QRectF(rect()));
}

void StyleMapView::mouseMoveEvent(QMouseEvent* event)
{
    const int i = pointAt(event->position());
    if (i != m_hover) {
        m_hover = i;
        setCursor(i >= 0 ? Qt::PointingHandCursor : Qt::ArrowCursor);
        if (i >= 0)
            QToolTip::showText(event->globalPosition().toPoint(), toolTipFor(i), this);
        else
            QToolTip::hideText();
        update();
    }
    QWidget::mouseMoveEvent(event);
}

void StyleMapView::mousePressEvent(QMouseEvent* event)
{
    if (event->button() == Qt::LeftButton) {
        const int i = pointAt(event->position());
        if (i >= 0) {
            emit clipClicked(fromPath(m_map->clips[std::size_t(i)].file));
            event->accept();
            return;
        }
    }
    QWidget::mousePressEvent(event);
}

void StyleMapView::leaveEvent(QEvent* event)
{
    if (m_hover >= 0) {
        m_hover = -1;
        update();
    }
    QWidget::leaveEvent(event);
}

// --- StyleMapPanel -----------------------------------------------------------------------------

StyleMapPanel::StyleMapPanel(QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("styleMapPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    auto* buttons = new QHBoxLayout;
    m_folderButton = new QPushButton(tr("Library folder..."), this);
    m_folderButton->setObjectName(QStringLiteral("styleMapFolderButton"));
    m_pngButton = new QPushButton(tr("Export PNG..."), this);
    m_pngButton->setObjectName(QStringLiteral("styleMapPngButton"));
    m_csvButton = new QPushButton(tr("Export CSV..."), this);
    m_csvButton->setObjectName(QStringLiteral("styleMapCsvButton"));
    m_pngButton->setEnabled(false);
    m_csvButton->setEnabled(false);
    buttons->addWidget(m_folderButton);
    buttons->addStretch(1);
    buttons->addWidget(m_pngButton);
    buttons->addWidget(m_csvButton);
    layout->addLayout(buttons);
    m_progress = new QProgressBar(this);
    m_progress->setObjectName(QStringLiteral("styleMapProgress"));
    m_progress->setTextVisible(true);
    m_progress->hide();
    layout->addWidget(m_progress);
    m_view = new StyleMapView(this);
    layout->addWidget(m_view, 1);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("styleMapStatus"));
    m_status->setWordWrap(true);
    layout->addWidget(m_status);

    m_runner = new session::StyleMapRunner(this);
    connect(m_folderButton, &QPushButton::clicked, this, &StyleMapPanel::chooseFolder);
    connect(m_pngButton, &QPushButton::clicked, this, &StyleMapPanel::onExportPng);
    connect(m_csvButton, &QPushButton::clicked, this, &StyleMapPanel::onExportCsv);
    connect(m_view, &StyleMapView::clipClicked, this, &StyleMapPanel::clipActivated);
    connect(m_runner, &session::StyleMapRunner::progress, this,
        [this](int, int stage, int done, int total) { showProgress(stage, done, total); });
    connect(m_runner, &session::StyleMapRunner::finished, this,
        [this](int, std::shared_ptr<const session::StyleMapData> map) { onFinished(std::move(map)); });
    connect(m_runner, &session::StyleMapRunner::failed, this, [this](int, const QString& message) {
        m_progress->hide();
        m_status->setText(tr("The style map failed: %1").arg(message));
        if (!m_view->map())
            m_view->setMessage(tr("The style map failed: %1").arg(message));
    });
}

void StyleMapPanel::setInputs(const QStringList& inputs)
{
    m_inputs = inputs;
    request();
}

void StyleMapPanel::setResults(const std::vector<session::StylizeResult>& results)
{
    m_extras.clear();
    for (const session::StylizeResult& r : results)
        m_extras.push_back({ r.clip.path, r.clip.clip });
    if (!m_inputs.isEmpty())
        request();
}

void StyleMapPanel::request()
{
    if (m_inputs.isEmpty())
        return;
    session::StyleMapRequest r;
    r.inputs = m_inputs;
    r.extras = m_extras;
    m_runner->request(r);
    // A new library shows its progress; new results on the same map come within a moment.
    if (!m_view->map() || m_view->map()->inputs != m_inputs) {
        m_progress->setRange(0, 0);
        m_progress->setFormat(tr("Reading the clips..."));
        m_progress->show();
        m_status->setText(tr("Mapping %1...").arg(m_inputs.join(QStringLiteral(", "))));
    }
}

void StyleMapPanel::showProgress(int stage, int done, int total)
{
    if (m_view->map() && m_view->map()->inputs == m_inputs)
        return; // only the results' codes: no bar for a moment's work
    m_progress->setRange(0, std::max(1, total));
    m_progress->setValue(done);
    m_progress->setFormat(stage == 0 ? tr("Style codes: %v of %m clips") : tr("t-SNE: iteration %v of %m"));
    m_progress->show();
}

void StyleMapPanel::onFinished(std::shared_ptr<const session::StyleMapData> map)
{
    m_progress->hide();
    m_status->setText(styleMapSummary(*map));
    // The clips without a style label and why, a line each (the status names the first few).
    QStringList unlabelled;
    for (const std::string& clip : model::unlabelledClips(map->clips))
        unlabelled << QString::fromStdString(clip);
    if (unlabelled.size() > kUnlabelledInToolTip)
        unlabelled = unlabelled.mid(0, kUnlabelledInToolTip)
            << tr("and %1 more").arg(unlabelled.size() - kUnlabelledInToolTip);
    m_status->setToolTip(unlabelled.join('\n'));
    m_view->setMap(std::move(map));
    m_pngButton->setEnabled(true);
    m_csvButton->setEnabled(true);
}

QString StyleMapPanel::status() const
{
    return m_status->text();
}

bool StyleMapPanel::isComputing() const
{
    return m_runner->busy();
}

bool StyleMapPanel::exportPng(const QString& file, const QSize& size)
{
    if (!m_view->map())
        return false;
    if (!m_view->renderImage(size).save(file, "PNG")) {
        m_status->setText(tr("Cannot write %1").arg(file));
        return false;
    }
    m_status->setText(tr("Exported the map to %1").arg(file));
    return true;
}

bool StyleMapPanel::exportCsv(const QString& file)
{
    if (!m_view->map())
        return false;
    if (Status st = model::writeTextFile(QFile::encodeName(file).toStdString(), m_view->map()->csv()); !st) {
        m_status->setText(QString::fromStdString(toDisplayString(st.error())));
        return false;
    }
    m_status->setText(tr("Exported the map to %1").arg(file));
    return true;
}

void StyleMapPanel::chooseFolder()
{
    QSettings settings;
    const QString dir = QFileDialog::getExistingDirectory(
        this, tr("Library Folder"), settings.value(QStringLiteral("styleMap/lastDir")).toString());
    if (dir.isEmpty())
        return;
    settings.setValue(QStringLiteral("styleMap/lastDir"), dir);
    setInputs({ dir });
}

void StyleMapPanel::onExportPng()
{
    const QString file = QFileDialog::getSaveFileName(this, tr("Export Style Map"), QString(), tr("PNG (*.png)"));
    if (!file.isEmpty())
        exportPng(file);
}

void StyleMapPanel::onExportCsv()
{
    const QString file = QFileDialog::getSaveFileName(this, tr("Export Style Map"), QString(), tr("CSV (*.csv)"));
    if (!file.isEmpty())
        exportCsv(file);
}

} // namespace ms::widgets
