#include "render/vtk/vtkMsOutputWindow.h"

#include <QLoggingCategory>
#include <QString>

#include <vtkNew.h>
#include <vtkObjectFactory.h>

Q_LOGGING_CATEGORY(lcVtk, "ms.vtk")

vtkStandardNewMacro(vtkMsOutputWindow);

void vtkMsOutputWindow::DisplayText(const char* text)
{
    const QString message = QString::fromUtf8(text ? text : "").trimmed();
    switch (this->GetCurrentMessageType()) {
    case MESSAGE_TYPE_ERROR: qCCritical(lcVtk).noquote() << message; break;
    case MESSAGE_TYPE_WARNING:
    case MESSAGE_TYPE_GENERIC_WARNING: qCWarning(lcVtk).noquote() << message; break;
    default: qCDebug(lcVtk).noquote() << message; break;
    }
}

void vtkMsOutputWindow::Install()
{
    if (vtkMsOutputWindow::SafeDownCast(vtkOutputWindow::GetInstance()))
        return;
    vtkNew<vtkMsOutputWindow> window;
    vtkOutputWindow::SetInstance(window);
}
