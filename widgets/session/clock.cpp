#include "widgets/session/clock.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace ms::session {

int Clock::frameAt(double seconds, double frameTime)
{
    if (!(frameTime > 0))
        return 0;
    return int(std::floor(std::max(0.0, seconds) / frameTime + 0.5));
}

int Clock::clipFrameAt(double seconds, double frameTime, int frameCount, bool loop)
{
    if (frameCount <= 0)
        return 0;
    const int f = frameAt(seconds, frameTime);
    return loop ? f % frameCount : std::min(f, frameCount - 1);
}

Clock::Clock(QObject* parent)
    : QObject(parent)
{
    // About 60 ticks a second; each tick advances by the real time elapsed, so a slow frame does not
    // slow the clock down.
    m_timer.setTimerType(Qt::PreciseTimer);
    m_timer.setInterval(15);
    connect(&m_timer, &QTimer::timeout, this, &Clock::tick);
}

void Clock::setRange(double duration, double frameTime)
{
    duration = std::max(0.0, duration);
    frameTime = frameTime > 0 ? frameTime : 1.0 / 30.0;
    if (duration == m_duration && frameTime == m_frameTime)
        return;
    m_duration = duration;
    m_frameTime = frameTime;
    if (m_duration <= 0)
        pause();
    emit rangeChanged();
    if (m_time > m_duration)
        seek(m_duration);
}

int Clock::frameCount() const
{
    return frameAt(m_duration, m_frameTime) + 1;
}

void Clock::seek(double seconds)
{
    seconds = std::clamp(seconds, 0.0, m_duration);
    if (seconds == m_time)
        return;
    m_time = seconds;
    emit timeChanged(m_time);
}

void Clock::seekFrame(int frame)
{
    seek(std::max(0, frame) * m_frameTime);
}

void Clock::step(int frames)
{
    const int n = frameCount();
    int f = frame() + frames;
    if (m_loop && n > 1)
        f = ((f % n) + n) % n;
    seekFrame(std::clamp(f, 0, n - 1));
}

void Clock::play()
{
    if (m_duration <= 0 || isPlaying())
        return;
    if (!m_loop && m_time >= m_duration)
        seek(0.0); // play again from the start
    m_elapsed.start();
    m_timer.start();
    emit playingChanged(true);
}

void Clock::pause()
{
    if (!isPlaying())
        return;
    m_timer.stop();
    emit playingChanged(false);
}

void Clock::togglePlay()
{
    if (isPlaying())
        pause();
    else
        play();
}

void Clock::setLoop(bool loop)
{
    if (loop == m_loop)
        return;
    m_loop = loop;
    emit loopChanged(loop);
}

void Clock::setSpeed(double speed)
{
    auto distance = [&](double s) { return std::abs(std::log2(s / std::max(speed, 1e-3))); };
    double best = kSpeeds[0];
    for (double s : kSpeeds)
        if (distance(s) < distance(best))
            best = s;
    if (best == m_speed)
        return;
    m_speed = best;
    emit speedChanged(best);
}

void Clock::tick()
{
    const double dt = double(m_elapsed.nsecsElapsed()) * 1e-9;
    m_elapsed.start();
    advance(dt);
}

void Clock::advance(double realSeconds)
{
    double t = m_time + realSeconds * m_speed;
    if (t > m_duration) {
        if (m_loop && m_duration > 0) {
            t = std::fmod(t, m_duration);
        } else {
            t = m_duration;
            pause();
        }
    }
    seek(t);
}

} // namespace ms::session
