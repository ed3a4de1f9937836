#pragma once
// The child process of the crash-restore tests (tst_workspace, tst_studio_workspace): started with
// "--crash-with-autosave PROJECT", it writes the project's state as an autosave and exits without
// running a destructor, as a crash does.

#include "widgets/session/workspace.h"

#include <QString>

#include <cstdlib>

namespace ms::test {

inline int crashWithAutosave(const QString& project)
{
    auto read = ms::session::readProject(project);
    if (!read)
        return 2;
    auto* workspace = new ms::session::Workspace; // never deleted: a crash
    workspace->setAutosaveEnabled(true, 60000);
    workspace->edit(read->state);
    if (!workspace->writeAutosave())
        return 3;
    std::_Exit(0);
}

} // namespace ms::test
