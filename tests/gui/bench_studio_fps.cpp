// bench_studio_fps: frames per second of the studio's viewport grid while clips play.
//   xvfb-run -a -s "-screen 0 1920x1080x24" build/bin/bench_studio_fps [--frames N] [--size WxH]
//                                                     [--grid N] [--clips N] [--no-fxaa] [--paused] [--scale S]
//                                                     [--offscreen]
// Default: 8 skeletons playing in a 3x3 grid, 1280x720, shown on screen (Xvfb + Mesa llvmpipe), each
// frame advances the clock by 1/60 s, moves every skeleton and repaints synchronously (VTK render,
// blit, Qt composition and swap). The view is in its playing state, as the studio's timeline puts it
// during playback: FXAA skipped and VTK at --scale (default 0.5, the studio's "Half Resolution While
// Playing" default) of the pixels per axis; --scale 1 renders full resolution, --paused as a paused
// view does (full resolution and FXAA). Prints fps, ms per frame (mean, median, p95) and the process
// CPU time per frame (llvmpipe's threads included, less sensitive to other load). Not a ctest.

#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/clip_loader.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QSurfaceFormat>
#include <QWindow>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <ctime>

int main(int argc, char** argv)
{
    int frames = 300, width = 1280, height = 720, grid = 9, clipCount = 8;
    bool fxaa = true;
    double scale = 0.5; // playback resolution (SceneView::setPlaybackResolution)
    bool labels = true;
    bool paused = false; // render as a paused view does (FXAA on), for comparison
    bool offscreen = false; // renderImage() into an FBO, no window: the render cost without composition
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--frames" && i + 1 < argc)
            frames = std::max(10, std::atoi(argv[++i]));
        else if (a == "--grid" && i + 1 < argc)
            grid = std::clamp(std::atoi(argv[++i]), 1, 9);
        else if (a == "--clips" && i + 1 < argc)
            clipCount = std::clamp(std::atoi(argv[++i]), 1, 9);
        else if (a == "--size" && i + 1 < argc && std::sscanf(argv[i + 1], "%dx%d", &width, &height) == 2)
            ++i;
        else if (a == "--no-fxaa")
            fxaa = false;
        else if (a == "--scale" && i + 1 < argc)
            scale = std::atof(argv[++i]);
        else if (a == "--no-labels")
            labels = false;
        else if (a == "--paused")
            paused = true;
        else if (a == "--offscreen")
            offscreen = true;
        else {
            std::fprintf(stderr,
                "usage: bench_studio_fps [--frames N] [--size WxH] [--grid N] [--clips N] [--no-fxaa] [--paused] "
                "[--scale S] [--offscreen]\n");
            return 2;
        }
    }
    if (!std::getenv("DISPLAY") || !*std::getenv("DISPLAY")) {
        std::fprintf(
            stderr, "bench_studio_fps: needs an X display; run under xvfb-run -a -s \"-screen 0 1920x1080x24\"\n");
        return 1;
    }

    // 01_01, 01_03, Boxing_Toes and Bandai-Namco clips when ../shared/data has them; repeats otherwise.
    const std::filesystem::path models = MS_ASSIMP_MODELS;
    const std::filesystem::path bandai = std::filesystem::path(MS_SHARED_DATA) / "bandai-namco" / "dataset-2" / "data";
    std::vector<std::filesystem::path> candidates
        = { models / "BVH" / "01_01.bvh", models / "BVH" / "Boxing_Toes.bvh", models / "BVH" / "01_03.bvh" };
    for (const char* name :
        { "dataset-2_run_normal_002.bvh", "dataset-2_walk_happy_001.bvh", "dataset-2_dance_normal_001.bvh",
            "dataset-2_walk_angry_001.bvh", "dataset-2_kick_normal_001.bvh", "dataset-2_walk_normal_001.bvh" })
        if (std::filesystem::exists(bandai / name))
            candidates.push_back(bandai / name);
    if (std::filesystem::exists(bandai) && candidates.size() < 8)
        for (const auto& e : std::filesystem::directory_iterator(bandai))
            if (e.path().extension() == ".bvh" && candidates.size() < 12)
                candidates.push_back(e.path());

    QSurfaceFormat::setDefaultFormat(ms::render::SceneView::surfaceFormat());
    QApplication app(argc, argv);

    std::vector<std::shared_ptr<const ms::io::Clip>> clips;
    std::vector<std::string> names;
    for (const auto& p : candidates) {
        if (int(clips.size()) == clipCount)
            break;
        auto clip = ms::widgets::loadClipFile(QString::fromStdString(p.string()));
        if (clip) {
            clips.push_back(*clip);
            names.push_back(p.filename().string());
        }
    }
    if (clips.empty()) {
        std::fprintf(stderr, "bench_studio_fps: no clip found (assimp-testmodels missing?)\n");
        return 1;
    }
    for (std::size_t i = 0; int(clips.size()) < clipCount; ++i) {
        clips.push_back(clips[i]);
        names.push_back(names[i]);
    }

    ms::render::SceneView view;
    view.setWindowTitle(QStringLiteral("bench_studio_fps"));
    view.resize(width, height);
    view.setGridSize(grid);
    view.setAntiAliasing(fxaa);
    view.setPlaybackResolution(scale);
    view.setLabelsVisible(labels);
    view.setPlaying(!paused); // as the timeline does while playing (FXAA waits for the paused frame)
    for (std::size_t i = 0; i < clips.size(); ++i)
        view.addClipToCell(int(i) % grid, clips[i], ms::render::clipColour(int(i)));
    if (!offscreen)
        view.show();
    QElapsedTimer wait;
    wait.start();
    while (!offscreen && (!view.windowHandle() || !view.windowHandle()->isExposed()) && wait.elapsed() < 5000)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 50);

    double t = 0.0;
    auto frame = [&] {
        t += 1.0 / 60.0;
        if (t > view.duration())
            t = 0.0;
        view.setTime(t);
        if (offscreen) {
            (void)view.renderImage();
        } else {
            view.repaint();
            QCoreApplication::processEvents();
        }
    };
    for (int i = 0; i < 20; ++i) // warm up: shaders, buffers
        frame();

    std::vector<double> ms;
    ms.reserve(std::size_t(frames));
    auto cpuNow = [] {
        timespec ts {};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return double(ts.tv_sec) + double(ts.tv_nsec) / 1e9;
    };
    const double cpu0 = cpuNow();
    QElapsedTimer total;
    total.start();
    for (int i = 0; i < frames; ++i) {
        QElapsedTimer one;
        one.start();
        frame();
        ms.push_back(double(one.nsecsElapsed()) / 1e6);
    }
    const double seconds = double(total.nsecsElapsed()) / 1e9;
    const double cpuSeconds = cpuNow() - cpu0;
    std::sort(ms.begin(), ms.end());
    const double fps = frames / seconds;
    std::printf("playback resolution: %.2f of the pixels per axis\n", paused ? 1.0 : view.playbackResolution());
    std::printf("bench_studio_fps: %d clips in %d viewports (%dx%d grid), %dx%d, FXAA %s, %s, %d frames\n",
        int(clips.size()), grid, view.gridShape().width(), view.gridShape().height(), width, height,
        fxaa && paused ? "on" : "off (playing)", offscreen ? "offscreen renderImage()" : "on screen, repaint()",
        frames);
    for (std::size_t i = 0; i < names.size(); ++i)
        std::printf("  viewport %d: %s\n", int(i) % grid + 1, names[i].c_str());
    std::printf("fps: %.1f\nms/frame: %.2f mean, %.2f median, %.2f p95\n", fps, 1000.0 * seconds / frames,
        ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 95 / 100)]);
    // Process CPU time (llvmpipe's threads included): what a frame costs independent of other load.
    std::printf("cpu ms/frame: %.2f (all threads)\n", 1000.0 * cpuSeconds / frames);
    std::printf("target >= 60 fps: %s\n", fps >= 60.0 ? "met" : "NOT met");
    return 0;
}
