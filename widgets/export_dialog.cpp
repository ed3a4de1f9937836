#include "widgets/export_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

namespace ms::widgets {

ExportDialog::ExportDialog(
    const std::vector<Item>& items, const QString& extension, const QString& folder, QWidget* parent)
    : QDialog(parent)
    , m_items(items)
{
    setWindowTitle(tr("Export Results"));
    setObjectName(QStringLiteral("exportDialog"));
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(new QLabel(tr("Results to export, on the content's own skeleton:"), this));
    m_list = new QListWidget(this);
    m_list->setObjectName(QStringLiteral("exportList"));
    for (const Item& item : m_items) {
        auto* row = new QListWidgetItem(m_list);
        row->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
        row->setCheckState(item.checked ? Qt::Checked : Qt::Unchecked);
    }
    layout->addWidget(m_list, 1);

    auto* form = new QFormLayout;
    m_format = new QComboBox(this);
    m_format->setObjectName(QStringLiteral("exportFormat"));
    m_format->addItem(tr("BVH (.bvh)"), QStringLiteral(".bvh"));
    m_format->addItem(tr("FBX, binary (.fbx)"), QStringLiteral(".fbx"));
    m_format->addItem(tr("glTF (.gltf)"), QStringLiteral(".gltf"));
    m_format->addItem(tr("glTF binary (.glb)"), QStringLiteral(".glb"));
    if (!setExtension(extension))
        m_format->setCurrentIndex(0);
    form->addRow(tr("Format:"), m_format);
    auto* folderRow = new QHBoxLayout;
    m_folder = new QLineEdit(folder, this);
    m_folder->setObjectName(QStringLiteral("exportFolder"));
    auto* browse = new QPushButton(tr("Browse..."), this);
    folderRow->addWidget(m_folder, 1);
    folderRow->addWidget(browse);
    form->addRow(tr("Folder:"), folderRow);
    layout->addLayout(form);

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    m_ok = buttons->button(QDialogButtonBox::Ok);
    m_ok->setText(tr("Export"));
    layout->addWidget(buttons);

    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_format, &QComboBox::currentIndexChanged, this, &ExportDialog::updateRows);
    connect(m_list, &QListWidget::itemChanged, this, &ExportDialog::updateRows);
    connect(m_folder, &QLineEdit::textChanged, this, &ExportDialog::updateRows);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Export Results To"), m_folder->text());
        if (!dir.isEmpty())
            m_folder->setText(dir);
    });
    updateRows();
    resize(640, 400);
}

void ExportDialog::updateRows()
{
    const QSignalBlocker block(m_list);
    for (int i = 0; i < m_list->count(); ++i)
        m_list->item(i)->setText(QStringLiteral("%1\n    \u2192 %2").arg(m_items[std::size_t(i)].name, fileName(i)));
    m_ok->setEnabled(!checkedItems().empty() && !m_folder->text().trimmed().isEmpty());
}

std::vector<int> ExportDialog::checkedItems() const
{
    std::vector<int> out;
    for (int i = 0; i < m_list->count(); ++i)
        if (m_list->item(i)->checkState() == Qt::Checked)
            out.push_back(i);
    return out;
}

void ExportDialog::setChecked(int item, bool on)
{
    if (item >= 0 && item < m_list->count())
        m_list->item(item)->setCheckState(on ? Qt::Checked : Qt::Unchecked);
}

QString ExportDialog::extension() const
{
    return m_format->currentData().toString();
}

bool ExportDialog::setExtension(const QString& extension)
{
    const int i = m_format->findData(extension.toLower());
    if (i < 0)
        return false;
    m_format->setCurrentIndex(i);
    return true;
}

QString ExportDialog::folder() const
{
    return m_folder->text().trimmed();
}

void ExportDialog::setFolder(const QString& folder)
{
    m_folder->setText(folder);
}

QString ExportDialog::fileName(int item) const
{
    return m_items[std::size_t(item)].stem + extension();
}

} // namespace ms::widgets
