#include "widgets/style_panel.h"

#include "io/clip_file.h"
#include "io/limits.h"
#include "widgets/session/clip_library.h"
#include "widgets/session/workspace_state.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMimeData>
#include <QProgressBar>
#include <QSlider>
#include <QSpinBox>
#include <QUrl>
#include <QVBoxLayout>

#include <algorithm>

namespace ms::widgets {

namespace {

const QString kMime = QString::fromLatin1(session::ClipLibrary::kMimeType);

QStringList localFiles(const QMimeData* mime)
{
    QStringList out;
    if (mime && mime->hasUrls())
        for (const QUrl& url : mime->urls())
            if (url.isLocalFile())
                out << url.toLocalFile();
    return out;
}

// A file the clip readers take (by its extension, as io::readClip decides), or for a slot taking
// several clips, a folder of them.
bool isClipOrFolder(const QString& file, bool folders)
{
    const QFileInfo info(file);
    if (info.isDir())
        return folders;
    const std::string ext = "." + info.suffix().toLower().toStdString();
    const std::vector<std::string> readable = io::readableExtensions();
    return std::find(readable.begin(), readable.end(), ext) != readable.end();
}

} // namespace

ClipSlot::ClipSlot(const QString& placeholder, bool multiple, QWidget* parent)
    : QFrame(parent)
    , m_placeholder(placeholder)
    , m_multiple(multiple)
{
    setAcceptDrops(true);
    setFrameShape(QFrame::StyledPanel);
    setFrameShadow(QFrame::Sunken);
    setMinimumHeight(44);
    auto* layout = new QVBoxLayout(this);
    m_label = new QLabel(placeholder, this);
    m_label->setWordWrap(true);
    m_label->setAlignment(Qt::AlignCenter);
    layout->addWidget(m_label);
}

void ClipSlot::setText(const QString& text)
{
    m_label->setText(text.isEmpty() ? m_placeholder : text);
}

QString ClipSlot::text() const
{
    return m_label->text();
}

bool ClipSlot::accepts(const QMimeData* mime) const
{
    return mime && (mime->hasFormat(kMime) || !localFiles(mime).isEmpty());
}

void ClipSlot::dragEnterEvent(QDragEnterEvent* event)
{
    if (accepts(event->mimeData())) {
        event->setDropAction(Qt::CopyAction);
        event->accept();
    }
}

void ClipSlot::dragMoveEvent(QDragMoveEvent* event)
{
    if (accepts(event->mimeData())) {
        event->setDropAction(Qt::CopyAction);
        event->accept();
    }
}

void ClipSlot::dropEvent(QDropEvent* event)
{
    const QMimeData* mime = event->mimeData();
    if (!accepts(mime))
        return;
    event->setDropAction(Qt::CopyAction);
    event->accept();
    if (mime->hasFormat(kMime)) {
        bool ok = false;
        const int row = mime->data(kMime).toInt(&ok);
        if (ok) {
            emit dropped({}, row);
            return;
        }
    }
    QStringList files = localFiles(mime);
    if (!m_multiple && files.size() > 1)
        files = files.mid(0, 1);
    QStringList refused;
    for (const QString& f : files)
        if (!isClipOrFolder(f, m_multiple))
            refused << QFileInfo(f).fileName();
    if (!refused.isEmpty()) {
        QStringList readable;
        for (const std::string& e : io::readableExtensions())
            readable << QString::fromStdString(e);
        emit this->refused(
            tr("%1: not a motion clip%2 (the readers take %3)")
                .arg(refused.join(QStringLiteral(", ")), m_multiple ? tr(" or a folder of them") : QString(),
                    readable.join(QStringLiteral(", "))));
        return;
    }
    emit dropped(files, -1);
}

StylePanel::StylePanel(QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("stylePanel"));
    auto* form = new QFormLayout(this);
    m_form = form;
    m_content = new ClipSlot(tr("Drop a content clip here"), false, this);
    m_content->setObjectName(QStringLiteral("contentSlot"));
    m_reference = new ClipSlot(tr("Drop reference clips or a folder here"), true, this);
    m_reference->setObjectName(QStringLiteral("referenceSlot"));
    m_source = new QComboBox(this);
    m_source->setObjectName(QStringLiteral("styleSource"));
    m_source->addItems({ tr("Reference clip(s)"), tr("Style label"), tr("Prior (random style)") });
    m_source->setCurrentIndex(int(Source::Label));
    m_label = new QComboBox(this);
    m_label->setObjectName(QStringLiteral("styleLabel"));
    m_label->setPlaceholderText(tr("loading the model..."));
    m_samples = new QSpinBox(this);
    m_samples->setObjectName(QStringLiteral("styleSamples"));
    m_samples->setRange(1, session::kMaxSamples);
    m_samples->setValue(4);
    m_seed = new QSpinBox(this);
    m_seed->setObjectName(QStringLiteral("styleSeed"));
    m_seed->setRange(0, int(limits::kMaxSeed - (m_samples->value() - 1)));
    m_seed->setValue(1);
    auto* strengthRow = new QWidget(this);
    auto* strengthLayout = new QHBoxLayout(strengthRow);
    strengthLayout->setContentsMargins(0, 0, 0, 0);
    m_strength = new QSlider(Qt::Horizontal, strengthRow);
    m_strength->setObjectName(QStringLiteral("styleStrength"));
    m_strength->setRange(0, 100);
    m_strength->setValue(100);
    m_strength->setToolTip(tr("0 keeps the content's own style, 1 applies the target fully"));
    m_strengthValue = new QLabel(QStringLiteral("1.00"), strengthRow);
    strengthLayout->addWidget(m_strength, 1);
    strengthLayout->addWidget(m_strengthValue);
    m_interpolate = new QCheckBox(tr("Interpolate towards a second style"), this);
    m_interpolate->setObjectName(QStringLiteral("styleInterpolate"));
    m_towardsReference = new ClipSlot(tr("Drop the second reference clips here"), true, this);
    m_towardsReference->setObjectName(QStringLiteral("towardsReferenceSlot"));
    m_towardsLabel = new QComboBox(this);
    m_towardsLabel->setObjectName(QStringLiteral("towardsLabel"));
    m_towardsLabel->setPlaceholderText(tr("loading the model..."));
    m_towardsSeed = new QSpinBox(this);
    m_towardsSeed->setObjectName(QStringLiteral("towardsSeed"));
    m_towardsSeed->setRange(0, int(limits::kMaxSeed)); // one draw
    m_towardsSeed->setValue(2);
    m_towardsSeed->setToolTip(tr("The seed of the second draw of the prior"));
    m_towardsRow = new QWidget(this);
    auto* towardsLayout = new QHBoxLayout(m_towardsRow);
    towardsLayout->setContentsMargins(0, 0, 0, 0);
    m_towards = new QSlider(Qt::Horizontal, m_towardsRow);
    m_towards->setObjectName(QStringLiteral("styleTowards"));
    m_towards->setRange(0, 100);
    m_towards->setValue(50);
    m_towards->setToolTip(tr("0 is the first style only, 1 the second only"));
    m_towardsValue = new QLabel(QStringLiteral("0.50"), m_towardsRow);
    towardsLayout->addWidget(m_towards, 1);
    towardsLayout->addWidget(m_towardsValue);
    m_cleanup = new QCheckBox(tr("Lock feet in contact"), this);
    m_cleanup->setObjectName(QStringLiteral("styleCleanup"));
    m_cleanup->setChecked(true);
    m_busy = new QProgressBar(this);
    m_busy->setObjectName(QStringLiteral("styleBusy"));
    m_busy->setRange(0, 0);
    m_busy->setMaximumHeight(10);
    m_busy->setTextVisible(false);
    m_busy->hide();
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("styleStatus"));
    m_status->setWordWrap(true);

    form->addRow(tr("Content:"), m_content);
    form->addRow(tr("Style from:"), m_source);
    form->addRow(tr("Reference:"), m_reference);
    form->addRow(tr("Label:"), m_label);
    form->addRow(tr("Samples:"), m_samples);
    form->addRow(tr("Seed:"), m_seed);
    form->addRow(tr("Strength:"), strengthRow);
    form->addRow(QString(), m_interpolate);
    form->addRow(tr("Towards:"), m_towardsReference);
    form->addRow(tr("Towards label:"), m_towardsLabel);
    form->addRow(tr("Towards seed:"), m_towardsSeed);
    form->addRow(tr("Mix:"), m_towardsRow);
    form->addRow(QString(), m_cleanup);
    form->addRow(m_busy);
    form->addRow(m_status);

    connect(m_content, &ClipSlot::dropped, this, &StylePanel::contentDropped);
    connect(m_source, &QComboBox::currentIndexChanged, this, [this] {
        updateEnabled();
        emit changed();
    });
    connect(m_label, &QComboBox::currentIndexChanged, this, [this] {
        if (source() == Source::Label)
            emit changed();
    });
    connect(m_samples, &QSpinBox::valueChanged, this, [this](int n) {
        // Sample k uses seed + k: the first seed keeps the last one within the shared range.
        const QSignalBlocker block(m_seed);
        m_seed->setMaximum(int(limits::kMaxSeed - (n - 1)));
        emit changed();
    });
    connect(m_seed, &QSpinBox::valueChanged, this, &StylePanel::changed);
    connectSlider(m_strength, m_strengthValue);
    connectSlider(m_towards, m_towardsValue);
    connect(m_cleanup, &QCheckBox::toggled, this, &StylePanel::changed);
    connect(m_interpolate, &QCheckBox::toggled, this, [this] {
        updateEnabled();
        emit changed();
    });
    connect(m_towardsReference, &ClipSlot::dropped, this, [this](const QStringList& files, int row) {
        if (row < 0 && !files.isEmpty())
            setTowardsReferences(files); // library rows: the main window knows their files
    });
    connect(m_towardsLabel, &QComboBox::currentIndexChanged, this, [this] {
        if (interpolate() && source() == Source::Label)
            emit changed();
    });
    connect(m_towardsSeed, &QSpinBox::valueChanged, this, [this] {
        if (interpolate() && source() == Source::Prior)
            emit changed();
    });
    updateEnabled();
}

