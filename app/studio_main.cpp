// motionstyle-studio: the Qt 6 + VTK authoring app. Also a headless renderer for checks and docs:
//   motionstyle-studio walk.bvh --screenshot walk.png --frame 100 --size 1280x720
//   motionstyle-studio a.bvh b.bvh c.bvh d.bvh --grid 4 --screenshot grid.png

#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/clip_loader.h"
#include "widgets/main_window.h"

#include <QApplication>
#include <QImage>
#include <QSurfaceFormat>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

constexpr const char* kUsage =
    "usage: motionstyle-studio [CLIP...] [--grid N] [--screenshot OUT.png] [--frame N] [--size WxH]\n"
    "\n"
    "Opens the clips (BVH, FBX, glTF, GLB, Collada) in the studio.\n"
    "\n"
    "  --screenshot OUT.png  render the 3D view to OUT.png without showing a window, then exit\n"
    "  --frame N             timeline frame to show (default 0; the timeline counts frames of the\n"
    "                        highest-rate clip, other clips show their frame nearest that time)\n"
    "  --grid N              N viewports (1 to 9); clips go to viewports 1, 2, ... in order\n"
    "  --size WxH            screenshot size in pixels (default 1280x720)\n"
    "  -h, --help            show this help\n"
    "\n"
    "Needs an X display; without one, run under xvfb-run -a -s \"-screen 0 1920x1080x24\".\n";

struct Options {
    std::vector<std::string> clips;
    std::string screenshot;
    int frame = 0;
    int grid = 1;
    int width = 1280;
    int height = 720;
    bool help = false;
};

void fail(const std::string& message)
{
    std::fprintf(stderr, "motionstyle-studio: error: %s\n", message.c_str());
}

bool parseInt(const char* text, int& out)
{
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (!text[0] || *end || v < 0 || v > 1000000)
        return false;
    out = int(v);
    return true;
}

// Parsed by hand, before QApplication exists: --help and usage errors must work without a display.
bool parseOptions(int argc, char** argv, Options& o)
{
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char* name) -> const char* {
            if (i + 1 >= argc) {
                fail(std::string(name) + " needs a value");
                return nullptr;
            }
            return argv[++i];
        };
        if (a == "-h" || a == "--help") {
            o.help = true;
        } else if (a == "--screenshot") {
            const char* v = value("--screenshot");
            if (!v)
                return false;
            o.screenshot = v;
        } else if (a == "--frame") {
            const char* v = value("--frame");
            if (!v)
                return false;
            if (!parseInt(v, o.frame)) {
                fail("--frame expects a frame index >= 0, got '" + std::string(v) + "'");
                return false;
            }
        } else if (a == "--grid") {
            const char* v = value("--grid");
            if (!v)
                return false;
            if (!parseInt(v, o.grid) || o.grid < 1 || o.grid > 9) {
                fail("--grid expects 1 to 9 viewports, got '" + std::string(v) + "'");
                return false;
            }
        } else if (a == "--size") {
            const char* v = value("--size");
            if (!v)
                return false;
            const std::string s = v;
            const std::size_t x = s.find_first_of("xX");
            if (x == std::string::npos || !parseInt(s.substr(0, x).c_str(), o.width) ||
                !parseInt(s.substr(x + 1).c_str(), o.height) || o.width < 16 || o.height < 16 || o.width > 8192 ||
                o.height > 8192) {
                fail("--size expects WxH between 16x16 and 8192x8192, got '" + s + "'");
                return false;
            }
        } else if (a.size() > 1 && a[0] == '-' && a != "-") {
            fail("unknown option '" + a + "'");
            return false;
        } else {
            o.clips.push_back(a);
        }
    }
    return true;
}

// Qt warns when run as root without XDG_RUNTIME_DIR; give it a private directory instead.
void ensureRuntimeDir()
{
    if (std::getenv("XDG_RUNTIME_DIR"))
        return;
    char dir[] = "/tmp/motionstyle-runtime-XXXXXX";
    if (mkdtemp(dir)) // created with mode 0700
        setenv("XDG_RUNTIME_DIR", dir, 1);
}

int takeScreenshot(const Options& o)
{
    ms::render::SceneView view;
    view.setAttribute(Qt::WA_DontShowOnScreen);
    const qreal dpr = view.devicePixelRatioF();
    view.resize(qRound(o.width / dpr), qRound(o.height / dpr));
    view.setGridSize(o.grid);
    view.setActiveCellFrameVisible(false);
    for (std::size_t i = 0; i < o.clips.size(); ++i) {
        auto clip = ms::widgets::loadClipFile(QString::fromLocal8Bit(o.clips[i].c_str()));
        if (!clip) {
            fail(ms::toDisplayString(clip.error()));
            return 1;
        }
        view.addClipToCell(int(i) % o.grid, *clip, ms::render::clipColour(int(i)));
    }
    if (!o.clips.empty() && o.frame >= view.frameCount())
        std::fprintf(stderr, "motionstyle-studio: warning: frame %d is past the end (%d frames); showing the last\n",
                     o.frame, view.frameCount());
    view.setFrame(o.frame);
    view.frameAll();
    QImage image = view.renderImage();
    if (image.isNull()) {
        fail("rendering failed (no OpenGL context)");
        return 1;
    }
    if (image.width() != o.width || image.height() != o.height)
        image = image.scaled(o.width, o.height, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    if (!image.save(QString::fromLocal8Bit(o.screenshot.c_str()), "PNG")) {
        fail("cannot write '" + o.screenshot + "'");
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    Options options;
    if (!parseOptions(argc, argv, options)) {
        std::fputs("Try 'motionstyle-studio --help'.\n", stderr);
        return 2;
    }
    if (options.help) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    // Without X, Qt's xcb plugin and VTK both abort; say why instead (reference-engineering.md 2e).
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) {
        fail("no X display (DISPLAY is not set); run under xvfb-run -a -s \"-screen 0 1920x1080x24\"");
        return 1;
    }
    ensureRuntimeDir();

    // Before QApplication: every GL context, Qt's and VTK's, must share this format (pitfall 6).
    QSurfaceFormat::setDefaultFormat(ms::render::SceneView::surfaceFormat());
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyle"));
    QApplication::setApplicationName(QStringLiteral("motionstyle-studio"));
    QApplication::setApplicationDisplayName(QApplication::tr("MotionStyle Studio"));

    if (!options.screenshot.empty())
        return takeScreenshot(options);

    ms::widgets::MainWindow window;
    QStringList clips;
    for (const std::string& c : options.clips)
        clips << QString::fromLocal8Bit(c.c_str());
    if (options.grid > 1)
        window.setGridSize(options.grid);
    const int loaded = window.openFiles(clips, /*distribute=*/options.grid > 1);
    if (loaded < clips.size())
        fail(window.lastError().isEmpty() ? std::string("a clip failed to load") : window.lastError().toStdString());
    window.setFrame(options.frame);
    window.show();
    return app.exec();
}
