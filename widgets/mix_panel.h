#pragma once
// The body-mix dock: "Body mix" on or off, the upper body from the content, a sample or a
// favourite, the lower body likewise. A view of workspace_state.h's BodyMix: setBodyMix() shows one (undo, a project
// file), every user change emits changed(); the main window remakes the mixed result.

#include "widgets/session/workspace_state.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;

namespace ms::widgets {

class MixPanel : public QWidget
{
    Q_OBJECT

public:
    explicit MixPanel(QWidget* parent = nullptr);

    session::BodyMix bodyMix() const;
    // Shows `mix` without emitting changed(); a sample past the current count is kept and offered.
    void setBodyMix(const session::BodyMix& mix);
    // The samples the choices offer (1 to n beside the content); a choice past them stays chosen.
    void setSampleCount(int n);
    int sampleCount() const { return m_samples; }
    // The favourites the choices offer after the samples (none until the studio keeps favourites).
    void setFavouriteCount(int n);
    int favouriteCount() const { return m_favourites; }
    // Why there is no mix (empty when there is one or the mix is off).
    void setStatus(const QString& text);
    QString status() const;

    QCheckBox* enabledBox() const { return m_enabled; }
    QComboBox* upperBox() const { return m_upper; }
    QComboBox* lowerBox() const { return m_lower; }

signals:
    void changed();

private:
    void fill(QComboBox* box, const session::ResultRef& keep);
    static session::ResultRef refOf(const QComboBox* box);

    QCheckBox* m_enabled = nullptr;
    QComboBox* m_upper = nullptr;
    QComboBox* m_lower = nullptr;
    QLabel* m_status = nullptr;
    int m_samples = 0;
    int m_favourites = 0;
};

} // namespace ms::widgets