// A drag emits liveChanged() for every move and changed() on release; keys and clicks emit changed().
void StylePanel::connectSlider(QSlider* slider, QLabel* value)
{
    connect(slider, &QSlider::valueChanged, this, [this, slider, value](int v) {
        value->setText(QString::number(v / 100.0, 'f', 2));
        if (slider == m_towards && !interpolate())
            return;
        if (slider->isSliderDown())
            emit liveChanged();
        else
            emit changed();
    });
    connect(slider, &QSlider::sliderReleased, this, [this, slider] {
        if (slider != m_towards || interpolate())
            emit changed();
    });
}

void StylePanel::setReferences(const QStringList& files)
{
    m_references = files;
    QStringList names;
    for (const QString& f : files)
        names << (QFileInfo(f).isDir() ? tr("%1 (folder)").arg(QFileInfo(f).fileName()) : QFileInfo(f).fileName());
    m_reference->setText(names.join(QStringLiteral(", ")));
    if (source() != Source::Reference)
        setSource(Source::Reference); // emits changed()
    else
        emit changed();
}

session::StyleSettings StylePanel::settings() const
{
    using Kind = session::StyleSettings::Source;
    session::StyleSettings s;
    s.source = source() == Source::Reference ? Kind::Reference : source() == Source::Prior ? Kind::Prior : Kind::Label;
    s.references = m_references;
    s.label = label();
    s.samples = samples();
    s.seed = static_cast<unsigned long long>(seed());
    s.strength = strength();
    s.cleanup = cleanup();
    s.interpolate = interpolate();
    s.towardsReferences = m_towardsReferences;
    s.towardsLabel = towardsLabel();
    s.towardsSeed = static_cast<unsigned long long>(towardsSeed());
    s.towardsWeight = towardsWeight();
    return s;
}

