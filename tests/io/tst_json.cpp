// io::parseJson: nesting, escapes, numbers whatever the locale, the line of every value, errors
// with line and column, and the nesting limit; io::JsonWriter's compact and indented output read back.

#include "io/json.h"
#include "io/json_writer.h"

#include <QTest>

#include <clocale>
#include <locale>
#include <string>

using namespace ms::io;
using ms::Result;

namespace {

JsonValue parsed(const std::string& text)
{
    Result<JsonValue> v = parseJson(text, "test.json");
    if (!v)
        qFatal("%s", ms::toDisplayString(v.error()).c_str());
    return *v;
}

std::string nested(int levels, const std::string& inside)
{
    return std::string(std::size_t(levels), '[') + inside + std::string(std::size_t(levels), ']');
}

} // namespace

class TestJson : public QObject
{
    Q_OBJECT
private slots:
    void nesting();
    void escapes();
    void numbers();
    void numbersIgnoreTheLocale();
    void valuesKnowTheirLine();
    void errors_data();
    void errors();
    void nestingLimit();
    void writerCompactAndIndented();
};

void TestJson::nesting()
{
    const JsonValue v = parsed(R"( {"a": [1, {"b": null, "c": true}, []], "d": false, "e": {}, "a": "again"} )");
    QVERIFY(v.type == JsonValue::Type::Object);
    QCOMPARE(int(v.members.size()), 4);
    QCOMPARE(QString::fromStdString(v.members[1].first), QString("d")); // file order
    const JsonValue* a = v.find("a");
    QVERIFY(a && a->type == JsonValue::Type::Array); // the first of two "a"
    QCOMPARE(int(a->items.size()), 3);
    QCOMPARE(a->items[0].number, 1.0);
    const JsonValue& inner = a->items[1];
    QVERIFY(inner.type == JsonValue::Type::Object);
    QVERIFY(inner.find("b") && inner.find("b")->type == JsonValue::Type::Null);
    QVERIFY(inner.find("c")->type == JsonValue::Type::Bool && inner.find("c")->number == 1);
    QVERIFY(a->items[2].type == JsonValue::Type::Array && a->items[2].items.empty());
    QVERIFY(v.find("d")->type == JsonValue::Type::Bool && v.find("d")->number == 0);
    QVERIFY(v.find("e")->type == JsonValue::Type::Object && v.find("e")->members.empty());
    QVERIFY(!v.find("z"));
    QVERIFY(!inner.find("a")); // members of the outer object only
    // A scalar document.
    QCOMPARE(QString::fromStdString(parsed("  \"x\"  ").text), QString("x"));
}

void TestJson::escapes()
{
    const JsonValue v = parsed(R"(["\"q\" \\ \/ \n\t\r\b\f", "\u0041\u00e9\u20ac", "caf\u00E9", "raw é"])");
    QCOMPARE(int(v.items.size()), 4);
    QVERIFY(v.items[0].text == "\"q\" \\ / \n\t\r\b\f");
    QVERIFY(v.items[1].text == "A\xC3\xA9\xE2\x82\xAC"); // UTF-8 of A, e acute, euro
    QVERIFY(v.items[2].text == "caf\xC3\xA9"); // upper-case hex digits
    QVERIFY(v.items[3].text == "raw \xC3\xA9"); // UTF-8 passes through
    // Escapes in member names too.
    QVERIFY(parsed(R"({"a\tb": 1})").members[0].first == "a\tb");
}

void TestJson::numbers()
{
    const JsonValue v = parsed("[0, -0.5, 3.25, 1e3, -1.25E-2, 12345678901234, 0.1]");
    QCOMPARE(int(v.items.size()), 7);
    for (const JsonValue& item : v.items)
        QVERIFY(item.type == JsonValue::Type::Number);
    QCOMPARE(v.items[0].number, 0.0);
    QCOMPARE(v.items[1].number, -0.5);
    QCOMPARE(v.items[2].number, 3.25);
    QCOMPARE(v.items[3].number, 1000.0);
    QCOMPARE(v.items[4].number, -0.0125);
    QCOMPARE(v.items[5].number, 12345678901234.0);
    QVERIFY(v.items[6].number == 0.1); // correctly rounded
}

void TestJson::numbersIgnoreTheLocale()
{
    // A German locale writes 0,5: a reader going through the C locale would stop at the point.
    const char* names[] = { "de_DE.UTF-8", "de_DE.utf8", "de_DE" };
    const char* set = nullptr;
    for (const char* name : names)
        if ((set = std::setlocale(LC_ALL, name)))
            break;
    if (!set)
        QSKIP("no German locale installed");
    std::locale::global(std::locale(set));
    const Result<JsonValue> v = parseJson("{\"scale\": 0.5, \"offset\": [-12.75, 1e-3]}");
    std::locale::global(std::locale::classic());
    std::setlocale(LC_ALL, "C");
    QVERIFY(v.ok());
    QCOMPARE(v->find("scale")->number, 0.5);
    QCOMPARE(v->find("offset")->items[0].number, -12.75);
    QCOMPARE(v->find("offset")->items[1].number, 0.001);
}

void TestJson::valuesKnowTheirLine()
{
    const JsonValue v = parsed("{\n  \"a\": 1,\n  \"b\": [\n    2,\n\n    \"three\"\n  ]\n}\n");
    QCOMPARE(v.line, 1);
    QCOMPARE(v.find("a")->line, 2);
    QCOMPARE(v.find("b")->line, 3);
    QCOMPARE(v.find("b")->items[0].line, 4);
    QCOMPARE(v.find("b")->items[1].line, 6);
}

