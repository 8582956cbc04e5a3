#include "optimize/report/markdown_html.hpp"

#include <md4c-html.h>

#include <boost/archive/iterators/base64_from_binary.hpp>
#include <boost/archive/iterators/transform_width.hpp>
#include <fstream>
#include <iterator>
#include <regex>

namespace orthocast::optimize {
namespace {

std::string base64(std::string bytes) {
  using namespace boost::archive::iterators;
  using Encoder = base64_from_binary<transform_width<std::string::const_iterator, 6, 8>>;
  const std::size_t pad = (3 - bytes.size() % 3) % 3;
  bytes.append(pad, '\0');  // whole 3-byte groups: the encoder then reads nothing past the end
  std::string out(Encoder(bytes.cbegin()), Encoder(bytes.cend()));
  out.replace(out.size() - pad, pad, pad, '=');
  return out;
}

// ![alt](file.png) -> ![alt](data:image/png;base64,...) for the files that exist under `dir`.
std::string embed_images(const std::string& markdown, const std::filesystem::path& dir) {
  static const std::regex image(R"(!\[([^\]]*)\]\(([^)\s]+)\))");
  std::string out;
  auto last = markdown.cbegin();
  for (std::sregex_iterator it(markdown.begin(), markdown.end(), image), end; it != end; ++it) {
    const std::smatch& m = *it;
    out.append(last, m[0].first);
    last = m[0].second;
    const std::filesystem::path file = dir / m[2].str();
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      out += m[0].str();
      continue;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const std::string type = file.extension() == ".svg" ? "image/svg+xml" : "image/png";
    out += "![" + m[1].str() + "](data:" + type + ";base64," + base64(bytes) + ")";
  }
  out.append(last, markdown.cend());
  return out;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

}  // namespace

std::string markdown_to_html(const std::string& markdown, const std::filesystem::path& image_dir,
                             const std::string& title) {
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + escaped(title) +
      "</title><style>body{font-family:sans-serif;max-width:960px;margin:2em auto;line-height:1.4}"
      "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:3px 8px;text-align:left}"
      "img{max-width:100%}</style></head><body>\n";
  const std::string body = embed_images(markdown, image_dir);
  md_html(
      body.data(), static_cast<MD_SIZE>(body.size()),
      [](const MD_CHAR* text, MD_SIZE size, void* out) {
        static_cast<std::string*>(out)->append(text, size);
      },
      &html, MD_DIALECT_GITHUB | MD_FLAG_NOHTML, 0);  // text such as a material name is never markup
  html += "</body></html>\n";
  return html;
}

}  // namespace orthocast::optimize
