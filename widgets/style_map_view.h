#pragma once
// The Style Map dock: the t-SNE map of a library folder's style codes (widgets/session/style_map_job.h)
// as a scatter plot drawn with QPainter. Points are coloured by style label with a legend; hovering
// a point shows its clip's name and label, clicking it emits the clip's file (the main window makes
// it the style reference); the current results are drawn as outlined stars with their names. The
// panel around the view has the "Library folder..." button, a progress bar while the map is
// computed, and exports to PNG (the view rendered to an image) and CSV (`motionstyle map`'s format).

#include "widgets/session/style_map_job.h"
#include "widgets/session/stylize_job.h"

#include <QColor>
#include <QFont>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QWidget>

#include <memory>
#include <vector>

class QLabel;
class QPainter;
class QProgressBar;
class QPushButton;

namespace ms::widgets {

class StyleMapView : public QWidget
{
    Q_OBJECT

public:
    explicit StyleMapView(QWidget* parent = nullptr);

    void setMap(std::shared_ptr<const session::StyleMapData> map);
    std::shared_ptr<const session::StyleMapData> map() const { return m_map; }
    // Shown in place of the map when there is none.
    void setMessage(const QString& text);

    // Library points (the map's clips) and the extras (results), in widget coordinates.
    int pointCount() const;
    QPointF pointPosition(int i) const;
    int extraCount() const;
    QPointF extraPosition(int i) const;
    // The library point under `pos` (within its disc and a few pixels), -1 when none.
    int pointAt(const QPointF& pos) const;
    int hoveredPoint() const { return m_hover; }
    QString toolTipFor(int i) const; // "name\nlabel: happy"
    // The colour of label `label` ("" = unlabelled), as the points and the legend show it.
    QColor labelColour(const QString& label) const;
    // The legend's entries as drawn ("elderly (4)", "no label (1)", "current results (2)").
    QStringList legendTexts() const;

    // The map drawn into an image of `size` (the PNG export and the headless screenshot).
    QImage renderImage(const QSize& size) const;

signals:
    void clipClicked(const QString& file);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    struct Layout {
        QRectF plot, legend, title;
        bool below = false; // the legend below the plot (a narrow view), else beside it
        QFont font, titleFont;
        double unit = 1, line = 20, swatch = 7;
        double scale = 1, midX = 0, midY = 0, radius = 4;
        QPointF at(double x, double y) const;
    };
    struct LegendEntry {
        QColor colour;
        QString text;
        bool star = false; // the results' entry
    };
    std::vector<LegendEntry> legendEntries(bool oneLine) const;
    QString resultsContent() const; // the content all results share, "" when they do not
    Layout layoutFor(const QRectF& rect) const;
    void paintMap(QPainter& p, const QRectF& rect) const;
    void rebuildColours();

    std::shared_ptr<const session::StyleMapData> m_map;
    std::vector<QString> m_labels; // sorted, "" first when present
    std::vector<int> m_counts;
    std::vector<QColor> m_colours;
    std::vector<int> m_labelOf; // per clip: index into m_labels
    QString m_message;
    int m_hover = -1;
};

class StyleMapPanel : public QWidget
{
    Q_OBJECT

public:
    explicit StyleMapPanel(QWidget* parent = nullptr);

    StyleMapView* view() const { return m_view; }
    session::StyleMapRunner* runner() const { return m_runner; }

    // The library's folders (or clip files); the map is computed again off the GUI thread.
    void setInputs(const QStringList& inputs);
    QStringList inputs() const { return m_inputs; }
    // The current results, marked on the map (placed on it without moving the library's points).
    void setResults(const std::vector<session::StylizeResult>& results);

    bool exportPng(const QString& file, const QSize& size = QSize(1280, 900));
    bool exportCsv(const QString& file);
    QString status() const;
    bool isComputing() const;

signals:
    void clipActivated(const QString& file);

private:
    void request();
    void chooseFolder();
    void onExportPng();
    void onExportCsv();
    void showProgress(int stage, int done, int total);
    void onFinished(std::shared_ptr<const session::StyleMapData> map);

    StyleMapView* m_view = nullptr;
    session::StyleMapRunner* m_runner = nullptr;
    QPushButton* m_folderButton = nullptr;
    QPushButton* m_pngButton = nullptr;
    QPushButton* m_csvButton = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_status = nullptr;
    QStringList m_inputs;
    std::vector<session::StyleMapExtra> m_extras;
};

// "N clips of F files (k skipped); style codes X s, t-SNE Y s (Barnes-Hut)".
QString styleMapSummary(const session::StyleMapData& map);

} // namespace ms::widgets
