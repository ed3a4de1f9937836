#include "widgets/about_dialog.h"

#include "model/stylizer.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QLabel>
#include <QRegularExpression>
#include <QVBoxLayout>

namespace ms::widgets {

QString modelLicenceText()
{
    QFile file(QStringLiteral(":/licence-models.txt"));
    if (!file.open(QIODevice::ReadOnly))
        return {};
    return QString::fromUtf8(file.readAll());
}

namespace {

// The plain-text licence as paragraphs that wrap with the dialog, its link clickable.
QString licenceHtml(const QString& text)
{
    QString html;
    for (const QString& paragraph : text.trimmed().split(QRegularExpression(QStringLiteral("\n\\s*\n")))) {
        QString p = paragraph.simplified().toHtmlEscaped();
        p.replace(QRegularExpression(QStringLiteral("(https?://\\S+)")), QStringLiteral("<a href=\"\\1\">\\1</a>"));
        html += QStringLiteral("<p>%1</p>").arg(p);
    }
    return html;
}

QLabel* addLabel(QVBoxLayout* layout, const QString& objectName, const QString& html)
{
    auto* label = new QLabel(html);
    label->setObjectName(objectName);
    label->setTextFormat(Qt::RichText);
    label->setWordWrap(true);
    label->setTextInteractionFlags(Qt::TextBrowserInteraction);
    label->setOpenExternalLinks(true);
    layout->addWidget(label);
    return label;
}

} // namespace

void showAboutDialog(QWidget* parent)
{
    auto* dialog = new QDialog(parent);
    dialog->setObjectName(QStringLiteral("aboutDialog"));
    dialog->setWindowTitle(QDialog::tr("About MotionStyle"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    auto* layout = new QVBoxLayout(dialog);
    addLabel(layout, QStringLiteral("aboutTitle"),
        QStringLiteral("<h2>MotionStyle %1</h2><p>%2</p>")
            .arg(QStringLiteral(MS_VERSION),
                QDialog::tr("Restyles human motion with a generative latent stylizer: the style of a "
                            "reference clip, a style label or the style prior, on any humanoid skeleton.")));
    addLabel(layout, QStringLiteral("aboutVersions"),
        QDialog::tr("Qt %1, VTK %2, LibTorch %3")
            .arg(QString::fromLatin1(qVersion()), QStringLiteral(MS_VTK_VERSION), QStringLiteral(MS_TORCH_VERSION)));
    addLabel(layout, QStringLiteral("aboutModels"),
        QDialog::tr("Models loaded from: %1")
            .arg(QString::fromStdString(model::modelDirectory().string()).toHtmlEscaped()));
    addLabel(layout, QStringLiteral("aboutProgramLicence"),
        QStringLiteral("<p>%1</p>")
            .arg(QDialog::tr("The MotionStyle programs are published under the BSD 3-Clause licence, the "
                             "licence of VTK, LibTorch and Assimp (the package's copyright file and LICENSE in "
                             "the sources hold its text). The model weights are not:")));
    addLabel(layout, QStringLiteral("aboutLicence"), licenceHtml(modelLicenceText()));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    layout->addWidget(buttons);
    dialog->resize(640, dialog->sizeHint().height());
    dialog->open();
}

} // namespace ms::widgets
