#include "widgets/results_panel.h"

#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollArea>
#include <QScrollBar>
#include <QToolButton>
#include <QVBoxLayout>

namespace ms::widgets {

namespace {

QString suffixOf(session::ResultRef ref)
{
    return (ref.kind == session::ResultRef::Kind::Favourite ? QStringLiteral("_f") : QStringLiteral("_s"))
        + QString::number(ref.index);
}

} // namespace

ResultsPanel::ResultsPanel(QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("resultsPanel"));
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    auto* inner = new QWidget(scroll);
    m_rows = new QVBoxLayout(inner);
    m_rows->setContentsMargins(4, 4, 4, 4);
    m_rows->setSpacing(2);
    m_empty = new QLabel(tr("No results yet: drop a content clip on the style panel."), inner);
    m_empty->setWordWrap(true);
    m_rows->addWidget(m_empty);
    m_rows->addStretch(1);
    scroll->setWidget(inner);
    outer->addWidget(scroll);
}

QWidget* ResultsPanel::makeRow(const Row& row, session::ResultRef ref)
{
    const bool isFavourite = ref.kind == session::ResultRef::Kind::Favourite;
    const QString suffix = suffixOf(ref);
    auto* w = new QWidget(m_rows->parentWidget());
    w->setObjectName(QStringLiteral("resultRow") + suffix);
    // One line a result: star, name, actions (a wrapped name under a scroll area let the rows
    // overlap; the panel widens to the longest row instead).
    auto* grid = new QGridLayout(w);
    grid->setContentsMargins(0, 2, 0, 2);
    grid->setHorizontalSpacing(4);
    grid->setVerticalSpacing(0);
    auto* star = new QToolButton(w);
    star->setObjectName(QStringLiteral("favouriteButton") + suffix);
    star->setCheckable(true);
    star->setChecked(isFavourite || row.favourite);
    star->setText(star->isChecked() ? QStringLiteral("\u2605") : QStringLiteral("\u2606"));
    star->setToolTip(
        star->isChecked() ? tr("Drop this favourite") : tr("Keep as a favourite (stays when the style changes)"));
    star->setAutoRaise(true);
    auto* name = new QLabel(row.name, w);
    name->setObjectName(QStringLiteral("resultName") + suffix);
    name->setToolTip(row.name);
    name->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed); // all of it: the seed is at the end
    grid->addWidget(star, 0, 0);
    grid->addWidget(name, 0, 1);
    auto* actions = new QHBoxLayout;
    actions->setContentsMargins(0, 0, 0, 0);
    if (!isFavourite) {
        auto* reroll = new QToolButton(w);
        reroll->setObjectName(QStringLiteral("rerollButton") + suffix);
        reroll->setText(tr("Re-roll"));
        reroll->setToolTip(tr("Run this sample again with a new seed (the others stay)"));
        reroll->setAutoRaise(true);
        actions->addWidget(reroll);
        connect(reroll, &QToolButton::clicked, this, [this, ref] { emit rerollRequested(ref.index); });
    }
    auto* use = new QToolButton(w);
    use->setObjectName(QStringLiteral("useAsContentButton") + suffix);
    use->setText(tr("Use as content"));
    use->setToolTip(tr("Make this result the content clip and restyle it"));
    use->setAutoRaise(true);
    actions->addWidget(use);
    grid->addLayout(actions, 0, 2);
    grid->setColumnStretch(1, 1);
    // The handlers rebuild the rows, this one among them: setResults() deletes them later.
    connect(star, &QToolButton::clicked, this, [this, ref] { emit favouriteToggled(ref); });
    connect(use, &QToolButton::clicked, this, [this, ref] { emit useAsContentRequested(ref); });
    return w;
}

void ResultsPanel::setResults(const std::vector<Row>& samples, const std::vector<Row>& favourites)
{
    // Everything between the placeholder and the stretch goes; deleteLater: a row's button may be
    // the sender of what led here.
    while (m_rows->count() > 2) {
        QLayoutItem* item = m_rows->takeAt(1);
        if (QWidget* w = item->widget()) {
            w->hide();
            for (QWidget* c : w->findChildren<QWidget*>())
                c->setObjectName(QString()); // only the new rows answer to their names
            w->deleteLater();
        }
        delete item;
    }
    m_samples = int(samples.size());
    m_favourites = int(favourites.size());
    m_empty->setVisible(samples.empty() && favourites.empty());
    int at = 1;
    for (std::size_t i = 0; i < samples.size(); ++i)
        m_rows->insertWidget(at++, makeRow(samples[i], { session::ResultRef::Kind::Sample, int(i) }));
    if (!favourites.empty()) {
        auto* title = new QLabel(tr("<b>Favourites</b>"), m_rows->parentWidget());
        m_rows->insertWidget(at++, title);
    }
    for (std::size_t i = 0; i < favourites.size(); ++i)
        m_rows->insertWidget(at++, makeRow(favourites[i], { session::ResultRef::Kind::Favourite, int(i) }));
    // The dock as wide as a row (names and actions whole), scrolling only up and down.
    if (auto* scroll = findChild<QScrollArea*>()) {
        m_rows->parentWidget()->adjustSize();
        scroll->setMinimumWidth(
            m_rows->parentWidget()->minimumSizeHint().width() + scroll->verticalScrollBar()->sizeHint().width());
    }
}

} // namespace ms::widgets
