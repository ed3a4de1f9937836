// bench_studio_fps: frames per second of the studio's viewport grid while clips play.
//   xvfb-run -a -s "-screen 0 1920x1080x24" build/bin/bench_studio_fps [--frames N] [--size WxH]
//                                                     [--grid N] [--clips N] [--no-fxaa] [--paused] [--scale S]
//                                                     [--offscreen]
// Default: 8 skeletons playing in a 3x3 grid, 1280x720, shown on screen (Xvfb + Mesa llvmpipe), each
// frame advances the clock by 1/60 s, moves every skeleton and repaints synchronously (VTK render,
// blit, Qt composition and swap). The view is in its playing state, as the studio's clock puts it
// during playback: FXAA skipped and VTK at --scale (default 1, full resolution, the studio's default)
// of the pixels per axis; --paused renders as a paused view does (FXAA on). Runs, in one process: a
// bare VTK render window with a ground plane per viewport (no Qt: the machine's drawing ceiling), the
// studio's empty view, the studio with the clips, each for the grid and for one viewport; the studio's
// figures are quoted as ratios to the ceiling and to its own empty view. Prints fps, ms per frame (mean, median, p95)
// and the process CPU time per frame (llvmpipe's threads included, less sensitive to other load). Not a ctest.

#include "render/grid_layout.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "render/vtk/scene.h"
#include "widgets/session/clip_loader.h"
#include "widgets/session/document.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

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
    double scale = 1.0; // playback resolution (SceneView::setPlaybackResolution): the studio's default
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

    ms::session::Document doc;
    std::vector<std::string> names;
    for (const auto& p : candidates) {
        if (doc.library().count() == clipCount)
            break;
        auto clip = ms::session::loadClip(QString::fromStdString(p.string()));
        if (clip) {
            doc.library().add(std::move(clip).value());
            names.push_back(p.filename().string());
        }
    }
    if (doc.library().count() == 0) {
        std::fprintf(stderr, "bench_studio_fps: no clip found (assimp-testmodels missing?)\n");
        return 1;
    }
    const int distinct = doc.library().count();
    for (int i = 0; int(names.size()) < clipCount; ++i)
        names.push_back(names[std::size_t(i % distinct)]);

    ms::render::SceneView view;
    view.setWindowTitle(QStringLiteral("bench_studio_fps"));
    view.resize(width, height);
    view.setAntiAliasing(fxaa);
    view.setPlaybackResolution(scale);
    view.setLabelsVisible(labels);
    view.setPlaying(!paused); // as the timeline does while playing (FXAA waits for the paused frame)
    if (!offscreen)
        view.show();
    QElapsedTimer wait;
    wait.start();
    while (!offscreen && (!view.windowHandle() || !view.windowHandle()->isExposed()) && wait.elapsed() < 5000)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 50);

    auto cpuNow = [] {
        timespec ts {};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return double(ts.tv_sec) + double(ts.tv_nsec) / 1e9;
    };
    struct Figure {
        double fps, meanMs, medianMs, p95Ms, cpuMs;
    };
    // Plays `shown` clips (library rows, repeated) in `cells` viewports for `frames` frames, the clock
    // advancing 1/60 s a frame and every clip at its own frame by the document's rule.
    auto measure = [&](int cells, int shown) {
        view.clearClips();
        view.setGridSize(cells);
        for (int c = 0; c < ms::session::ClipLibrary::kMaxCells; ++c)
            doc.library().clearCell(c);
        doc.options().setGridSize(cells);
        for (int i = 0; i < shown; ++i) {
            const int row = i % distinct;
            doc.library().show(row, i % cells);
        }
        std::vector<int> order;
        for (int c = 0; c < cells; ++c)
            for (int row : doc.library().rowsIn(c)) {
                const ms::session::LibraryClip& lc = doc.library().at(row);
                view.addClipToCell(c, lc.geometry, lc.analysis, ms::render::clipColour(int(order.size())));
                order.push_back(row);
            }
        view.frameAll();
        double t = 0.0;
        std::vector<int> clipFrames(order.size());
        auto frame = [&] {
            t += 1.0 / 60.0;
            doc.clock().seek(t > doc.clock().duration() ? (t = 0.0) : t);
            for (std::size_t k = 0; k < order.size(); ++k)
                clipFrames[k] = doc.clipFrame(order[k]);
            view.setClipFrames(clipFrames);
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
        return Figure { frames / seconds, 1000.0 * seconds / frames, ms[ms.size() / 2],
            ms[std::min(ms.size() - 1, ms.size() * 95 / 100)], 1000.0 * cpuSeconds / frames };
    };
    auto print = [&](const char* what, const Figure& f, const Figure* ceiling) {
        std::printf("%-34s %6.1f fps  ms/frame %6.2f mean %6.2f median %6.2f p95  cpu ms/frame %6.2f", what, f.fps,
            f.meanMs, f.medianMs, f.p95Ms, f.cpuMs);
        if (ceiling)
            std::printf("  = %.2f of the empty grid", f.fps / ceiling->fps);
        std::printf("\n");
    };

    // The machine's drawing ceiling: a bare VTK render window (no Qt) with a ground plane in each of the
    // grid's viewports, at the same size.
    auto bareVtk = [&](int cells) {
        vtkNew<vtkRenderWindow> window;
        window->SetSize(width, height);
        window->SetMultiSamples(0);
        const QSize shape = ms::render::gridShape(cells);
        std::vector<vtkSmartPointer<vtkRenderer>> renderers;
        for (int c = 0; c < cells; ++c) {
            auto r = vtkSmartPointer<vtkRenderer>::New();
            const int col = c % shape.width(), row = c / shape.width();
            r->SetViewport(double(col) / shape.width(), 1.0 - double(row + 1) / shape.height(),
                double(col + 1) / shape.width(), 1.0 - double(row) / shape.height());
            vtkNew<vtkPlaneSource> plane;
            plane->SetOrigin(-40, 0, -40);
            plane->SetPoint1(40, 0, -40);
            plane->SetPoint2(-40, 0, 40);
            vtkNew<vtkPolyDataMapper> mapper;
            mapper->SetInputConnection(plane->GetOutputPort());
            vtkNew<vtkActor> actor;
            actor->SetMapper(mapper);
            r->AddActor(actor);
            r->GetActiveCamera()->SetPosition(3, 1.5, 3);
            r->GetActiveCamera()->SetFocalPoint(0, 0.9, 0);
            window->AddRenderer(r);
            renderers.push_back(r);
        }
        for (int i = 0; i < 20; ++i)
            window->Render();
        const double cpu0 = cpuNow();
        QElapsedTimer total;
        total.start();
        std::vector<double> ms;
        for (int i = 0; i < frames; ++i) {
            QElapsedTimer one;
            one.start();
            for (auto& r : renderers)
                r->GetActiveCamera()->Azimuth(0.2);
            window->Render();
            ms.push_back(double(one.nsecsElapsed()) / 1e6);
        }
        const double seconds = double(total.nsecsElapsed()) / 1e9;
        std::sort(ms.begin(), ms.end());
        return Figure { frames / seconds, 1000.0 * seconds / frames, ms[ms.size() / 2],
            ms[std::min(ms.size() - 1, ms.size() * 95 / 100)], 1000.0 * (cpuNow() - cpu0) / frames };
    };

    // The studio's own scenes (sky, floor, skeletons, trajectories) in a bare VTK render window: what
    // the studio would draw without the QOpenGLWidget's framebuffer and Qt's composition.
    auto scenesInVtk = [&](int cells, int shown) {
        vtkNew<vtkRenderWindow> window;
        window->SetSize(width, height);
        window->SetMultiSamples(0);
        const QSize shape = ms::render::gridShape(cells);
        std::vector<std::unique_ptr<ms::render::Scene>> scenes;
        for (int c = 0; c < cells; ++c) {
            scenes.push_back(std::make_unique<ms::render::Scene>());
            vtkRenderer* r = scenes.back()->renderer();
            const int col = c % shape.width(), row = c / shape.width();
            r->SetViewport(double(col) / shape.width(), 1.0 - double(row + 1) / shape.height(),
                double(col + 1) / shape.width(), 1.0 - double(row) / shape.height());
            window->AddRenderer(r);
        }
        std::vector<std::pair<int, int>> where; // (cell, row)
        for (int i = 0; i < shown; ++i) {
            const ms::session::LibraryClip& lc = doc.library().at(i % distinct);
            scenes[std::size_t(i % cells)]->addClip(lc.geometry, lc.analysis, ms::render::clipColour(i));
            where.emplace_back(i % cells, i % distinct);
        }
        for (int c = 0; c < cells; ++c)
            scenes[std::size_t(c)]->frameAll(double(width) / shape.width() / (double(height) / shape.height()));
        double t = 0.0;
        auto frame = [&] {
            t += 1.0 / 60.0;
            doc.clock().seek(t > doc.clock().duration() ? (t = 0.0) : t);
            std::vector<int> local(std::size_t(cells), 0);
            for (const auto& [cell, row] : where)
                scenes[std::size_t(cell)]->setClipFrame(local[std::size_t(cell)]++, doc.clipFrame(row));
            for (auto& sc : scenes)
                sc->framesChanged();
            window->Render();
        };
        for (int i = 0; i < 20; ++i)
            frame();
        const double cpu0 = cpuNow();
        QElapsedTimer total;
        total.start();
        std::vector<double> ms;
        for (int i = 0; i < frames; ++i) {
            QElapsedTimer one;
            one.start();
            frame();
            ms.push_back(double(one.nsecsElapsed()) / 1e6);
        }
        const double seconds = double(total.nsecsElapsed()) / 1e9;
        std::sort(ms.begin(), ms.end());
        return Figure { frames / seconds, 1000.0 * seconds / frames, ms[ms.size() / 2],
            ms[std::min(ms.size() - 1, ms.size() * 95 / 100)], 1000.0 * (cpuNow() - cpu0) / frames };
    };

    // The studio's empty grid: floor, sky, blit and Qt's composition, no figures (floor, sky, blit, composition, no
    // figures): the studio's figures are quoted against it, measured in the same run.
    const Figure bareGrid = bareVtk(grid);
    const Figure bareOne = bareVtk(1);
    const Figure scenesGrid = scenesInVtk(grid, clipCount);
    const Figure scenesOne = scenesInVtk(1, 1);
    const Figure emptyGrid = measure(grid, 0);
    const Figure studio = measure(grid, clipCount);
    const Figure emptyOne = measure(1, 0);
    const Figure one = measure(1, 1);
    std::printf("playback resolution: %.2f of the pixels per axis\n", paused ? 1.0 : view.playbackResolution());
    std::printf("bench_studio_fps: %dx%d, FXAA %s, %s, %d frames each\n", width, height,
        fxaa && paused ? "on" : "off (playing)", offscreen ? "offscreen renderImage()" : "on screen, repaint()",
        frames);
    for (int i = 0; i < clipCount; ++i)
        std::printf("  viewport %d: %s\n", i % grid + 1, names[std::size_t(i)].c_str());
    const std::string gridName = std::to_string(grid) + " viewports";
    std::printf("ratios: to the bare VTK ground planes (the machine's ceiling), then to the studio's empty view\n");
    auto print2 = [&](const std::string& what, const Figure& f, const Figure& bare, const Figure* empty) {
        print(what.c_str(), f, nullptr);
        std::printf("%34s %.2f of bare VTK", "", f.fps / bare.fps);
        if (empty)
            std::printf(", %.2f of the studio's empty view", f.fps / empty->fps);
        std::printf("\n");
    };
    print(("bare VTK ground planes, " + gridName).c_str(), bareGrid, nullptr);
    print2("studio, empty, " + gridName, emptyGrid, bareGrid, nullptr);
    print2("studio, " + std::to_string(clipCount) + " clips, " + gridName, studio, bareGrid, &emptyGrid);
    print2("its scenes in bare VTK, " + gridName, scenesGrid, bareGrid, nullptr);
    print("bare VTK ground plane, 1 viewport", bareOne, nullptr);
    print2("studio, empty, 1 viewport", emptyOne, bareOne, nullptr);
    print2("studio, 1 clip, 1 viewport", one, bareOne, &emptyOne);
    print2("its scene in bare VTK, 1 viewport", scenesOne, bareOne, nullptr);
    std::printf("target >= 60 fps (%d clips): %s\n", clipCount, studio.fps >= 60.0 ? "met" : "NOT met");
    return 0;
}
