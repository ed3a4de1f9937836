#pragma once
// Help > Keyboard Shortcuts: every key of the studio in one table (non-modal).

class QWidget;

namespace ms::widgets {

void showShortcutsDialog(QWidget* parent);

} // namespace ms::widgets