void StylePanel::setSettings(const session::StyleSettings& s)
{
    using Kind = session::StyleSettings::Source;
    const QSignalBlocker block(this);
    const Source source = s.source == Kind::Reference ? Source::Reference
        : s.source == Kind::Prior                     ? Source::Prior
                                                      : Source::Label;
    setReferences(s.references); // switches to Reference: the source is set after it
    if (!s.label.isEmpty())
        setLabel(s.label); // false until the labels arrive: the window sets it then
    setSamples(s.samples);
    setSeed(int(std::min<unsigned long long>(s.seed, static_cast<unsigned long long>(m_seed->maximum()))));
    setStrength(s.strength);
    setCleanup(s.cleanup);
    if (!s.towardsReferences.isEmpty())
        setTowardsReferences(s.towardsReferences); // checks Interpolate: set below
    if (!s.towardsLabel.isEmpty())
        setTowardsLabel(s.towardsLabel);
    setTowardsSeed(int(std::min<unsigned long long>(s.towardsSeed, static_cast<unsigned long long>(limits::kMaxSeed))));
    setTowardsWeight(s.towardsWeight);
    setSource(source);
    setInterpolate(s.interpolate);
}

void StylePanel::setContentName(const QString& name)
{
    m_content->setText(name);
}

StylePanel::Source StylePanel::source() const
{
    return Source(m_source->currentIndex());
}

