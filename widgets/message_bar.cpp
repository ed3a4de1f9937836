#include "widgets/message_bar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QStyle>
#include <QToolButton>

namespace ms::widgets {

MessageBar::MessageBar(QWidget* parent)
    : QFrame(parent)
{
    setObjectName(QStringLiteral("messageBar"));
    setFrameShape(QFrame::StyledPanel);
    m_label = new QLabel(this);
    m_label->setObjectName(QStringLiteral("messageText"));
    m_label->setWordWrap(true);
    m_label->setTextInteractionFlags(Qt::TextSelectableByMouse); // paths and line numbers can be copied
    m_close = new QToolButton(this);
    m_close->setAutoRaise(true);
    m_close->setIcon(style()->standardIcon(QStyle::SP_TitleBarCloseButton));
    m_close->setToolTip(tr("Close"));
    connect(m_close, &QToolButton::clicked, this, &QWidget::hide);
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(8, 4, 4, 4);
    layout->addWidget(m_label, 1);
    layout->addWidget(m_close, 0, Qt::AlignTop);
    hide();
}

MessageBar::~MessageBar() = default;

void MessageBar::showMessage(const QString& text, Kind kind)
{
    m_kind = kind;
    m_label->setText(text);
    setStyleSheet(kind == Kind::Error
            ? QStringLiteral("QFrame#messageBar { background: #fbe3e4; border: 1px solid #e0a0a4; }")
            : QStringLiteral("QFrame#messageBar { background: #e3eefb; border: 1px solid #a0bce0; }"));
    show();
}

QString MessageBar::text() const
{
    return m_label->text();
}

} // namespace ms::widgets