void TestJson::errors_data()
{
    QTest::addColumn<QString>("json");
    QTest::addColumn<int>("line");
    QTest::addColumn<int>("column");
    QTest::addColumn<QString>("message");
    QTest::newRow("missing colon") << "{\"a\": 1,\n \"b\" 2}" << 2 << 6 << "expected ':' after the member name";
    QTest::newRow("unclosed array") << "[1, 2" << 1 << 6 << "expected ',' or ']'";
    QTest::newRow("unclosed object") << "{\"a\": 1\n\n" << 3 << 1 << "expected ',' or '}'";
    QTest::newRow("bad literal") << "{\"a\": tru}" << 1 << 7 << "expected a value";
    QTest::newRow("empty") << "" << 1 << 1 << "expected a value";
    QTest::newRow("only spaces") << "  \n  " << 2 << 3 << "expected a value";
    QTest::newRow("trailing text") << "[1] x" << 1 << 5 << "expected the end of the document";
    QTest::newRow("unclosed string") << "\"abc" << 1 << 5 << "a string is not closed";
    QTest::newRow("string over a line") << "[\"a\nb\"]" << 1 << 4 << "a string is not closed on its line";
    QTest::newRow("bad \\u") << "\"\\u12G4\"" << 1 << 3 << "expected four hex digits after \\u";
    QTest::newRow("short \\u at the end") << "\"\\u12" << 1 << 3 << "expected four hex digits after \\u";
    QTest::newRow("plus sign") << "+1" << 1 << 1 << "expected a number without a '+' sign";
    QTest::newRow("unquoted name") << "{1: 2}" << 1 << 2 << "expected a member name in quotes";
    QTest::newRow("double comma") << "\n\n  [1,,2]" << 3 << 6 << "expected a value";
    QTest::newRow("trailing comma") << "{\"a\": 1,\n}" << 2 << 1 << "expected a member name in quotes";
}

void TestJson::errors()
{
    QFETCH(QString, json);
    QFETCH(int, line);
    QFETCH(int, column);
    QFETCH(QString, message);
    const Result<JsonValue> v = parseJson(json.toStdString(), "labels.json");
    QVERIFY2(!v.ok(), "malformed JSON was accepted");
    QVERIFY(v.error().kind == ms::Error::Kind::Parse);
    QVERIFY2(QString::fromStdString(v.error().message).startsWith(message), v.error().message.c_str());
    QCOMPARE(v.error().line, line);
    QCOMPARE(v.error().column, column);
    QCOMPARE(QString::fromStdString(ms::toDisplayString(v.error())),
        QString("labels.json:%1:%2: %3").arg(line).arg(column).arg(QString::fromStdString(v.error().message)));
}

void TestJson::nestingLimit()
{
    // 64 levels of arrays or objects are read, the 65th is refused, and a deep bomb fails quickly
    // without exhausting the stack.
    const Result<JsonValue> deepest = parseJson(nested(64, "1"));
    QVERIFY2(deepest.ok(), deepest.ok() ? "" : deepest.error().message.c_str());
    const JsonValue* v = &*deepest;
    for (int level = 1; level < 64; ++level)
        v = &v->items[0];
    QCOMPARE(v->items[0].number, 1.0);
    std::string objects;
    for (int i = 0; i < 64; ++i)
        objects += "{\"k\":";
    objects += "0" + std::string(64, '}');
    QVERIFY(parseJson(objects).ok());

    const Result<JsonValue> tooDeep = parseJson(nested(65, "1"));
    QVERIFY(!tooDeep.ok());
    QVERIFY2(QString::fromStdString(tooDeep.error().message).contains("nested more than 64 deep"),
        tooDeep.error().message.c_str());
    QCOMPARE(tooDeep.error().column, 65); // at the 65th bracket
    QVERIFY(!parseJson(nested(65, "")).ok()); // empty arrays count as levels too
    QVERIFY(!parseJson(objects.insert(0, "[")).ok());
    const Result<JsonValue> bomb = parseJson(std::string(1'000'000, '['));
    QVERIFY(!bomb.ok());
    QVERIFY(QString::fromStdString(bomb.error().message).contains("nested more than 64 deep"));
}

void TestJson::writerCompactAndIndented()
{
    const auto write = [](JsonWriter& w) {
        w.beginObject();
        w.key("a").beginArray().value(1).value(18446744073709551615ULL).endArray();
        w.key("b").beginObject().endObject();
        w.key("c").beginArray().endArray();
        w.key("d").beginObject().key("e").value("x\"y").key("f").null().endObject();
        w.endObject();
    };
    JsonWriter compact;
    write(compact);
    QCOMPARE(compact.str(), std::string(R"({"a":[1,18446744073709551615],"b":{},"c":[],"d":{"e":"x\"y","f":null}})"));
    JsonWriter indented(2);
    write(indented);
    QCOMPARE(indented.str(),
        std::string("{\n  \"a\": [\n    1,\n    18446744073709551615\n  ],\n  \"b\": {},\n  \"c\": [],\n"
                    "  \"d\": {\n    \"e\": \"x\\\"y\",\n    \"f\": null\n  }\n}"));
    // One value a line: the reader's lines name them.
    const JsonValue v = parsed(indented.str());
    QCOMPARE(v.find("a")->items[1].line, 4);
    QCOMPARE(v.find("d")->find("f")->line, 10);
    QCOMPARE(v.find("d")->find("e")->text, std::string("x\"y"));
}

QTEST_APPLESS_MAIN(TestJson)
#include "tst_json.moc"
