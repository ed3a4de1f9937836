// motionstyle-studio: the Qt 6 + VTK authoring app. Also a headless renderer for checks and docs:
//   motionstyle-studio walk.bvh --screenshot walk.png --frame 100 --size 1280x720
//   motionstyle-studio a.bvh b.bvh c.bvh d.bvh --grid 4 --screenshot grid.png
//   motionstyle-studio --content walk.bvh --label elderly --samples 4 --screenshot styles.png
//   motionstyle-studio --map library/ --screenshot map.png
//   motionstyle-studio --content walk.bvh --label elderly --samples 2 --mix sample1,content --screenshot mix.png

#include "io/limits.h"
#include "render/grid_layout.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/main_window.h"
#include "widgets/session/clip_loader.h"
#include "widgets/session/document.h"
#include "widgets/session/result_mix.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace_state.h"
#include "widgets/style_map_view.h"
#include "widgets/view_sync.h"

#include <QApplication>
#include <QCommandLineParser>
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
      "  --seed S              sample i uses seed S + i (default 1; S + i at most 2147483647)\n"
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
    ms::session::BodyMix mix; // --mix
};

void fail(const std::string& message)
{
    std::fprintf(stderr, "motionstyle-studio: error: %s\n", message.c_str());
}

// A whole number from `low` to `high`.
bool parseInt(const QString& text, long long low, long long high, long long& out)
{
    bool ok = false;
    out = text.toLongLong(&ok);
    return ok && out >= low && out <= high;
}

// "content" or "sampleN" / "N" (1-based).
bool parseMixSide(const QString& text, ms::session::ResultRef& out)
{
    if (text == QLatin1String("content")) {
        out = { ms::session::ResultRef::Kind::Content, 0 };
        return true;
    }
    long long n = 0;
    const QString number = text.startsWith(QLatin1String("sample")) ? text.mid(6) : text;
    if (!parseInt(number, 1, ms::session::kMaxSamples, n))
        return false;
    out = { ms::session::ResultRef::Kind::Sample, int(n - 1) };
    return true;
}

