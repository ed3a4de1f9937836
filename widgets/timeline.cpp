#include "widgets/timeline.h"

#include "widgets/session/document.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace ms::widgets {

namespace {

constexpr int kTrackMargin = 10; // pixels left and right of the track
constexpr int kRulerHeight = 18; // tick labels
constexpr int kRowHeight = 7; // one clip's contact row (left half, right half)

} // namespace

// --- Scrubber ------------------------------------------------------------------------------------

Scrubber::Scrubber(QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("scrubber"));
    setMouseTracking(false);
    setFocusPolicy(Qt::NoFocus);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    setToolTip(tr("Drag to seek. Marks: frames where a clip's left (upper) or right (lower) foot is on the floor."));
}

void Scrubber::setContacts(std::vector<ContactRow> rows)
{
    m_rows = std::move(rows);
    updateGeometry();
    setFixedHeight(sizeHint().height());
    update();
}

QSize Scrubber::sizeHint() const
{
    return QSize(400, kRulerHeight + 8 + std::max<int>(1, int(m_rows.size())) * kRowHeight);
}

QSize Scrubber::minimumSizeHint() const
{
    return QSize(120, sizeHint().height());
}

QRect Scrubber::track() const
{
    return QRect(kTrackMargin, 0, std::max(1, width() - 2 * kTrackMargin), height());
}

int Scrubber::xForTime(double t) const
{
    const QRect r = track();
    if (m_duration <= 0)
        return r.left();
    return r.left() + int(std::lround(std::clamp(t / m_duration, 0.0, 1.0) * (r.width() - 1)));
}

double Scrubber::timeForX(int x) const
{
    const QRect r = track();
    return std::clamp(double(x - r.left()) / std::max(1, r.width() - 1), 0.0, 1.0) * m_duration;
}

void Scrubber::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    const QRect r = track();
    p.fillRect(rect(), palette().color(QPalette::Base));
    // Ruler: a tick every second (every 5 or 10 when long), labelled.
    p.setPen(palette().color(QPalette::Mid));
    p.drawLine(r.left(), kRulerHeight, r.right(), kRulerHeight);
    if (m_duration > 0) {
        const double pxPerSecond = r.width() / m_duration;
        double stepS = 1.0;
        for (double s : { 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0 }) {
            stepS = s;
            if (s * pxPerSecond >= 48)
                break;
        }
        QFont f = font();
        f.setPointSizeF(f.pointSizeF() * 0.8);
        p.setFont(f);
        for (double t = 0; t <= m_duration + 1e-9; t += stepS) {
            const int x = xForTime(t);
            p.setPen(palette().color(QPalette::Mid));
            p.drawLine(x, kRulerHeight - 5, x, kRulerHeight);
            p.setPen(palette().color(QPalette::Text));
            p.drawText(QRect(x + 2, 0, 60, kRulerHeight - 4), Qt::AlignLeft | Qt::AlignVCenter,
                QStringLiteral("%1 s").arg(t, 0, 'g', 4));
        }
    }
    // Contact rows: per clip, the left foot in the upper half, the right foot (darker) in the lower.
    int y = kRulerHeight + 4;
    for (const ContactRow& row : m_rows) {
        auto paintRuns = [&](const std::vector<bool>& flags, const QColor& colour, int top, int h) {
            std::size_t f = 0;
            while (f < flags.size()) {
                if (!flags[f]) {
                    ++f;
                    continue;
                }
                std::size_t e = f;
                while (e + 1 < flags.size() && flags[e + 1])
                    ++e;
                const int x0 = xForTime(double(f) * row.frameTime), x1 = xForTime(double(e) * row.frameTime);
                p.fillRect(QRect(x0, top, std::max(1, x1 - x0 + 1), h), colour);
                f = e + 1;
            }
        };
        paintRuns(row.left, row.colour, y, kRowHeight / 2);
        paintRuns(row.right, row.colour.darker(150), y + kRowHeight / 2, kRowHeight - kRowHeight / 2 - 1);
        y += kRowHeight;
    }
    // Playhead.
    const int x = xForTime(m_time);
    p.setPen(QPen(QColor(220, 40, 40), 2));
    p.drawLine(x, 0, x, height());
}

