#pragma once
// The style dock: a content slot and a reference slot that take dropped clip files (from a file
// manager) or library rows (the library's drag MIME type), the reference slot several clips or a
// folder; the style source (reference clips, a label of the supervised model, the prior of the
// unsupervised one), samples 1-9, seed, strength 0-1 and clean-up. Every change emits changed(); the
// main window restyles. A busy bar shows while a job runs.

#include <QFrame>
#include <QStringList>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QMimeData;
class QProgressBar;
class QSlider;
class QSpinBox;

namespace ms::widgets {

// A drop target that shows what it holds.
class ClipSlot : public QFrame
{
    Q_OBJECT

public:
    ClipSlot(const QString& placeholder, bool multiple, QWidget* parent = nullptr);
    void setText(const QString& text);
    QString text() const;

signals:
    // Local files (or folders) dropped, or a library row (row >= 0, files empty).
    void dropped(const QStringList& files, int row);

protected:
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    bool accepts(const QMimeData* mime) const;
    QLabel* m_label = nullptr;
    QString m_placeholder;
    bool m_multiple = false;
};

class StylePanel : public QWidget
{
    Q_OBJECT

public:
    enum class Source { Reference = 0, Label = 1, Prior = 2 };

    explicit StylePanel(QWidget* parent = nullptr);

    ClipSlot* contentSlot() const { return m_content; }
    ClipSlot* referenceSlot() const { return m_reference; }

    // Reference files or folders, as the slot shows them.
    void setReferences(const QStringList& files);
    QStringList references() const { return m_references; }
    void setContentName(const QString& name);

    Source source() const;
    void setSource(Source source);
    void setLabels(const QStringList& labels);
    QString label() const;
    bool setLabel(const QString& label);
    int samples() const;
    void setSamples(int n);
    int seed() const;
    void setSeed(int seed);
    double strength() const; // 0..1
    void setStrength(double w);
    bool cleanup() const;
    void setCleanup(bool on);

    void setBusy(bool busy);
    bool isBusy() const;
    void setStatus(const QString& text);
    QString status() const;

signals:
    void changed();
    void contentDropped(const QStringList& files, int row);

private:
    void updateEnabled();

    ClipSlot* m_content = nullptr;
    ClipSlot* m_reference = nullptr;
    QComboBox* m_source = nullptr;
    QComboBox* m_label = nullptr;
    QSpinBox* m_samples = nullptr;
    QSpinBox* m_seed = nullptr;
    QSlider* m_strength = nullptr;
    QLabel* m_strengthValue = nullptr;
    QCheckBox* m_cleanup = nullptr;
    QProgressBar* m_busy = nullptr;
    QLabel* m_status = nullptr;
    QStringList m_references;
};

} // namespace ms::widgets
