// The report's HTML: its Markdown rendered by md4c (CommonMark with tables), with every image embedded as
// a data URI so that report.html is one self-contained file.
#pragma once

#include <filesystem>
#include <string>

namespace orthocast::optimize {

/// A complete HTML page for the Markdown text; image paths are relative to `image_dir` and embedded
/// (PNG, SVG); an image that cannot be read keeps its path.
std::string markdown_to_html(const std::string& markdown, const std::filesystem::path& image_dir,
                             const std::string& title = "orthocast report");

}  // namespace orthocast::optimize
