// motionstyle-studio: the Qt 6 + VTK authoring app. Also a headless renderer for checks and docs:
//   motionstyle-studio walk.bvh --screenshot walk.png --frame 100 --size 1280x720
//   motionstyle-studio a.bvh b.bvh c.bvh d.bvh --grid 4 --screenshot grid.png
//   motionstyle-studio --content walk.bvh --label elderly --samples 4 --screenshot styles.png
//   motionstyle-studio --map library/ --screenshot map.png
//   motionstyle-studio --content walk.bvh --label elderly --samples 2 --mix sample1,content --screenshot mix.png

#include "render/grid_layout.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/document/clip_loader.h"
#include "widgets/document/document.h"
#include "widgets/document/result_mix.h"
#include "widgets/document/stylize_job.h"
#include "widgets/document/workspace_state.h"
#include "widgets/main_window.h"
#include "widgets/style_map_view.h"

#include <QApplication>
#include <QImage>
#include <QSurfaceFormat>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

// "Usage:" and "or:", one line each, as GNU programs write them: help2man makes them the man page's
// SYNOPSIS (app/man/).
constexpr const char* kUsage
    = "Usage: motionstyle-studio [CLIP...] [--grid N] [--screenshot OUT.png] [--frame N] [--size WxH]\n"
      "  or:  motionstyle-studio --content CLIP (--reference REF... | --label NAME | --prior) [OPTION...]\n"
      "  or:  motionstyle-studio --map DIR [--map DIR...] [--content CLIP ...] [--screenshot OUT.png]\n"
      "\n"
      "Opens the clips (BVH, FBX, glTF, GLB, Collada) in the studio; a project file (.msproj, saved by\n"
      "File > Save Project) opens its workspace.\n"
      "\n"
      "With --content, the style panel restyles CLIP as 'motionstyle stylize' does (same seed, same\n"
      "result) and shows it in viewport 1 with its samples in the next viewports:\n"
      "  --content CLIP        the content clip (any mappable humanoid skeleton)\n"
      "  --reference REF       a reference clip or folder of clips (repeat for several)\n"
      "  --label NAME          a style label of the supervised model ('motionstyle styles' lists them)\n"
      "  --prior               a random style from the unsupervised model's prior\n"
      "  --samples N           1 to 9 samples beside the content (default 4)\n"
      "  --seed S              sample i uses seed S + i (default 1)\n"
      "  --strength W          0 keeps the content's style, 1 (default) applies the target fully\n"
      "  --no-cleanup          no foot locking\n"
      "  --mix UPPER,LOWER     the body mix on: upper body from UPPER, lower body and root from LOWER,\n"
      "                        each 'content' or 'sampleN' (1-based), shown after the samples\n"
      "\n"
      "  --map DIR             the Style Map dock maps the style codes of DIR's clips (searched\n"
      "                        recursively; repeat for several folders or files), as 'motionstyle map'\n"
      "                        does; with --screenshot, the map is rendered (default 1200x860) instead\n"
      "                        of the 3D view, with --content's results marked as stars\n"
      "\n"
      "  --screenshot OUT.png  render the 3D view to OUT.png without showing a window, then exit\n"
      "  --frame N             timeline frame to show (default 0; the timeline counts frames of the\n"
      "                        highest-rate clip, other clips show their frame nearest that time)\n"
      "  --grid N              N viewports (1 to 12); clips go to viewports 1, 2, ... in order. Wins\n"
      "                        over the grid saved by the last session\n"
      "  --size WxH            screenshot size in pixels (default 1280x720)\n"
      "  --version             print the version and exit\n"
      "  -h, --help            show this help\n"
      "\n"
      "Needs an X display; without one, run under xvfb-run -a -s \"-screen 0 1920x1080x24\".\n";

