#pragma once
// Routes VTK's error and warning text to Qt's message handler (category "ms.vtk") instead of raw
// stderr, so the application log and tests see them. Internal to render/.

#include <vtkOutputWindow.h>

class vtkMsOutputWindow : public vtkOutputWindow
{
public:
    static vtkMsOutputWindow* New();
    vtkTypeMacro(vtkMsOutputWindow, vtkOutputWindow);

    void DisplayText(const char* text) override;

    /** Makes this the process-wide VTK output window (idempotent). */
    static void Install();

protected:
    vtkMsOutputWindow() = default;
    ~vtkMsOutputWindow() override = default;

private:
    vtkMsOutputWindow(const vtkMsOutputWindow&) = delete;
    void operator=(const vtkMsOutputWindow&) = delete;
};