void Scrubber::mousePressEvent(QMouseEvent* event)
{
    if (event->button() == Qt::LeftButton)
        emit seekRequested(timeForX(event->position().toPoint().x()));
}

void Scrubber::mouseMoveEvent(QMouseEvent* event)
{
    if (event->buttons() & Qt::LeftButton)
        emit seekRequested(timeForX(event->position().toPoint().x()));
}

// --- Timeline ------------------------------------------------------------------------------------

Timeline::Timeline(session::Document& document, QWidget* parent)
    : QWidget(parent)
    , m_doc(document)
{
    setObjectName(QStringLiteral("timeline"));
    session::Clock& clock = m_doc.clock();
    session::ViewOptions& options = m_doc.options();
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(6, 2, 6, 4);
    outer->setSpacing(2);
    m_scrubber = new Scrubber(this);
    outer->addWidget(m_scrubber);

    auto* row = new QHBoxLayout();
    row->setSpacing(6);
    outer->addLayout(row);
    auto noFocus = [](QWidget* w) {
        w->setFocusPolicy(Qt::NoFocus); // Space and the arrows belong to the timeline, not to a button
        return w;
    };
    m_play = new QToolButton(this);
    m_play->setObjectName(QStringLiteral("playButton"));
    m_play->setToolTip(tr("Play / pause (Space)"));
    m_play->setMinimumWidth(56); // "Play" and "Pause" alike, so the row does not jump
    noFocus(m_play);
    m_loop = new QToolButton(this);
    m_loop->setObjectName(QStringLiteral("loopButton"));
    m_loop->setText(tr("Loop"));
    m_loop->setToolTip(tr("Loop: each clip starts again at its own end"));
    m_loop->setCheckable(true);
    noFocus(m_loop);
    m_speedBox = new QComboBox(this);
    m_speedBox->setObjectName(QStringLiteral("speedBox"));
    for (double s : session::Clock::kSpeeds)
        m_speedBox->addItem(QStringLiteral("%1x").arg(s), s);
    m_speedBox->setToolTip(tr("Playback speed"));
    noFocus(m_speedBox);
    m_frame = new QSpinBox(this);
    m_frame->setObjectName(QStringLiteral("frameBox"));
    m_frame->setToolTip(tr("Timeline frame: type one and press Enter"));
    m_frame->setKeyboardTracking(false);
    m_frame->setFocusPolicy(Qt::ClickFocus);
    m_frame->setAccessibleName(tr("Frame"));
    m_label = new QLabel(this);
    m_label->setObjectName(QStringLiteral("frameLabel"));
    // Room for clips up to about ten minutes; the row fits a 1366 px window with both docks open.
    m_label->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("/ 0000  000.000 s / 000.000 s")));
    m_inPlace = new QCheckBox(tr("In place"), this);
    m_inPlace->setObjectName(QStringLiteral("inPlaceBox"));
    m_inPlace->setToolTip(tr("Remove the root's translation on the floor and its yaw"));
    noFocus(m_inPlace);
    m_follow = new QCheckBox(tr("Follow"), this);
    m_follow->setObjectName(QStringLiteral("followBox"));
    m_follow->setToolTip(tr("Follow root: each camera moves along with its figure"));
    noFocus(m_follow);
    m_link = new QCheckBox(tr("Link"), this);
    m_link->setObjectName(QStringLiteral("linkBox"));
    m_link->setToolTip(tr("Link cameras: every viewport looks through one camera"));
    noFocus(m_link);
    auto* gridLabel = new QLabel(tr("Grid"), this);
    m_grid = new QSpinBox(this);
    m_grid->setObjectName(QStringLiteral("gridBox"));
    m_grid->setRange(1, session::ViewOptions::kMaxCells);
    m_grid->setToolTip(tr("Number of viewports (1 to %1)").arg(session::ViewOptions::kMaxCells));
    noFocus(m_grid);
    gridLabel->setBuddy(m_grid);

    row->addWidget(m_play);
    row->addWidget(m_loop);
    row->addWidget(m_speedBox);
    row->addWidget(m_frame);
    row->addWidget(m_label);
    row->addStretch(1);
    row->addWidget(m_inPlace);
    row->addWidget(m_follow);
    row->addWidget(m_link);
    row->addWidget(gridLabel);
    row->addWidget(m_grid);

    // Widgets -> document.
    connect(m_play, &QToolButton::clicked, &clock, &session::Clock::togglePlay);
    connect(m_loop, &QToolButton::toggled, &clock, &session::Clock::setLoop);
    connect(m_speedBox, &QComboBox::activated, this,
        [this](int i) { m_doc.clock().setSpeed(m_speedBox->itemData(i).toDouble()); });
    connect(m_frame, &QSpinBox::valueChanged, &clock, &session::Clock::seekFrame);
    connect(m_inPlace, &QCheckBox::toggled, &options, &session::ViewOptions::setInPlace);
    connect(m_follow, &QCheckBox::toggled, &options, &session::ViewOptions::setFollowRoot);
    connect(m_link, &QCheckBox::toggled, &options, &session::ViewOptions::setLinkedCameras);
    connect(m_grid, &QSpinBox::valueChanged, &options, &session::ViewOptions::setGridSize);
    connect(m_scrubber, &Scrubber::seekRequested, &clock, &session::Clock::seek);
    // Document -> widgets.
    connect(&clock, &session::Clock::rangeChanged, this, &Timeline::showClock);
    connect(&clock, &session::Clock::loopChanged, this, &Timeline::showClock);
    connect(&clock, &session::Clock::timeChanged, this, &Timeline::showClock);
    connect(&clock, &session::Clock::playingChanged, this, &Timeline::showClock);
    connect(&clock, &session::Clock::speedChanged, this, &Timeline::showClock);
    connect(&options, &session::ViewOptions::changed, this, &Timeline::showOptions);
    setFocusPolicy(Qt::ClickFocus);
    showClock();
    showOptions();
}

