// The generated man pages (app/man/): rendered with man(1), they hold what the programs print for
// --help, for every command the program lists and for the sub-commands those name, and the models'
// licence; lintian's warning check passes and the .gz copies are reproducible (gzip -n).

#include <QFile>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTest>

namespace {

QByteArray run(const QString& program, const QStringList& args, QByteArray* err = nullptr,
    const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment())
{
    QProcess p;
    p.setProcessEnvironment(env);
    p.start(program, args);
    if (!p.waitForFinished(120000) || p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0)
        qFatal(
            "%s %s failed: %s", qPrintable(program), qPrintable(args.join(' ')), p.readAllStandardError().constData());
    if (err)
        *err = p.readAllStandardError();
    return p.readAllStandardOutput();
}

QString page(const char* program)
{
    return QStringLiteral(MS_MAN_DIR "/%1.1").arg(QLatin1String(program));
}

// The page as a reader sees it: wide enough that no line is broken, no hyphenation, plain text.
QString render(const QString& file)
{
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("MANWIDTH"), QStringLiteral("1000"));
    env.insert(QStringLiteral("LC_ALL"), QStringLiteral("C.UTF-8"));
    env.remove(QStringLiteral("MAN_KEEP_FORMATTING"));
    return QString::fromUtf8(run(QStringLiteral("man"), { "--nh", "--nj", "-E", "UTF-8", "-l", file }, nullptr, env));
}

QStringList trimmedLines(const QString& text)
{
    QStringList lines;
    for (const QString& l : text.split('\n'))
        lines << l.trimmed();
    return lines;
}

// The commands of `motionstyle --help`: the first word of each line of its "commands:" paragraph.
QStringList listedCommands()
{
    const QStringList lines = QString::fromUtf8(run(MS_CLI, { "--help" })).split('\n');
    QStringList commands;
    const qsizetype start = lines.indexOf(QStringLiteral("commands:"));
    for (qsizetype i = start + 1; start >= 0 && i < lines.size() && !lines[i].trimmed().isEmpty(); ++i)
        commands << lines[i].trimmed().section(' ', 0, 0);
    return commands;
}

} // namespace

class TestManPages : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void everyCommandsHelpIsInThePage();
    void synopsisIsTheUsage();
    void studioPageHasEveryOption();
    void licenceIsInBothPages();
    void noFormatterWarnings();
    void compressedCopiesAreReproducible();
};

void TestManPages::initTestCase()
{
    if (QStandardPaths::findExecutable(QStringLiteral("man")).isEmpty())
        QSKIP("man (man-db) is not installed");
}

void TestManPages::everyCommandsHelpIsInThePage()
{
    const QStringList commands = listedCommands();
    QVERIFY2(commands.size() >= 2, "motionstyle --help lists no commands");
    const QStringList rendered = trimmedLines(render(page("motionstyle")));
    int checked = 0;
    for (const QString& command : commands) {
        QList<QStringList> helps { { command } };
        const QString help = QString::fromUtf8(run(MS_CLI, { command, "--help" }));
        // "motionstyle evaluate stylizer --help": a sub-command with its own help.
        const QRegularExpression sub(QStringLiteral("motionstyle %1 ([a-z][a-z0-9-]*) --help").arg(command));
        for (auto m = sub.globalMatch(help); m.hasNext();)
            helps << QStringList { command, m.next().captured(1) };
        for (const QStringList& args : helps) {
            const QString title = QStringLiteral("motionstyle ") + args.join(' ');
            QVERIFY2(rendered.contains(title), qPrintable(title + " has no heading"));
            const QStringList lines = trimmedLines(QString::fromUtf8(run(MS_CLI, args + QStringList { "--help" })));
            QVERIFY2(lines.first().startsWith(QStringLiteral("usage: ") + title), qPrintable(lines.first()));
            // Every line, in order, after the command's heading.
            qsizetype at = rendered.indexOf(title);
            for (const QString& line : lines) {
                if (line.isEmpty())
                    continue;
                const qsizetype found = rendered.indexOf(line, at + 1);
                QVERIFY2(found > at, qPrintable(title + ": not in the page: " + line));
                at = found;
                ++checked;
            }
        }
    }
    QVERIFY(checked > 10 * commands.size());
}

