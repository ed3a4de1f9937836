#pragma once
// The timeline under the viewports, a view of the document's clock and view options: a scrubber
// showing each clip's foot contacts, play/pause, loop, speed 0.25x to 4x, the frame (typed or
// stepped), and the view toggles (in place, follow root, linked cameras, grid size).
//
// Keys (handled by handleKey(), which the main window calls for keys nobody else took): Left/Right
// one frame, Up/Down ten frames, End last frame. Space is the window's Play/Pause shortcut.

#include <QColor>
#include <QWidget>

#include <vector>

class QCheckBox;
class QComboBox;
class QKeyEvent;
class QLabel;
class QSpinBox;
class QToolButton;

namespace ms::session {
class Document;
}

namespace ms::widgets {

// Contact marks of one clip: frames where its left / right foot touches the floor.
struct ContactRow {
    QColor colour;
    double frameTime = 1.0 / 30.0;
    std::vector<bool> left;
    std::vector<bool> right;
};

class Scrubber : public QWidget
{
    Q_OBJECT

public:
    explicit Scrubber(QWidget* parent = nullptr);
    void setRange(double duration)
    {
        m_duration = duration;
        update();
    }
    void setTime(double t)
    {
        m_time = t;
        update();
    }
    void setContacts(std::vector<ContactRow> rows);
    // x position of a time, and the time at an x position (both in widget pixels).
    int xForTime(double t) const;
    double timeForX(int x) const;
    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

signals:
    void seekRequested(double seconds);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;

private:
    QRect track() const;
    double m_duration = 0.0;
    double m_time = 0.0;
    std::vector<ContactRow> m_rows;
};

class Timeline : public QWidget
{
    Q_OBJECT

public:
    explicit Timeline(session::Document& document, QWidget* parent = nullptr);
    ~Timeline() override;

    void setContacts(std::vector<ContactRow> rows);
    // Left/Right, Up/Down, End; returns whether the key was used.
    bool handleKey(QKeyEvent* event);

    Scrubber* scrubber() const { return m_scrubber; }

protected:
    void keyPressEvent(QKeyEvent* event) override;

private:
    void showClock();
    void showOptions();

    session::Document& m_doc;
    Scrubber* m_scrubber = nullptr;
    QToolButton* m_play = nullptr;
    QToolButton* m_loop = nullptr;
    QComboBox* m_speedBox = nullptr;
    QSpinBox* m_frame = nullptr;
    QLabel* m_label = nullptr;
    QCheckBox* m_inPlace = nullptr;
    QCheckBox* m_follow = nullptr;
    QCheckBox* m_link = nullptr;
    QSpinBox* m_grid = nullptr;
};

} // namespace ms::widgets