Timeline::~Timeline() = default;

void Timeline::setContacts(std::vector<ContactRow> rows)
{
    m_scrubber->setContacts(std::move(rows));
}

void Timeline::showClock()
{
    const session::Clock& clock = m_doc.clock();
    m_scrubber->setRange(clock.duration());
    m_scrubber->setTime(clock.time());
    m_play->setText(clock.isPlaying() ? tr("Pause") : tr("Play"));
    const QSignalBlocker b1(m_loop), b2(m_speedBox), b3(m_frame);
    m_loop->setChecked(clock.loop());
    m_speedBox->setCurrentIndex(m_speedBox->findData(clock.speed()));
    m_frame->setRange(0, clock.frameCount() - 1);
    m_frame->setValue(clock.frame());
    m_frame->setEnabled(clock.duration() > 0);
    m_label->setText(clock.duration() <= 0 ? tr("No clip")
                                           : tr("/ %1  %2 s / %3 s")
                                                 .arg(clock.frameCount() - 1)
                                                 .arg(clock.time(), 0, 'f', 3)
                                                 .arg(clock.duration(), 0, 'f', 3));
}

void Timeline::showOptions()
{
    const session::ViewOptions& o = m_doc.options();
    const QSignalBlocker b1(m_inPlace), b2(m_follow), b3(m_link), b4(m_grid);
    m_inPlace->setChecked(o.inPlace());
    m_follow->setChecked(o.followRoot());
    m_link->setChecked(o.linkedCameras());
    m_grid->setValue(o.gridSize());
}

bool Timeline::handleKey(QKeyEvent* event)
{
    if (event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
        return false;
    session::Clock& clock = m_doc.clock();
    switch (event->key()) {
    case Qt::Key_Right: clock.step(1); return true;
    case Qt::Key_Left: clock.step(-1); return true;
    case Qt::Key_Up: clock.step(10); return true;
    case Qt::Key_Down: clock.step(-10); return true;
    case Qt::Key_End: clock.seek(clock.duration()); return true;
    default: return false;
    }
}

void Timeline::keyPressEvent(QKeyEvent* event)
{
    if (handleKey(event))
        event->accept();
    else
        QWidget::keyPressEvent(event);
}

} // namespace ms::widgets
