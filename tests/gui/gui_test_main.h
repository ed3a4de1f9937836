#pragma once
// Process set-up shared by the GL test mains: they need an X display, and must not touch the user's
// settings or runtime folder.

#include "render/scene_view.h"
#include "test_utils.h"

#include <QByteArray>
#include <QSurfaceFormat>

#include <cstdio>
#include <filesystem>

namespace ms::test {

// Exit status ctest reports as skipped (SKIP_RETURN_CODE) when there is no display.
constexpr int kNoDisplay = 77;

// Checks DISPLAY, points XDG_CONFIG_HOME (emptied), the autosave folder and (if unset) XDG_RUNTIME_DIR into the
// build tree, and sets the surface format VTK needs; call before constructing QApplication. False
// without a display.
inline bool prepareGuiTest(const char* suite)
{
    if (qEnvironmentVariableIsEmpty("DISPLAY")) {
        std::fprintf(stderr, "%s: needs an X display; run under .ci/with-xvfb or xvfb-run\n", suite);
        return false;
    }
    const QByteArray home = QByteArray::fromStdString((outputDir(suite) / "home").string());
    // Settings start empty in every run: a window's first start is what the tests see.
    std::filesystem::remove_all((home + "/config").toStdString());
    qputenv("XDG_CONFIG_HOME", home + "/config");
    // The studio's autosaves: a fresh folder per run, so that no earlier run's leftover is offered.
    std::filesystem::remove_all((home + "/autosave").toStdString());
    qputenv("MS_AUTOSAVE_DIR", home + "/autosave");
    if (!qEnvironmentVariableIsSet("XDG_RUNTIME_DIR")) {
        const QByteArray runtime = home + "/runtime";
        std::filesystem::create_directories(runtime.toStdString());
        std::filesystem::permissions(runtime.toStdString(), std::filesystem::perms::owner_all);
        qputenv("XDG_RUNTIME_DIR", runtime);
    }
    QSurfaceFormat::setDefaultFormat(ms::render::SceneView::surfaceFormat());
    return true;
}

} // namespace ms::test
