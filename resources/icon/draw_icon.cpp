// draw_icon OUTDIR SIZE...: the studio's application icon, drawn once here and written as
// OUTDIR/hicolor/NxN/apps/motionstyle-studio.png for each SIZE and as the scalable SVG, so the
// bitmaps and the vector icon cannot differ. A build-time tool (Qt Gui only, no display needed).

#include <QDir>
#include <QFile>
#include <QImage>
#include <QLinearGradient>
#include <QPainter>
#include <QPainterPath>
#include <QTextStream>

#include <cstdio>
#include <vector>

namespace {

// A stick figure mid-stride, in units of the icon's side.
struct Bone {
    QPointF a, b;
};
const QPointF kHead(0.58, 0.21);
constexpr double kHeadRadius = 0.075;
const std::vector<Bone> kBones = {
    { { 0.55, 0.32 }, { 0.49, 0.55 } }, // spine
    { { 0.55, 0.33 }, { 0.42, 0.43 } }, { { 0.42, 0.43 }, { 0.35, 0.55 } }, // back arm
    { { 0.55, 0.33 }, { 0.66, 0.44 } }, { { 0.66, 0.44 }, { 0.75, 0.37 } }, // front arm
    { { 0.49, 0.55 }, { 0.38, 0.70 } }, { { 0.38, 0.70 }, { 0.29, 0.83 } }, // back leg
    { { 0.49, 0.55 }, { 0.59, 0.70 } }, { { 0.59, 0.70 }, { 0.68, 0.85 } }, // front leg
};
constexpr double kBoneWidth = 0.058;
constexpr double kCornerRadius = 0.19;
constexpr double kGhostShift = -0.13; // the restyled copy trails the figure
const char* const kTop = "#2b4f9e";
const char* const kBottom = "#142a57";
const char* const kFigure = "#ffffff";
const char* const kGhost = "#ff9b3d";

void drawFigure(QPainter& p, double side, double shift, const QColor& colour)
{
    QPen pen(colour, kBoneWidth * side, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
    p.setPen(pen);
    for (const Bone& bone : kBones)
        p.drawLine(QPointF(bone.a.x() + shift, bone.a.y()) * side, QPointF(bone.b.x() + shift, bone.b.y()) * side);
    p.setPen(Qt::NoPen);
    p.setBrush(colour);
    p.drawEllipse(QPointF(kHead.x() + shift, kHead.y()) * side, kHeadRadius * side, kHeadRadius * side);
}

QImage drawPng(int side)
{
    QImage image(side, side, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::transparent);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    QLinearGradient gradient(0, 0, 0, side);
    gradient.setColorAt(0, QColor(kTop));
    gradient.setColorAt(1, QColor(kBottom));
    QPainterPath background;
    background.addRoundedRect(QRectF(0, 0, side, side), kCornerRadius * side, kCornerRadius * side);
    p.fillPath(background, gradient);
    drawFigure(p, side, kGhostShift, QColor(kGhost));
    drawFigure(p, side, 0, QColor(kFigure));
    return image;
}

QString svgFigure(double shift, const char* colour)
{
    constexpr double side = 256;
    QString out;
    QTextStream s(&out);
    s << "  <g stroke=\"" << colour << "\" fill=\"" << colour << "\" stroke-width=\"" << kBoneWidth * side
      << "\" stroke-linecap=\"round\">\n";
    for (const Bone& bone : kBones)
        s << "    <line x1=\"" << (bone.a.x() + shift) * side << "\" y1=\"" << bone.a.y() * side << "\" x2=\""
          << (bone.b.x() + shift) * side << "\" y2=\"" << bone.b.y() * side << "\"/>\n";
    s << "    <circle stroke=\"none\" cx=\"" << (kHead.x() + shift) * side << "\" cy=\"" << kHead.y() * side
      << "\" r=\"" << kHeadRadius * side << "\"/>\n  </g>\n";
    return out;
}

QString drawSvg()
{
    constexpr double side = 256;
    QString out;
    QTextStream s(&out);
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"256\" height=\"256\" viewBox=\"0 0 256 256\">\n"
      << "  <defs><linearGradient id=\"bg\" x1=\"0\" y1=\"0\" x2=\"0\" y2=\"1\"><stop offset=\"0\" stop-color=\""
      << kTop << "\"/><stop offset=\"1\" stop-color=\"" << kBottom << "\"/></linearGradient></defs>\n"
      << "  <rect width=\"256\" height=\"256\" rx=\"" << kCornerRadius * side << "\" fill=\"url(#bg)\"/>\n"
      << svgFigure(kGhostShift, kGhost) << svgFigure(0, kFigure) << "</svg>\n";
    return out;
}

bool fail(const QString& message)
{
    std::fprintf(stderr, "draw_icon: %s\n", qPrintable(message));
    return false;
}

bool writeIcon(
    const QString& outDir, const QString& sizeDir, const QString& name, const QByteArray* svg, const QImage* png)
{
    const QString dir = outDir + "/hicolor/" + sizeDir + "/apps";
    if (!QDir().mkpath(dir))
        return fail("cannot create " + dir);
    const QString path = dir + "/" + name;
    if (png)
        return png->save(path, "PNG") || fail("cannot write " + path);
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly) || file.write(*svg) != svg->size())
        return fail("cannot write " + path);
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: draw_icon OUTDIR SIZE...\n");
        return 2;
    }
    const QString outDir = QString::fromLocal8Bit(argv[1]);
    const QByteArray svg = drawSvg().toUtf8();
    if (!writeIcon(outDir, "scalable", "motionstyle-studio.svg", &svg, nullptr))
        return 1;
    for (int i = 2; i < argc; ++i) {
        bool ok = false;
        const int side = QString::fromLocal8Bit(argv[i]).toInt(&ok);
        if (!ok || side < 16 || side > 1024)
            return fail(QString("size '%1' is not a whole number from 16 to 1024").arg(argv[i])) ? 0 : 2;
        const QImage png = drawPng(side);
        if (!writeIcon(outDir, QString("%1x%1").arg(side), "motionstyle-studio.png", nullptr, &png))
            return 1;
    }
    return 0;
}