struct Options {
    std::vector<std::string> clips;
    std::string screenshot;
    int frame = 0;
    int grid = 0; // 0: not given
    int width = 1280;
    int height = 720;
    bool help = false;
    bool version = false;
    // The style panel.
    std::string content;
    std::vector<std::string> references;
    std::string label;
    bool prior = false;
    int samples = 4;
    int seed = 1;
    double strength = 1.0;
    bool cleanup = true;
    bool samplesGiven = false, seedGiven = false, strengthGiven = false;
    std::vector<std::string> maps; // the style map's folders
    bool sizeGiven = false;
    ms::document::BodyMix mix; // --mix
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

// "content" or "sampleN" / "N" (1-based).
bool parseMixSide(const std::string& text, ms::document::ResultRef& out)
{
    if (text == "content") {
        out = { ms::document::ResultRef::Kind::Content, 0 };
        return true;
    }
    int n = 0;
    const std::string number = text.rfind("sample", 0) == 0 ? text.substr(6) : text;
    if (!parseInt(number.c_str(), n) || n < 1 || n > ms::document::kMaxSamples)
        return false;
    out = { ms::document::ResultRef::Kind::Sample, n - 1 };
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
        } else if (a == "--version") {
            o.version = true;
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
            if (!parseInt(v, o.grid) || o.grid < 1 || o.grid > ms::render::kMaxCells) {
                fail("--grid expects 1 to 12 viewports, got '" + std::string(v) + "'");
                return false;
            }
        } else if (a == "--size") {
            const char* v = value("--size");
            if (!v)
                return false;
            const std::string s = v;
            const std::size_t x = s.find_first_of("xX");
            if (x == std::string::npos || !parseInt(s.substr(0, x).c_str(), o.width)
                || !parseInt(s.substr(x + 1).c_str(), o.height) || o.width < 16 || o.height < 16 || o.width > 8192
                || o.height > 8192) {
                fail("--size expects WxH between 16x16 and 8192x8192, got '" + s + "'");
                return false;
            }
            o.sizeGiven = true;
        } else if (a == "--map") {
            const char* v = value("--map");
            if (!v)
                return false;
            o.maps.push_back(v);
        } else if (a == "--content" || a == "--reference" || a == "--label") {
            const char* v = value(a.c_str());
            if (!v)
                return false;
            if (a == "--content")
                o.content = v;
            else if (a == "--reference")
                o.references.push_back(v);
            else
                o.label = v;
        } else if (a == "--mix") {
            const char* v = value("--mix");
            if (!v)
                return false;
            const std::string m = v;
            const std::size_t comma = m.find(',');
            if (comma == std::string::npos || !parseMixSide(m.substr(0, comma), o.mix.upper)
                || !parseMixSide(m.substr(comma + 1), o.mix.lower)) {
                fail("--mix expects UPPER,LOWER, each 'content' or 'sampleN', got '" + m + "'");
                return false;
            }
            o.mix.enabled = true;
        } else if (a == "--prior") {
            o.prior = true;
        } else if (a == "--no-cleanup") {
            o.cleanup = false;
        } else if (a == "--samples" || a == "--seed") {
            const char* v = value(a.c_str());
            if (!v)
                return false;
            int& out = a == "--samples" ? o.samples : o.seed;
            if (!parseInt(v, out) || (a == "--samples" && (out < 1 || out > ms::document::kMaxSamples))) {
                fail(a == "--samples" ? "--samples expects 1 to " + std::to_string(ms::document::kMaxSamples)
                            + ", got '" + std::string(v) + "'"
                                      : "--seed expects an integer >= 0, got '" + std::string(v) + "'");
                return false;
            }
            (a == "--samples" ? o.samplesGiven : o.seedGiven) = true;
        } else if (a == "--strength") {
            const char* v = value("--strength");
            if (!v)
                return false;
            char* end = nullptr;
            o.strength = std::strtod(v, &end);
            if (!v[0] || *end || !(o.strength >= 0 && o.strength <= 1)) {
                fail("--strength expects a number from 0 to 1, got '" + std::string(v) + "'");
                return false;
            }
            o.strengthGiven = true;
        } else if (a.size() > 1 && a[0] == '-' && a != "-") {
            fail("unknown option '" + a + "'");
            return false;
        } else {
            o.clips.push_back(a);
        }
    }
    const int sources = int(!o.references.empty()) + int(!o.label.empty()) + int(o.prior);
    if (!o.content.empty() && sources != 1) {
        fail("--content needs exactly one style source: --reference REF, --label NAME or --prior");
        return false;
    }
    if (o.content.empty()
        && (sources > 0 || o.samplesGiven || o.seedGiven || o.strengthGiven || !o.cleanup || o.mix.enabled)) {
        fail("the style options need --content CLIP");
        return false;
    }
    return true;
}

// Qt warns when run as root without XDG_RUNTIME_DIR; give it a private directory for this run,
// removed again when the process ends normally.
class RuntimeDir
{
public:
    RuntimeDir()
    {
        if (std::getenv("XDG_RUNTIME_DIR"))
            return;
        char dir[] = "/tmp/motionstyle-runtime-XXXXXX";
        if (mkdtemp(dir)) { // created with mode 0700
            m_dir = dir;
            setenv("XDG_RUNTIME_DIR", dir, 1);
        }
    }
    ~RuntimeDir()
    {
        std::error_code ignored;
        if (!m_dir.empty())
            std::filesystem::remove_all(m_dir, ignored);
    }
    RuntimeDir(const RuntimeDir&) = delete;
    RuntimeDir& operator=(const RuntimeDir&) = delete;

private:
    std::string m_dir;
};

