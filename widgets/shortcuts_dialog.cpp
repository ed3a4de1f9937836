#include "widgets/shortcuts_dialog.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QLabel>
#include <QVBoxLayout>

#include <utility>

namespace ms::widgets {

void showShortcutsDialog(QWidget* parent)
{
    auto* dialog = new QDialog(parent);
    dialog->setObjectName(QStringLiteral("shortcutsDialog"));
    dialog->setWindowTitle(QDialog::tr("Keyboard Shortcuts"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    auto* layout = new QVBoxLayout(dialog);
    auto* text = new QLabel(dialog);
    text->setTextFormat(Qt::RichText);
    const std::pair<const char*, const char*> rows[] = {
        { "Space", "play / pause" },
        { "Left / Right", "one frame back / forward" },
        { "Down / Up", "ten frames back / forward" },
        { "End", "last frame" },
        { "F, Home", "frame all" },
        { "Ctrl+1 ... Ctrl+9", "1 to 9 viewports" },
        { "Delete (library)", "remove the clip from the library" },
        { "Ctrl+O", "open clips" },
        { "Ctrl+Z / Ctrl+Shift+Z", "undo / redo a style change" },
        { "Ctrl+S, Ctrl+Shift+S, Ctrl+Shift+O", "save the project, save it as, open one" },
        { "Middle drag / Alt+left drag / left drag", "orbit" },
        { "Shift+middle / Alt+middle / Shift+left drag", "pan" },
        { "Wheel / Ctrl+middle / Alt+right / right drag", "zoom" },
        { "F1", "this list" },
    };
    QString html = QStringLiteral("<table cellspacing=4>");
    for (const auto& [key, what] : rows)
        html += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(QDialog::tr(key), QDialog::tr(what));
    text->setText(html + QStringLiteral("</table>"));
    layout->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    layout->addWidget(buttons);
    dialog->open();
}

} // namespace ms::widgets
