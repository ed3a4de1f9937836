#pragma once
// Helpers shared by the Qt Test suites: tolerance compares, paths, generated files.

#include <QDir>
#include <QProcess>
#include <QString>
#include <QTest>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <string>

namespace ms::test {

// A program run to its end: exit code (-1 when it crashed), stdout, stderr.
struct ProcessRun {
    int exitCode = -1;
    QByteArray out, err;
};
inline ProcessRun runProcess(const QString& program, const QStringList& args, int timeoutMs)
{
    QProcess p;
    p.start(program, args);
    if (!p.waitForFinished(timeoutMs))
        qFatal("%s %s did not finish", qPrintable(program), qPrintable(args.join(' ')));
    return { p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
        p.readAllStandardError() };
}

inline std::filesystem::path assimpModels()
{
    return MS_ASSIMP_MODELS;
}
inline std::filesystem::path sharedData()
{
    return MS_SHARED_DATA;
}

// A fresh folder under the build tree for files a test writes.
inline std::filesystem::path outputDir(const std::string& suite)
{
    const std::filesystem::path dir = std::filesystem::path(MS_TEST_OUTPUT) / suite;
    std::filesystem::create_directories(dir);
    return dir;
}

// |a - b| <= tol, component-wise; the message names the worst component.
inline bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol)
{
    return (a - b).cwiseAbs().maxCoeff() <= tol;
}

// Quaternions describe the same rotation when q == p or q == -p.
inline double rotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b)
{
    return std::min((a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff(), (a.coeffs() + b.coeffs()).cwiseAbs().maxCoeff());
}

} // namespace ms::test

#include "io/kinematics.h"
#include "io/rotation.h"

namespace ms::test {
// QCOMPARE cannot print enum classes in Qt 6.4; compare their names instead.
template <class Enum> QString name(Enum e)
{
    return QString::fromUtf8(ms::io::toString(e).data(), qsizetype(ms::io::toString(e).size()));
}
} // namespace ms::test
