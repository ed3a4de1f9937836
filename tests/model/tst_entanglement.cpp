// The style map's style-code/action entanglement figure (model/style_map.h) on hand-placed points
// whose answers are counted by hand.

#include "model/style_map.h"

#include <QtTest>

using namespace ms::model;

namespace {

StyleMapClip clip(const char* style, const char* action)
{
    StyleMapClip c;
    c.name = std::string(style) + "-" + action;
    c.label = style;
    c.action = action;
    return c;
}

} // namespace

class TestEntanglement : public QObject
{
    Q_OBJECT

private slots:
    void nearestSameStyleNeighboursByHand();
    void clipsWithoutLabelsOrPeersAreLeftOut();
};

void TestEntanglement::nearestSameStyleNeighboursByHand()
{
    // Style a: two x clips at 0 and 1, two y clips at 10 and 11. Style b: an x clip at 0.5 (closest
    // to the a clips, but of another style) and a y clip at 100.
    const std::vector<StyleMapClip> clips { clip("a", "x"), clip("a", "x"), clip("a", "y"), clip("a", "y"),
        clip("b", "x"), clip("b", "y") };
    Eigen::MatrixXd points(6, 1);
    points << 0, 1, 10, 11, 0.5, 100;
    // k = 1: every a clip's nearest a clip has its action (1 each); each b clip's only b peer has the
    // other action (0 each): 4 / 6. Chance: an a clip has 1 of 3 peers with its action, a b clip 0 of
    // 1: (4 / 3) / 6 = 2 / 9.
    std::optional<ActionEntanglement> e = actionEntanglement(clips, points, 1);
    QVERIFY(e.has_value());
    QCOMPARE(e->clips, 6);
    QCOMPARE(e->k, 1);
    QVERIFY(std::abs(e->share - 4.0 / 6) < 1e-12);
    QVERIFY(std::abs(e->chance - 2.0 / 9) < 1e-12);
    // k = 10 takes every peer of the style: the share is chance.
    e = actionEntanglement(clips, points, 10);
    QVERIFY(std::abs(e->share - 2.0 / 9) < 1e-12 && std::abs(e->chance - 2.0 / 9) < 1e-12);
    // k = 2: a at 0 sees 1 (x) and 10 (y): 1/2; a at 1: 0 and 10: 1/2; a at 10: 11 and 1: 1/2; a at
    // 11: 10 and 1: 1/2; the b clips 0: (4 / 2) / 6 = 1 / 3.
    e = actionEntanglement(clips, points, 2);
    QVERIFY(std::abs(e->share - 1.0 / 3) < 1e-12);
}

void TestEntanglement::clipsWithoutLabelsOrPeersAreLeftOut()
{
    std::vector<StyleMapClip> clips { clip("a", "x"), clip("a", "x"), clip("c", "x"), clip("a", "") };
    clips.push_back(StyleMapClip {}); // no label at all
    Eigen::MatrixXd points(5, 2);
    points << 0, 0, 1, 0, 2, 0, 0.5, 0, 3, 3;
    const std::optional<ActionEntanglement> e = actionEntanglement(clips, points);
    QVERIFY(e.has_value());
    QCOMPARE(e->clips, 2); // the two a/x clips; c has no peer, the others no labels
    QCOMPARE(e->share, 1.0);
    QCOMPARE(e->chance, 1.0);
    QVERIFY(!actionEntanglement({ clip("a", "x") }, Eigen::MatrixXd::Zero(1, 2)).has_value());
}

QTEST_GUILESS_MAIN(TestEntanglement)
#include "tst_entanglement.moc"