// QCommandLineParser on the arguments as given, before QApplication exists: --help and usage errors
// must work without a display. The help text is kUsage (help2man reads its layout).
bool parseOptions(int argc, char** argv, Options& o)
{
    QStringList arguments;
    for (int i = 0; i < argc; ++i)
        arguments << QString::fromLocal8Bit(argv[i]);
    QCommandLineParser p;
    p.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    const QCommandLineOption help(QStringList { "h", "help" }), version("version"), screenshot("screenshot", {}, "OUT"),
        frame("frame", {}, "N"), grid("grid", {}, "N"), size("size", {}, "WxH"), map("map", {}, "DIR"),
        content("content", {}, "CLIP"), reference("reference", {}, "REF"), label("label", {}, "NAME"), prior("prior"),
        noCleanup("no-cleanup"), samples("samples", {}, "N"), seed("seed", {}, "S"), strength("strength", {}, "W"),
        mix("mix", {}, "UPPER,LOWER");
    p.addOptions({ help, version, screenshot, frame, grid, size, map, content, reference, label, prior, noCleanup,
        samples, seed, strength, mix });
    p.addPositionalArgument("CLIP", "clips or a project to open", "[CLIP...]");
    if (!p.parse(arguments)) {
        fail(p.errorText().toStdString());
        return false;
    }
    auto bad = [](const QString& option, const QString& expected, const QString& value) {
        fail(QStringLiteral("--%1 expects %2, got '%3'").arg(option, expected, value).toStdString());
        return false;
    };
    o.help = p.isSet(help);
    o.version = p.isSet(version);
    o.screenshot = p.value(screenshot).toLocal8Bit().toStdString();
    long long n = 0;
    if (p.isSet(frame)) {
        if (!parseInt(p.value(frame), 0, 100000000, n))
            return bad("frame", "a frame index >= 0", p.value(frame));
        o.frame = int(n);
    }
    if (p.isSet(grid)) {
        if (!parseInt(p.value(grid), 1, ms::render::kMaxCells, n))
            return bad("grid", "1 to 12 viewports", p.value(grid));
        o.grid = int(n);
    }
    if (p.isSet(size)) {
        const QStringList wh = p.value(size).toLower().split(QLatin1Char('x'));
        long long w = 0, h = 0;
        if (wh.size() != 2 || !parseInt(wh[0], 16, 8192, w) || !parseInt(wh[1], 16, 8192, h))
            return bad("size", "WxH between 16x16 and 8192x8192", p.value(size));
        o.width = int(w);
        o.height = int(h);
        o.sizeGiven = true;
    }
    for (const QString& m : p.values(map))
        o.maps.push_back(m.toLocal8Bit().toStdString());
    o.content = p.value(content).toLocal8Bit().toStdString();
    for (const QString& r : p.values(reference))
        o.references.push_back(r.toLocal8Bit().toStdString());
    o.label = p.value(label).toStdString();
    o.prior = p.isSet(prior);
    o.cleanup = !p.isSet(noCleanup);
    if (p.isSet(mix)) {
        const QStringList sides = p.value(mix).split(QLatin1Char(','));
        if (sides.size() != 2 || !parseMixSide(sides[0], o.mix.upper) || !parseMixSide(sides[1], o.mix.lower))
            return bad("mix", "UPPER,LOWER, each 'content' or 'sampleN'", p.value(mix));
        o.mix.enabled = true;
    }
    if ((o.samplesGiven = p.isSet(samples))) {
        if (!parseInt(p.value(samples), 1, ms::session::kMaxSamples, n))
            return bad("samples", QStringLiteral("1 to %1").arg(ms::session::kMaxSamples), p.value(samples));
        o.samples = int(n);
    }
    if ((o.seedGiven = p.isSet(seed))) {
        // Sample k uses seed + k: the last sample's seed must be in range too.
        const long long most = ms::limits::kMaxSeed - (o.samples - 1);
        if (!parseInt(p.value(seed), 0, most, n))
            return bad("seed", QStringLiteral("a whole number from 0 to %1 (%2 samples)").arg(most).arg(o.samples),
                p.value(seed));
        o.seed = int(n);
    }
    if ((o.strengthGiven = p.isSet(strength))) {
        bool ok = false;
        o.strength = p.value(strength).toDouble(&ok);
        if (!ok || !(o.strength >= 0 && o.strength <= 1))
            return bad("strength", "a number from 0 to 1", p.value(strength));
    }
    for (const QString& clip : p.positionalArguments())
        o.clips.push_back(clip.toLocal8Bit().toStdString());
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
void styleRequestOf(const Options& o, ms::session::StylizeRequest& r)
{
    r.source = !o.references.empty() ? ms::session::StylizeRequest::Source::Reference
        : o.prior                    ? ms::session::StylizeRequest::Source::Prior
                                     : ms::session::StylizeRequest::Source::Label;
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
    ms::session::StyleMapRequest request;
    for (const std::string& m : o.maps)
        request.inputs << QString::fromLocal8Bit(m.c_str());
    if (!o.content.empty()) {
        ms::session::StylizeRequest r;
        r.contentPath = QString::fromLocal8Bit(o.content.c_str());
        styleRequestOf(o, r);
        auto results = ms::session::StylizeRunner::runNow(r);
        if (!results) {
            fail(ms::session::printable(ms::toDisplayString(results.error())).toStdString());
            return 1;
        }
        for (const ms::session::StylizeResult& res : *results)
            request.extras.push_back({ res.clip.path, res.clip.clip });
    }
    auto progress = [](ms::model::StyleMapStage stage, int done, int total) {
        if (stage == ms::model::StyleMapStage::Codes && done % 500 == 0 && done < total)
            std::fprintf(stderr, "motionstyle-studio: style codes of %d of %d clips\n", done, total);
        return true;
    };
    auto map = ms::session::StyleMapRunner::runNow(request, progress);
    if (!map) {
        fail(ms::session::printable(ms::toDisplayString(map.error())).toStdString());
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
    const int grid = o.grid > 0 ? o.grid : 1;
    ms::session::Document doc;
    doc.options().setGridSize(grid);
    for (std::size_t i = 0; i < o.clips.size(); ++i) {
        auto clip = ms::session::loadClip(QString::fromLocal8Bit(o.clips[i].c_str()));
        if (!clip) {
            fail(ms::session::printable(ms::toDisplayString(clip.error())).toStdString());
            return 1;
        }
        doc.library().show(doc.library().add(std::move(clip).value()), int(i) % grid);
    }
    if (!o.content.empty()) {
        // The content in viewport 1, its samples after it, as the style panel shows them.
        ms::session::StylizeRequest r;
        r.contentPath = QString::fromLocal8Bit(o.content.c_str());
        auto content = ms::session::loadClip(r.contentPath);
        if (!content) {
            fail(ms::session::printable(ms::toDisplayString(content.error())).toStdString());
            return 1;
        }
        r.content = content->clip;
        styleRequestOf(o, r);
        auto results = ms::session::StylizeRunner::runNow(r);
        if (!results) {
            fail(ms::session::printable(ms::toDisplayString(results.error())).toStdString());
            return 1;
        }
        if (o.mix.enabled) {
            // After the samples, as the body-mix dock shows it.
            ms::session::ResultMixer mixer;
            auto mixed = mixer.mix(r.contentPath, r.content, *results, o.mix);
            if (!mixed) {
                fail(ms::session::printable(ms::toDisplayString(mixed.error())).toStdString());
                return 1;
            }
            results->push_back(std::move(mixed).value());
        }
        // As the style dock shows them: the content in viewport 1, the results after it.
        const int contentRow = doc.library().add(std::move(content).value());
        std::vector<int> rows;
        for (const ms::session::StylizeResult& res : *results)
            rows.push_back(doc.library().add(res.clip));
        doc.showComparison(contentRow, rows);
    }
    ms::session::Clock& clock = doc.clock();
    const bool anyClip = !o.clips.empty() || !o.content.empty();
    if (anyClip && o.frame >= clock.frameCount())
        std::fprintf(stderr, "motionstyle-studio: warning: frame %d is past the end (%d frames); showing the last\n",
            o.frame, clock.frameCount());
    clock.seekFrame(o.frame);

    ms::render::SceneView view;
    view.setAttribute(Qt::WA_DontShowOnScreen);
    const qreal dpr = view.devicePixelRatioF();
    view.resize(qRound(o.width / dpr), qRound(o.height / dpr));
    view.setActiveCellFrameVisible(false);
    const ms::widgets::ViewSync sync(doc, view); // what the window shows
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
    ms::widgets::StyleController::Start style;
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
    QObject::connect(window.findChild<ms::session::ClipLoader*>(), &ms::session::ClipLoader::failed,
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
