// The report's HTML: Markdown rendered by md4c, images embedded.
#include "optimize/report/markdown_html.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

TEST(ReportHtml, RendersEmphasisCodeAndTablesAsHtml) {
  const std::string html = markdown_to_html(
      "# Title\n\nThe cast weighs **58.5 g**, TetGen `-pq1.414`.\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n- "
      "one\n- two\n",
      ".");
  EXPECT_NE(html.find("<h1>Title</h1>"), std::string::npos);
  EXPECT_NE(html.find("<strong>58.5 g</strong>"), std::string::npos);
  EXPECT_NE(html.find("<code>-pq1.414</code>"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("<li>two</li>"), std::string::npos);
  EXPECT_EQ(html.find("**"), std::string::npos);
  const std::string raw = markdown_to_html("material <b>PP</b> & co", ".", "a <title>");
  EXPECT_NE(raw.find("&lt;b&gt;PP&lt;/b&gt; &amp; co"), std::string::npos) << raw;  // text, never markup
  EXPECT_NE(raw.find("<title>a &lt;title&gt;</title>"), std::string::npos);
  EXPECT_EQ(html.find('`'), std::string::npos);
}

TEST(ReportHtml, EmbedsImagesAsDataUris) {
  const fs::path dir = fs::temp_directory_path() / "orthocast_report_test";
  fs::create_directories(dir);
  { std::ofstream(dir / "plot.svg") << "<svg xmlns=\"http://www.w3.org/2000/svg\"/>"; }
  { std::ofstream(dir / "x.png", std::ios::binary) << std::string("\x89PNG\r\n", 6); }
  const std::string html =
      markdown_to_html("![plot](plot.svg)\n\n![pic](x.png)\n\n![gone](missing.png)\n", dir);
  EXPECT_NE(
      html.find("src=\"data:image/svg+xml;base64,PHN2ZyB4bWxucz0iaHR0cDovL3d3dy53My5vcmcvMjAwMC9zdmciLz4=\""),
      std::string::npos)
      << html;
  EXPECT_NE(html.find("src=\"data:image/png;base64,iVBORw0K\""), std::string::npos)
      << html;  // 6 bytes: no padding
  EXPECT_NE(html.find("src=\"missing.png\""), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace orthocast::optimize
