#include "widgets/timeline.h"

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

constexpr double kSpeeds[] = { 0.25, 0.5, 1.0, 2.0, 4.0 };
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

Timeline::Timeline(QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("timeline"));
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
    m_play->setMinimumWidth(64);
    noFocus(m_play);
    m_loop = new QToolButton(this);
    m_loop->setObjectName(QStringLiteral("loopButton"));
    m_loop->setText(tr("Loop"));
    m_loop->setCheckable(true);
    m_loop->setChecked(true);
    noFocus(m_loop);
    m_speedBox = new QComboBox(this);
    m_speedBox->setObjectName(QStringLiteral("speedBox"));
    for (double s : kSpeeds)
        m_speedBox->addItem(QStringLiteral("%1x").arg(s), s);
    m_speedBox->setCurrentIndex(2);
    m_speedBox->setToolTip(tr("Playback speed"));
    noFocus(m_speedBox);
    m_label = new QLabel(this);
    m_label->setObjectName(QStringLiteral("frameLabel"));
    m_label->setMinimumWidth(
        fontMetrics().horizontalAdvance(QStringLiteral("Frame 00000 / 00000   0000.000 s / 0000.000 s")));
    m_inPlace = new QCheckBox(tr("In place"), this);
    m_inPlace->setObjectName(QStringLiteral("inPlaceBox"));
    m_inPlace->setToolTip(tr("Remove the root's translation on the floor and its yaw"));
    noFocus(m_inPlace);
    m_follow = new QCheckBox(tr("Follow root"), this);
    m_follow->setObjectName(QStringLiteral("followBox"));
    noFocus(m_follow);
    m_link = new QCheckBox(tr("Link cameras"), this);
    m_link->setObjectName(QStringLiteral("linkBox"));
    noFocus(m_link);
    auto* gridLabel = new QLabel(tr("Grid"), this);
    m_grid = new QSpinBox(this);
    m_grid->setObjectName(QStringLiteral("gridBox"));
    m_grid->setRange(1, 9);
    m_grid->setToolTip(tr("Number of viewports (1 to 9)"));
    noFocus(m_grid);
    gridLabel->setBuddy(m_grid);

    row->addWidget(m_play);
    row->addWidget(m_loop);
    row->addWidget(m_speedBox);
    row->addWidget(m_label);
    row->addStretch(1);
    row->addWidget(m_inPlace);
    row->addWidget(m_follow);
    row->addWidget(m_link);
    row->addWidget(gridLabel);
    row->addWidget(m_grid);

    m_timer.setTimerType(Qt::PreciseTimer);
    m_timer.setInterval(15);
    connect(&m_timer, &QTimer::timeout, this, &Timeline::tick);
    connect(m_play, &QToolButton::clicked, this, &Timeline::togglePlay);
    connect(m_loop, &QToolButton::toggled, this, &Timeline::loopToggled);
    connect(m_speedBox, &QComboBox::currentIndexChanged, this, [this](int i) {
        m_speed = m_speedBox->itemData(i).toDouble();
        emit speedChanged(m_speed);
    });
    connect(m_inPlace, &QCheckBox::toggled, this, &Timeline::inPlaceToggled);
    connect(m_follow, &QCheckBox::toggled, this, &Timeline::followRootToggled);
    connect(m_link, &QCheckBox::toggled, this, &Timeline::linkedCamerasToggled);
    connect(m_grid, &QSpinBox::valueChanged, this, &Timeline::gridSizeChanged);
    connect(m_scrubber, &Scrubber::seekRequested, this, &Timeline::seek);
    setFocusPolicy(Qt::ClickFocus);
    pause();
    updateLabel();
}

Timeline::~Timeline() = default;

void Timeline::setRange(double duration, double frameTime)
{
    m_duration = std::max(0.0, duration);
    m_frameTime = frameTime > 0 ? frameTime : 1.0 / 30.0;
    m_scrubber->setRange(m_duration);
    if (m_time > m_duration)
        seek(m_duration);
    updateLabel();
}

