#pragma once
// The studio's one clock: time in seconds shared by every clip, playback, looping and speed. Each
// clip shows its own frame nearest the clock's time by its own frame time (clips of different rates
// play together) and, when looping, loops on its own length. Qt Core only.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

namespace ms::session {

class Clock : public QObject
{
    Q_OBJECT

public:
    static constexpr double kSpeeds[] = { 0.25, 0.5, 1.0, 2.0, 4.0 };

    // The one time-to-frame rule: the frame nearest `seconds` for frames `frameTime` apart.
    static int frameAt(double seconds, double frameTime);
    // The frame a clip of `frameCount` frames shows at `seconds`: frameAt(), then looped on the clip's
    // own length (loop) or held at its last frame.
    static int clipFrameAt(double seconds, double frameTime, int frameCount, bool loop);

    explicit Clock(QObject* parent = nullptr);

    // Range: the longest clip (seconds) and the frame time frames are counted in (the smallest among
    // the clips; 1/30 s without clips).
    void setRange(double duration, double frameTime);
    double duration() const { return m_duration; }
    double frameTime() const { return m_frameTime; }
    int frameCount() const; // timeline frames, at least 1

    double time() const { return m_time; }
    int frame() const { return frameAt(m_time, m_frameTime); }
    void seek(double seconds); // clamped to [0, duration]
    void seekFrame(int frame);
    void step(int frames); // wraps when looping

    void play();
    void pause();
    void togglePlay();
    bool isPlaying() const { return m_timer.isActive(); }
    void setLoop(bool loop);
    bool loop() const { return m_loop; }
    // Snaps to the nearest of kSpeeds.
    void setSpeed(double speed);
    double speed() const { return m_speed; }

    // Advances by `realSeconds` of playback at the current speed: wraps at the end when looping,
    // stops there otherwise. The playback timer calls it with the real time since its last tick.
    void advance(double realSeconds);

signals:
    void timeChanged(double seconds);
    void rangeChanged();
    void playingChanged(bool playing);
    void loopChanged(bool loop);
    void speedChanged(double speed);

private:
    void tick();

    QTimer m_timer;
    QElapsedTimer m_elapsed;
    double m_duration = 0.0;
    double m_frameTime = 1.0 / 30.0;
    double m_time = 0.0;
    double m_speed = 1.0;
    bool m_loop = true;
};

} // namespace ms::session