// The style the command line asks for (--reference, --prior or --label, samples, seed, strength,
// clean-up) into `r`.
void styleRequestOf(const Options& o, ms::document::StylizeRequest& r)
{
    r.source = !o.references.empty() ? ms::document::StylizeRequest::Source::Reference
        : o.prior                    ? ms::document::StylizeRequest::Source::Prior
                                     : ms::document::StylizeRequest::Source::Label;
    for (const std::string& ref : o.references)
        r.references << QString::fromLocal8Bit(ref.c_str());
    r.label = QString::fromStdString(o.label);
    r.samples = o.samples;
    r.seed = static_cast<unsigned long long>(o.seed);
    r.strength = o.strength;
    r.cleanup = o.cleanup;
}

// Renders the Style Map dock's view of the --map folders (what the dock computes, on this thread),
// with --content's results marked.
int takeMapScreenshot(const Options& o)
{
    ms::document::StyleMapRequest request;
    for (const std::string& m : o.maps)
        request.inputs << QString::fromLocal8Bit(m.c_str());
    if (!o.content.empty()) {
        ms::document::StylizeRequest r;
        r.contentPath = QString::fromLocal8Bit(o.content.c_str());
        styleRequestOf(o, r);
        auto results = ms::document::StylizeRunner::runNow(r);
        if (!results) {
            fail(ms::document::printable(ms::toDisplayString(results.error())).toStdString());
            return 1;
        }
        for (const ms::document::StylizeResult& res : *results)
            request.extras.push_back({ res.clip.path, res.clip.clip });
    }
    auto progress = [](ms::model::StyleMapStage stage, int done, int total) {
        if (stage == ms::model::StyleMapStage::Codes && done % 500 == 0 && done < total)
            std::fprintf(stderr, "motionstyle-studio: style codes of %d of %d clips\n", done, total);
        return true;
    };
    auto map = ms::document::StyleMapRunner::runNow(request, progress);
    if (!map) {
        fail(ms::document::printable(ms::toDisplayString(map.error())).toStdString());
        return 1;
    }
    for (const QString& why : (*map)->skipped)
        std::fprintf(stderr, "motionstyle-studio: skipped %s\n", why.toLocal8Bit().constData());
    std::fprintf(
        stderr, "motionstyle-studio: style map: %s\n", ms::widgets::styleMapSummary(**map).toLocal8Bit().constData());
    ms::widgets::StyleMapView view;
    view.setMap(*map);
    const QImage image = view.renderImage(o.sizeGiven ? QSize(o.width, o.height) : QSize(1200, 860));
    if (!image.save(QString::fromLocal8Bit(o.screenshot.c_str()), "PNG")) {
        fail("cannot write '" + o.screenshot + "'");
        return 1;
    }
    return 0;
}

