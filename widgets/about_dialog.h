#pragma once
// Help > About MotionStyle: the version, the libraries, the models' folder and the models' licence
// (resources/licence-models.txt, compiled in as the resource :/licence-models.txt). Non-modal.

class QString;
class QWidget;

namespace ms::widgets {

void showAboutDialog(QWidget* parent);

// The text of resources/licence-models.txt as compiled into the program.
QString modelLicenceText();

} // namespace ms::widgets
