#pragma once
// Export Results: the results (and the mix) with check boxes, the format (BVH, FBX, glTF, GLB, all on
// the content's own skeleton) and the folder; each row shows the file it will write, named by
// content, style and seed. The style controller writes the files (StyleController::exportResults).

#include <QDialog>
#include <QString>

#include <vector>

class QComboBox;
class QLineEdit;
class QListWidget;
class QPushButton;

namespace ms::widgets {

class ExportDialog : public QDialog
{
    Q_OBJECT

public:
    struct Item {
        QString name; // "01_01 · label elderly · seed 2"
        QString stem; // the file name without extension
        bool checked = true;
    };
    // `extension`: the format chosen first (".bvh", ".fbx", ".gltf", ".glb"; another one: BVH).
    ExportDialog(
        const std::vector<Item>& items, const QString& extension, const QString& folder, QWidget* parent = nullptr);

    // Indices of the checked items, in order.
    std::vector<int> checkedItems() const;
    void setChecked(int item, bool on);
    QString extension() const;
    bool setExtension(const QString& extension);
    QString folder() const;
    void setFolder(const QString& folder);
    // The file name row `item` shows.
    QString fileName(int item) const;

    QListWidget* list() const { return m_list; }

private:
    void updateRows();

    std::vector<Item> m_items;
    QListWidget* m_list = nullptr;
    QComboBox* m_format = nullptr;
    QLineEdit* m_folder = nullptr;
    QPushButton* m_ok = nullptr;
};

} // namespace ms::widgets