// Renders what the studio's viewports show, through the same document rules (one clock, each clip
// at its own frame), with the frame stamp and the axis and scale markers.
int takeScreenshot(const Options& o)
{
    int grid = o.grid > 0 ? o.grid : 1;
    ms::document::Document doc;
    doc.options().setGridSize(grid);
    for (std::size_t i = 0; i < o.clips.size(); ++i) {
        auto clip = ms::document::loadClip(QString::fromLocal8Bit(o.clips[i].c_str()));
        if (!clip) {
            fail(ms::document::printable(ms::toDisplayString(clip.error())).toStdString());
            return 1;
        }
        doc.library().show(doc.library().add(std::move(clip).value()), int(i) % grid);
    }
    if (!o.content.empty()) {
        // The content in viewport 1, its samples after it, as the style panel shows them.
        ms::document::StylizeRequest r;
        r.contentPath = QString::fromLocal8Bit(o.content.c_str());
        auto content = ms::document::loadClip(r.contentPath);
        if (!content) {
            fail(ms::document::printable(ms::toDisplayString(content.error())).toStdString());
            return 1;
        }
        r.content = content->clip;
        styleRequestOf(o, r);
        auto results = ms::document::StylizeRunner::runNow(r);
        if (!results) {
            fail(ms::document::printable(ms::toDisplayString(results.error())).toStdString());
            return 1;
        }
        if (o.mix.enabled) {
            // After the samples, as the body-mix dock shows it.
            ms::document::ResultMixer mixer;
            auto mixed = mixer.mix(r.contentPath, r.content, *results, o.mix);
            if (!mixed) {
                fail(ms::document::printable(ms::toDisplayString(mixed.error())).toStdString());
                return 1;
            }
            results->push_back(std::move(mixed).value());
        }
        doc.library().clearCell(0);
        grid = std::min(ms::render::kMaxCells, 1 + int(results->size()));
        doc.options().setGridSize(grid);
        doc.library().show(doc.library().add(std::move(content).value()), 0);
        for (std::size_t i = 0; i + 1 < std::size_t(grid); ++i)
            doc.library().show(doc.library().add((*results)[i].clip), int(i) + 1);
    }
    ms::document::Clock& clock = doc.clock();
    const bool anyClip = !o.clips.empty() || !o.content.empty();
    if (anyClip && o.frame >= clock.frameCount())
        std::fprintf(stderr, "motionstyle-studio: warning: frame %d is past the end (%d frames); showing the last\n",
            o.frame, clock.frameCount());
    clock.seekFrame(o.frame);

    ms::render::SceneView view;
    view.setAttribute(Qt::WA_DontShowOnScreen);
    const qreal dpr = view.devicePixelRatioF();
    view.resize(qRound(o.width / dpr), qRound(o.height / dpr));
    view.setGridSize(grid);
    view.setActiveCellFrameVisible(false);
    std::vector<int> frames;
    for (int cell = 0; cell < grid; ++cell) {
        for (int row : doc.library().rowsIn(cell)) {
            const ms::document::LibraryClip& c = doc.library().at(row);
            view.addClipToCell(cell, c.geometry, c.analysis, ms::render::clipColour(c.colourIndex));
            frames.push_back(doc.clipFrame(row));
        }
    }
    view.setClipFrames(frames);
    if (anyClip)
        view.setStamp(QStringLiteral("frame %1 / %2   %3 s")
                          .arg(clock.frame())
                          .arg(clock.frameCount() - 1)
                          .arg(clock.time(), 0, 'f', 3));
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
    if (options.version) { // needs no display
        std::printf("motionstyle-studio %s\n", MS_VERSION);
        return 0;
    }
    // Without X, Qt's xcb plugin and VTK both abort; say why instead.
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) {
        fail("no X display (DISPLAY is not set); run under xvfb-run -a -s \"-screen 0 1920x1080x24\"");
        return 1;
    }
    const RuntimeDir runtimeDir;

    // Before QApplication: every GL context, Qt's and VTK's, must share this format (a context of
    // another format cannot share VTK's buffers and renders black).
    QSurfaceFormat::setDefaultFormat(ms::render::SceneView::surfaceFormat());
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyle"));
    QApplication::setApplicationName(QStringLiteral("motionstyle-studio"));
    QApplication::setApplicationVersion(QStringLiteral(MS_VERSION));
    QApplication::setApplicationDisplayName(QApplication::tr("MotionStyle Studio"));

    if (!options.screenshot.empty())
        return options.maps.empty() ? takeScreenshot(options) : takeMapScreenshot(options);

    ms::widgets::MainWindow window;
    ms::widgets::MainWindow::StartOptions start;
    for (const std::string& c : options.clips)
        start.clips << QString::fromLocal8Bit(c.c_str());
    start.grid = options.grid;
    start.frame = options.frame;
    ms::widgets::MainWindow::StyleStart style;
    style.content = QString::fromLocal8Bit(options.content.c_str());
    for (const std::string& r : options.references)
        style.references << QString::fromLocal8Bit(r.c_str());
    style.label = QString::fromStdString(options.label);
    style.prior = options.prior;
    style.cleanup = options.cleanup;
    style.mix = options.mix;
    if (options.samplesGiven)
        style.samples = options.samples;
    if (options.seedGiven)
        style.seed = options.seed;
    if (options.strengthGiven)
        style.strength = options.strength;
    QObject::connect(window.findChild<ms::document::ClipLoader*>(), &ms::document::ClipLoader::failed,
        [](const QString&, const QString& message) { fail(message.toStdString()); });
    window.start(start);
    window.startStyling(style);
    if (!options.maps.empty()) {
        QStringList maps;
        for (const std::string& m : options.maps)
            maps << QString::fromLocal8Bit(m.c_str());
        window.styleMapPanel()->setInputs(maps);
    }
    window.show();
    return app.exec();
}
