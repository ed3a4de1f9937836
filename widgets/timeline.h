#pragma once
// The timeline under the viewports: one clock in seconds for every clip (reference-field.md C6), a
// scrubber showing frame and time with each clip's foot contacts marked, play/pause, loop, speed
// 0.25x to 4x, and the view toggles (in place, follow root, linked cameras, grid size).
//
// Keys (handled by handleKey(), which the main window calls for keys nobody else took):
//   Space play/pause, Left/Right one frame, Up/Down ten frames, End last frame (Home is frame-all).

#include <QColor>
#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <vector>

class QCheckBox;
class QComboBox;
class QKeyEvent;
class QLabel;
class QSpinBox;
class QToolButton;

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
    static constexpr double kMinSpeed = 0.25;
    static constexpr double kMaxSpeed = 4.0;

    explicit Timeline(QWidget* parent = nullptr);
    ~Timeline() override;

    // Clock range: longest clip (seconds) and the frame time the frame counter and steps use.
    void setRange(double duration, double frameTime);
    double duration() const { return m_duration; }
    double frameTime() const { return m_frameTime; }
    void setContacts(std::vector<ContactRow> rows);

    double time() const { return m_time; }
    int frame() const;
    int frameCount() const;
    void seek(double seconds); // clamped to [0, duration]
    void seekFrame(int frame);
    void step(int frames); // wraps when looping

    void play();
    void pause();
    void togglePlay();
    bool isPlaying() const { return m_timer.isActive(); }
    void setLoop(bool loop);
    bool loop() const;
    // One of 0.25, 0.5, 1, 2, 4 (others snap to the nearest).
    void setSpeed(double speed);
    double speed() const { return m_speed; }

    void setInPlace(bool on);
    bool inPlace() const;
    void setFollowRoot(bool on);
    bool followRoot() const;
    void setLinkedCameras(bool on);
    bool linkedCameras() const;
    void setGridSize(int cells);
    int gridSize() const;

    // Space, arrows, Home/End; returns whether the key was used.
    bool handleKey(QKeyEvent* event);

    Scrubber* scrubber() const { return m_scrubber; }

signals:
    void timeChanged(double seconds);
    void playingChanged(bool playing);
    void inPlaceToggled(bool on);
    void followRootToggled(bool on);
    void linkedCamerasToggled(bool on);
    void gridSizeChanged(int cells);
    void loopToggled(bool on);
    void speedChanged(double speed);

protected:
    void keyPressEvent(QKeyEvent* event) override;

private:
    void tick();
    void updateLabel();

    Scrubber* m_scrubber = nullptr;
    QToolButton* m_play = nullptr;
    QToolButton* m_loop = nullptr;
    QComboBox* m_speedBox = nullptr;
    QCheckBox* m_inPlace = nullptr;
    QCheckBox* m_follow = nullptr;
    QCheckBox* m_link = nullptr;
    QSpinBox* m_grid = nullptr;
    QLabel* m_label = nullptr;
    QTimer m_timer;
    QElapsedTimer m_clock;
    double m_duration = 0.0;
    double m_frameTime = 1.0 / 30.0;
    double m_time = 0.0;
    double m_speed = 1.0;
};

} // namespace ms::widgets
