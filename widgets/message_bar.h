#pragma once
// A non-modal message strip above the viewport (error or information) with a close button: the
// studio's way to report failures without blocking the user.

#include <QFrame>

class QLabel;
class QToolButton;

namespace ms::widgets {

class MessageBar : public QFrame
{
    Q_OBJECT

public:
    enum class Kind { Information, Error };

    explicit MessageBar(QWidget* parent = nullptr);
    ~MessageBar() override;

    void showMessage(const QString& text, Kind kind);
    QString text() const;
    Kind kind() const { return m_kind; }

private:
    QLabel* m_label = nullptr;
    QToolButton* m_close = nullptr;
    Kind m_kind = Kind::Information;
};

} // namespace ms::widgets
