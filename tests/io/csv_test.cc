#include "io/csv.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <sstream>

#include "io/number_format.h"

namespace posebudget {
namespace {

TEST(Csv, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(CsvQuote("plain"), "plain");
  EXPECT_EQ(CsvQuote("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvQuote("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvQuote("two\nlines"), "\"two\nlines\"");
}

TEST(Csv, WriterAndParserRoundTrip) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.Header({"id", "note", "value_mm"});
  csv.Text("P1").Text("a, \"quoted\"\nnote").Number(0.1).EndRow();
  csv.Text("P2").Empty().Number(-2.5e-12).EndRow();
  const std::vector<CsvRow> rows = ParseCsv(out.str(), "test.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].fields[1], "a, \"quoted\"\nnote");
  EXPECT_EQ(rows[1].fields[2], "0.1");
  EXPECT_EQ(rows[2].fields[1], "");
  EXPECT_EQ(rows[2].line, 4);  // the quoted field spans lines 2-3
}

TEST(Csv, ParserHandlesCrLfAndBlankLines) {
  const std::vector<CsvRow> rows = ParseCsv("a,b\r\n\r\n1,2\r\n", "x.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].fields[1], "2");
  EXPECT_EQ(rows[1].line, 3);
}

TEST(Csv, ParserRejectsBrokenQuotes) {
  try {
    ParseCsv("a,b\n\"open,2\n", "broken.csv");
    FAIL() << "expected a CsvError";
  } catch (const CsvError& e) {
    EXPECT_STREQ(e.what(), "broken.csv:2:1: unterminated quoted field");
  }
  EXPECT_THROW(ParseCsv("\"x\"y,1\n", "f.csv"), CsvError);
}

TEST(NumberFormat, ShortestRoundTripAndDotDecimals) {
  // A locale with a decimal comma must not leak into reports.
  std::setlocale(LC_ALL, "de_DE.UTF-8");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(1e-300), "1e-300");
  EXPECT_EQ(FormatNumber(0.0001), "0.0001");  // plain decimals in the usual range
  EXPECT_EQ(FormatNumber(123456.5), "123456.5");
  EXPECT_EQ(FormatNumber(2.5e-7), "2.5e-07");
  // 15 significant digits: within 5e-15 relative of the value, and no
  // binary tails.
  for (double x : {1.0 / 3.0, 2.0 / 7.0 * 1e5, -123.456e-7, 0.016124490000000557}) {
    double back = 0.0;
    ASSERT_TRUE(ParseNumber(FormatNumber(x), &back));
    EXPECT_NEAR(back, x, 5e-15 * std::abs(x)) << FormatNumber(x);
  }
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.333333333333333");
  EXPECT_EQ(FormatNumber(0.09062500000000001), "0.090625");
  EXPECT_EQ(FormatNumber(1e20), "1e+20");
  EXPECT_EQ(FormatNumber(-2.5e-300), "-2.5e-300");
  std::setlocale(LC_ALL, "C");
  EXPECT_THROW(FormatNumber(NAN), std::logic_error);
}

TEST(NumberFormat, ParseIsStrict) {
  double x = 0.0;
  EXPECT_TRUE(ParseNumber(" 12.5 ", &x));
  EXPECT_EQ(x, 12.5);
  EXPECT_TRUE(ParseNumber("+1e3", &x));
  EXPECT_EQ(x, 1000.0);
  for (const char* bad : {"", "1,5", "12abc", "nan", "inf", "0x10", "--1"}) {
    EXPECT_FALSE(ParseNumber(bad, &x)) << bad;
  }
}

TEST(NumberFormat, FixedHasNoNegativeZero) {
  EXPECT_EQ(FormatFixed(-0.00001, 4), "0.0000");
  EXPECT_EQ(FormatFixed(-1.23456, 2), "-1.23");
}

}  // namespace
}  // namespace posebudget

namespace posebudget {
namespace {

TEST(NumberFormat, GridPointsPrintAsTheDecimalsTheyStandFor) {
  // 0.05 + 0.25 * 2 / 5 is 0.15000000000000002 in binary arithmetic.
  const double step = 0.05 + 0.25 * 2 / 5;
  EXPECT_NE(step, 0.15);
  EXPECT_EQ(RoundToSignificant(step, 12), 0.15);
  EXPECT_EQ(FormatNumber(RoundToSignificant(0.1 + 0.2, 12)), "0.3");
  EXPECT_EQ(FormatNumber(RoundToSignificant(-123456.7890123456, 6)), "-123457");
  EXPECT_EQ(FormatNumber(RoundToResolution(0.5 * (0.1625 + 0.175), 1e-4)), "0.1688");
  EXPECT_EQ(FormatNumber(RoundToResolution(1234.5678, 0.01)), "1234.57");
  EXPECT_EQ(RoundToSignificant(0.0, 12), 0.0);
}

// Another separator, and the column of each field (UTF-8 characters, not
// bytes) for messages.
TEST(Csv, SeparatorAndFieldColumns) {
  const std::vector<CsvRow> rows = [] {
    std::vector<CsvRow> out;
    ParseCsvRows("a;\"b;c\";d\n\xC3\xA9t\xC3\xA9;1,5;\"x\"\"y\";z\n", "s.csv", ';',
                 [&](CsvRow& row) { out.push_back(row); });
    return out;
  }();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"a", "b;c", "d"}));
  EXPECT_EQ(rows[0].columns, (std::vector<int>{1, 3, 9}));
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"\xC3\xA9t\xC3\xA9", "1,5", "x\"y", "z"}));
  EXPECT_EQ(rows[1].columns, (std::vector<int>{1, 5, 9, 16}));
  try {
    ParseCsvRows("a;b\n1;\"2\"x\n", "s.csv", ';', [](CsvRow&) {});
    FAIL() << "expected a CsvError";
  } catch (const CsvError& e) {
    EXPECT_STREQ(e.what(), "s.csv:2:6: text after a closing quote");
  }
}

TEST(NumberFormat, AComparisonIsNeverContradictedByRounding) {
  // 99.7255 % failed a 99.73 % target: it must not print as 99.73.
  EXPECT_EQ(FormatAgainst(99.7255, 99.73, 2), "99.725");  // 99.72549999... in binary
  EXPECT_EQ(FormatAgainst(99.7299999, 99.73, 2), "99.7299999");
  EXPECT_EQ(FormatAgainst(99.80, 99.73, 2), "99.80");
  EXPECT_EQ(FormatAgainst(99.73, 99.73, 2), "99.73");
}

}  // namespace
}  // namespace posebudget