void TestManPages::synopsisIsTheUsage()
{
    const QString usage = QString::fromUtf8(run(MS_CLI, { "--help" })).section('\n', 0, 0);
    QVERIFY2(usage.startsWith(QStringLiteral("Usage: motionstyle ")), qPrintable(usage));
    const QStringList rendered = trimmedLines(render(page("motionstyle")));
    const qsizetype synopsis = rendered.indexOf(QStringLiteral("SYNOPSIS"));
    QVERIFY(synopsis > 0);
    QCOMPARE(rendered.value(synopsis + 1), usage.mid(7));
}

void TestManPages::studioPageHasEveryOption()
{
#ifdef MS_STUDIO
    const QString help = QString::fromUtf8(run(MS_STUDIO, { "--help" }));
    const QString rendered = render(page("motionstyle-studio"));
    const QRegularExpression option(QStringLiteral("(?<![\\w-])--[a-z][a-z-]*"));
    int options = 0;
    for (auto m = option.globalMatch(help); m.hasNext(); ++options) {
        const QString o = m.next().captured();
        QVERIFY2(rendered.contains(o), qPrintable(o));
    }
    QVERIFY(options >= 15);
    // The SYNOPSIS is each "Usage:" / "or:" line.
    const QStringList page = trimmedLines(rendered);
    const qsizetype synopsis = page.indexOf(QStringLiteral("SYNOPSIS"));
    QVERIFY(synopsis > 0);
    int usages = 0;
    for (const QString& line : help.split('\n')) {
        const auto m = QRegularExpression(QStringLiteral("^\\s*(Usage|or):\\s+(.*)$")).match(line);
        if (!m.hasMatch())
            continue;
        QCOMPARE(page.value(synopsis + 1 + usages), m.captured(2).simplified());
        ++usages;
    }
    QCOMPARE(usages, 3);
#else
    QSKIP("the studio is not built");
#endif
}

void TestManPages::licenceIsInBothPages()
{
    QFile file(QStringLiteral(MS_LICENCE));
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QString licence = QString::fromUtf8(file.readAll()).simplified();
    QVERIFY(licence.contains(QStringLiteral("CC BY-NC 4.0")));
    QStringList pages { page("motionstyle") };
#ifdef MS_STUDIO
    pages << page("motionstyle-studio");
#endif
    for (const QString& p : pages) {
        const QString rendered = render(p).simplified();
        QVERIFY2(rendered.contains(QStringLiteral("MODEL WEIGHTS LICENCE ") + licence), qPrintable(p));
    }
}

void TestManPages::noFormatterWarnings()
{
    QStringList pages { page("motionstyle") };
#ifdef MS_STUDIO
    pages << page("motionstyle-studio");
#endif
    for (const QString& p : pages) {
        // lintian's check (groff-message): -Z keeps the output unformatted, stderr has the warnings.
        QByteArray err;
        run(QStringLiteral("man"), { "--warnings", "-E", "UTF-8", "-l", "-Tutf8", "-Z", p }, &err);
        QVERIFY2(err.isEmpty(), err.constData());
    }
}

void TestManPages::compressedCopiesAreReproducible()
{
    QStringList pages { page("motionstyle") };
#ifdef MS_STUDIO
    pages << page("motionstyle-studio");
#endif
    for (const QString& p : pages) {
        QFile plain(p), gz(p + ".gz");
        QVERIFY(plain.open(QIODevice::ReadOnly) && gz.open(QIODevice::ReadOnly));
        QCOMPARE(run(QStringLiteral("gzip"), { "-dc", p + ".gz" }), plain.readAll());
        // RFC 1952 header: no stored file name (flag bit 3) and no time stamp (bytes 4 to 7).
        const QByteArray header = gz.read(10);
        QCOMPARE(header.size(), 10);
        QCOMPARE(header[3] & 0x08, 0);
        QCOMPARE(header.mid(4, 4), QByteArray(4, '\0'));
        QCOMPARE(header[8], char(2)); // XFL 2: the slowest, best compression (-9)
    }
}

QTEST_GUILESS_MAIN(TestManPages)
#include "tst_man_pages.moc"
