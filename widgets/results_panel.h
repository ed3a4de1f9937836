#pragma once
// The results dock: one row per sample and per favourite, named as the grid labels them (content ·
// style · seed), with a star (keep as a favourite, or drop one), re-roll (that sample alone, with a
// fresh seed) and "use as content" (the result becomes the content clip). The main window does the
// work; this only asks. Buttons are named per row (favouriteButton_s0, rerollButton_s0,
// useAsContentButton_f1) for tests and accessibility.

#include "widgets/session/workspace_state.h"

#include <QString>
#include <QWidget>

#include <vector>

class QVBoxLayout;
class QLabel;

namespace ms::widgets {

class ResultsPanel : public QWidget
{
    Q_OBJECT

public:
    struct Row {
        QString name;
        bool favourite = false; // a sample that is also kept as a favourite shows a full star
    };

    explicit ResultsPanel(QWidget* parent = nullptr);

    void setResults(const std::vector<Row>& samples, const std::vector<Row>& favourites);
    int sampleRows() const { return m_samples; }
    int favouriteRows() const { return m_favourites; }

signals:
    void favouriteToggled(ms::session::ResultRef result);
    void rerollRequested(int sample);
    void useAsContentRequested(ms::session::ResultRef result);

private:
    QWidget* makeRow(const Row& row, session::ResultRef ref);

    QVBoxLayout* m_rows = nullptr;
    QLabel* m_empty = nullptr;
    int m_samples = 0, m_favourites = 0;
};

} // namespace ms::widgets