void StylePanel::setSource(Source source)
{
    m_source->setCurrentIndex(int(source));
}

void StylePanel::setLabels(const QStringList& labels)
{
    const QString keep = m_label->currentText();
    {
        const QSignalBlocker block(m_label);
        m_label->clear();
        m_label->addItems(labels);
        const int i = labels.indexOf(keep);
        m_label->setCurrentIndex(i >= 0 ? i : labels.isEmpty() ? -1 : 0);
    }
    const QString keepTowards = m_towardsLabel->currentText();
    {
        const QSignalBlocker block(m_towardsLabel);
        m_towardsLabel->clear();
        m_towardsLabel->addItems(labels);
        const int i = labels.indexOf(keepTowards);
        // By default another label than the first one's.
        m_towardsLabel->setCurrentIndex(i >= 0 ? i : labels.size() > 1 ? 1 : labels.isEmpty() ? -1 : 0);
    }
    if (source() == Source::Label)
        emit changed();
}

QString StylePanel::label() const
{
    return m_label->currentText();
}

bool StylePanel::setLabel(const QString& label)
{
    const int i = m_label->findText(label);
    if (i < 0)
        return false;
    m_label->setCurrentIndex(i);
    return true;
}

int StylePanel::samples() const
{
    return m_samples->value();
}

void StylePanel::setSamples(int n)
{
    m_samples->setValue(n);
}

int StylePanel::seed() const
{
    return m_seed->value();
}

void StylePanel::setSeed(int seed)
{
    m_seed->setValue(seed);
}

double StylePanel::strength() const
{
    return m_strength->value() / 100.0;
}

void StylePanel::setStrength(double w)
{
    m_strength->setValue(qRound(w * 100));
}

bool StylePanel::cleanup() const
{
    return m_cleanup->isChecked();
}

void StylePanel::setCleanup(bool on)
{
    m_cleanup->setChecked(on);
}

bool StylePanel::interpolate() const
{
    return m_interpolate->isChecked();
}

void StylePanel::setInterpolate(bool on)
{
    m_interpolate->setChecked(on);
}

void StylePanel::setTowardsReferences(const QStringList& files)
{
    m_towardsReferences = files;
    QStringList names;
    for (const QString& f : files)
        names << (QFileInfo(f).isDir() ? tr("%1 (folder)").arg(QFileInfo(f).fileName()) : QFileInfo(f).fileName());
    m_towardsReference->setText(names.join(QStringLiteral(", ")));
    QSignalBlocker block(this); // one changed() below
    setInterpolate(true);
    if (source() != Source::Reference)
        setSource(Source::Reference);
    updateEnabled();
    block.unblock();
    emit changed();
}

QString StylePanel::towardsLabel() const
{
    return m_towardsLabel->currentText();
}

bool StylePanel::setTowardsLabel(const QString& label)
{
    const int i = m_towardsLabel->findText(label);
    if (i < 0)
        return false;
    m_towardsLabel->setCurrentIndex(i);
    return true;
}

int StylePanel::towardsSeed() const
{
    return m_towardsSeed->value();
}

void StylePanel::setTowardsSeed(int seed)
{
    m_towardsSeed->setValue(seed);
}

double StylePanel::towardsWeight() const
{
    return m_towards->value() / 100.0;
}

void StylePanel::setTowardsWeight(double w)
{
    m_towards->setValue(qRound(w * 100));
}

void StylePanel::setBusy(bool busy)
{
    m_busy->setVisible(busy);
}

bool StylePanel::isBusy() const
{
    return !m_busy->isHidden();
}

void StylePanel::setStatus(const QString& text)
{
    m_status->setText(text);
}

QString StylePanel::status() const
{
    return m_status->text();
}

void StylePanel::updateEnabled()
{
    m_reference->setEnabled(true); // a drop there always works: it switches to the reference
    m_label->setEnabled(source() == Source::Label);
    // The second source's row of the current kind, and the mix, while interpolating.
    const bool on = interpolate();
    m_form->setRowVisible(m_towardsReference, on && source() == Source::Reference);
    m_form->setRowVisible(m_towardsLabel, on && source() == Source::Label);
    m_form->setRowVisible(m_towardsSeed, on && source() == Source::Prior);
    m_form->setRowVisible(m_towardsRow, on);
}

} // namespace ms::widgets
