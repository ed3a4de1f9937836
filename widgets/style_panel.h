#pragma once
// The style dock: a content slot and a reference slot that take dropped clip files (from a file
// manager) or library rows (the library's drag MIME type), the reference slot several clips or a
// folder; the style source (reference clips, a label of the supervised model, the prior of the
// unsupervised one), samples 1-9, seed, strength 0-1 and clean-up, and the interpolation towards a
// second source of the same kind (a second reference slot, a second label, or a second prior seed)
// by a "towards" weight 0-1. Every change emits changed(); the main window restyles. While the
// strength or towards slider is dragged, its moves emit liveChanged() instead (the main window
// updates the shown results live) and its release emits changed(). A busy bar shows while a job runs.

#include "widgets/session/workspace_state.h"

#include <QFrame>
#include <QStringList>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QFormLayout;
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
    // A drop of files that are no motion clips (a picture): nothing changes; `message` says why.
    void refused(const QString& message);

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
    ClipSlot* towardsReferenceSlot() const { return m_towardsReference; }

    // Reference files or folders, as the slot shows them.
    void setReferences(const QStringList& files);
    QStringList references() const { return m_references; }
    void setContentName(const QString& name);

    // The dock's whole state as the workspace holds it (an empty label: the labels are not loaded yet).
    session::StyleSettings settings() const;
    // Shows `settings` without emitting changed() (what undo or a project hands the dock). Seeds are
    // within io/limits.h's range already (the project reader and the command line check them).
    void setSettings(const session::StyleSettings& settings);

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

    // Interpolation (StyleSettings' interpolate, towards*): only the second source of the current
    // kind is used.
    bool interpolate() const;
    void setInterpolate(bool on);
    void setTowardsReferences(const QStringList& files); // also checks "Interpolate"
    QStringList towardsReferences() const { return m_towardsReferences; }
    QString towardsLabel() const;
    bool setTowardsLabel(const QString& label);
    int towardsSeed() const;
    void setTowardsSeed(int seed);
    double towardsWeight() const; // 0..1
    void setTowardsWeight(double w);

    void setBusy(bool busy);
    bool isBusy() const;
    void setStatus(const QString& text);
    QString status() const;

signals:
    void changed();
    // A slider (strength or towards) moved while the user drags it.
    void liveChanged();
    void contentDropped(const QStringList& files, int row);

private:
    void updateEnabled();
    void connectSlider(QSlider* slider, QLabel* value);

    ClipSlot* m_content = nullptr;
    ClipSlot* m_reference = nullptr;
    QComboBox* m_source = nullptr;
    QComboBox* m_label = nullptr;
    QSpinBox* m_samples = nullptr;
    QSpinBox* m_seed = nullptr;
    QSlider* m_strength = nullptr;
    QLabel* m_strengthValue = nullptr;
    QCheckBox* m_cleanup = nullptr;
    QCheckBox* m_interpolate = nullptr;
    ClipSlot* m_towardsReference = nullptr;
    QComboBox* m_towardsLabel = nullptr;
    QSpinBox* m_towardsSeed = nullptr;
    QWidget* m_towardsRow = nullptr;
    QSlider* m_towards = nullptr;
    QLabel* m_towardsValue = nullptr;
    QStringList m_towardsReferences;
    QFormLayout* m_form = nullptr;
    QProgressBar* m_busy = nullptr;
    QLabel* m_status = nullptr;
    QStringList m_references;
};

} // namespace ms::widgets
