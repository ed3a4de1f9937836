#include "widgets/mix_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QSignalBlocker>

#include <algorithm>

namespace ms::widgets {

namespace {

// A choice as combo box data: i for sample i (0-based), -1 for the content, -2 - j for favourite j.
int encode(const session::ResultRef& ref)
{
    switch (ref.kind) {
    case session::ResultRef::Kind::Sample: return ref.index;
    case session::ResultRef::Kind::Favourite: return -2 - ref.index;
    case session::ResultRef::Kind::Content: break;
    }
    return -1;
}

} // namespace

MixPanel::MixPanel(QWidget* parent)
    : QWidget(parent)
{
    auto* form = new QFormLayout(this);
    m_enabled = new QCheckBox(tr("Body mix"), this);
    m_enabled->setObjectName(QStringLiteral("mixEnabled"));
    m_enabled->setToolTip(tr("Upper body from one result, lower body and root from another, blended along the spine"));
    m_upper = new QComboBox(this);
    m_upper->setObjectName(QStringLiteral("mixUpper"));
    m_lower = new QComboBox(this);
    m_lower->setObjectName(QStringLiteral("mixLower"));
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("mixStatus"));
    m_status->setWordWrap(true);
    form->addRow(m_enabled);
    form->addRow(tr("Upper body:"), m_upper);
    form->addRow(tr("Lower body:"), m_lower);
    form->addRow(m_status);
    const session::BodyMix start;
    fill(m_upper, start.upper);
    fill(m_lower, start.lower);
    m_upper->setEnabled(false);
    m_lower->setEnabled(false);
    connect(m_enabled, &QCheckBox::toggled, this, [this](bool on) {
        m_upper->setEnabled(on);
        m_lower->setEnabled(on);
        emit changed();
    });
    connect(m_upper, &QComboBox::currentIndexChanged, this, &MixPanel::changed);
    connect(m_lower, &QComboBox::currentIndexChanged, this, &MixPanel::changed);
}

session::ResultRef MixPanel::refOf(const QComboBox* box)
{
    const int v = box->currentData().toInt();
    if (v >= 0)
        return { session::ResultRef::Kind::Sample, v };
    if (v <= -2)
        return { session::ResultRef::Kind::Favourite, -2 - v };
    return { session::ResultRef::Kind::Content, 0 };
}

session::BodyMix MixPanel::bodyMix() const
{
    return { m_enabled->isChecked(), refOf(m_upper), refOf(m_lower) };
}

void MixPanel::fill(QComboBox* box, const session::ResultRef& keep)
{
    const QSignalBlocker block(box);
    box->clear();
    box->addItem(tr("Content"), -1);
    const int want = encode(keep);
    for (int i = 0; i < std::max(m_samples, want + 1); ++i)
        box->addItem(tr("Sample %1").arg(i + 1), i);
    const int wantFavourite = keep.kind == session::ResultRef::Kind::Favourite ? keep.index : -1;
    for (int j = 0; j < std::max(m_favourites, wantFavourite + 1); ++j)
        box->addItem(tr("Favourite %1").arg(j + 1), -2 - j);
    box->setCurrentIndex(std::max(0, box->findData(want)));
}

void MixPanel::setBodyMix(const session::BodyMix& mix)
{
    const QSignalBlocker block(m_enabled);
    m_enabled->setChecked(mix.enabled);
    m_upper->setEnabled(mix.enabled);
    m_lower->setEnabled(mix.enabled);
    fill(m_upper, mix.upper);
    fill(m_lower, mix.lower);
}

void MixPanel::setSampleCount(int n)
{
    m_samples = std::max(0, n);
    fill(m_upper, refOf(m_upper));
    fill(m_lower, refOf(m_lower));
}

void MixPanel::setFavouriteCount(int n)
{
    m_favourites = std::max(0, n);
    fill(m_upper, refOf(m_upper));
    fill(m_lower, refOf(m_lower));
}

void MixPanel::setStatus(const QString& text)
{
    m_status->setText(text);
    m_status->setVisible(!text.isEmpty());
}

QString MixPanel::status() const
{
    return m_status->text();
}

} // namespace ms::widgets