void Timeline::setContacts(std::vector<ContactRow> rows)
{
    m_scrubber->setContacts(std::move(rows));
}

int Timeline::frame() const
{
    return int(std::floor(m_time / m_frameTime + 0.5));
}

int Timeline::frameCount() const
{
    return int(std::floor(m_duration / m_frameTime + 0.5)) + 1;
}

void Timeline::seek(double seconds)
{
    seconds = std::clamp(seconds, 0.0, m_duration);
    if (seconds == m_time)
        return;
    m_time = seconds;
    m_scrubber->setTime(m_time);
    updateLabel();
    emit timeChanged(m_time);
}

void Timeline::seekFrame(int frame)
{
    seek(std::max(0, frame) * m_frameTime);
}

void Timeline::step(int frames)
{
    const int n = frameCount();
    int f = frame() + frames;
    if (loop() && n > 1)
        f = ((f % n) + n) % n;
    seekFrame(std::clamp(f, 0, std::max(0, n - 1)));
}

void Timeline::play()
{
    if (m_duration <= 0)
        return;
    if (!loop() && m_time >= m_duration)
        seek(0.0); // play again from the start
    m_clock.start();
    m_timer.start();
    m_play->setText(tr("Pause"));
    emit playingChanged(true);
}

void Timeline::pause()
{
    const bool was = m_timer.isActive();
    m_timer.stop();
    m_play->setText(tr("Play"));
    if (was)
        emit playingChanged(false);
}

void Timeline::togglePlay()
{
    if (isPlaying())
        pause();
    else
        play();
}

void Timeline::setLoop(bool loop)
{
    m_loop->setChecked(loop);
}

bool Timeline::loop() const
{
    return m_loop->isChecked();
}

void Timeline::setSpeed(double speed)
{
    int best = 0;
    for (int i = 0; i < int(std::size(kSpeeds)); ++i)
        if (std::abs(std::log2(kSpeeds[i] / std::max(speed, 1e-3)))
            < std::abs(std::log2(kSpeeds[best] / std::max(speed, 1e-3))))
            best = i;
    m_speedBox->setCurrentIndex(best);
}

void Timeline::setInPlace(bool on)
{
    m_inPlace->setChecked(on);
}
bool Timeline::inPlace() const
{
    return m_inPlace->isChecked();
}
void Timeline::setFollowRoot(bool on)
{
    m_follow->setChecked(on);
}
bool Timeline::followRoot() const
{
    return m_follow->isChecked();
}
void Timeline::setLinkedCameras(bool on)
{
    m_link->setChecked(on);
}
bool Timeline::linkedCameras() const
{
    return m_link->isChecked();
}
void Timeline::setGridSize(int cells)
{
    m_grid->setValue(cells);
}
int Timeline::gridSize() const
{
    return m_grid->value();
}

bool Timeline::handleKey(QKeyEvent* event)
{
    if (event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
        return false;
    switch (event->key()) {
    case Qt::Key_Space: togglePlay(); return true;
    case Qt::Key_Right: step(1); return true;
    case Qt::Key_Left: step(-1); return true;
    case Qt::Key_Up: step(10); return true;
    case Qt::Key_Down: step(-10); return true;
    case Qt::Key_End: seek(m_duration); return true;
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

void Timeline::tick()
{
    const double dt = double(m_clock.nsecsElapsed()) * 1e-9;
    m_clock.start();
    double t = m_time + dt * m_speed;
    if (t > m_duration) {
        if (loop() && m_duration > 0) {
            t = std::fmod(t, m_duration);
        } else {
            t = m_duration;
            pause();
        }
    }
    seek(t);
}

void Timeline::updateLabel()
{
    m_label->setText(m_duration <= 0 && frameCount() <= 1 ? tr("No clip")
                                                          : tr("Frame %1 / %2   %3 s / %4 s")
                                                                .arg(frame())
                                                                .arg(frameCount() - 1)
                                                                .arg(m_time, 0, 'f', 3)
                                                                .arg(m_duration, 0, 'f', 3));
}

} // namespace ms::widgets
