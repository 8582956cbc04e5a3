// The design record a clinic files for a custom-made device (../shared/CLINICAL.md: EU MDR Annex XIII's
// statement, kept 10 years - patient code, prescriber, the device's characteristics as prescribed; ISO 22523
// §4.2's technical documentation; FDA's patient-matched guidance - software and its version, the inputs,
// build orientation, worst-case verification). It is made from a design folder's own outputs - design.json,
// loads.json and, after
// --analyze, fea.json - so every figure in it is one of those files' figures, plus what only the record
// holds: the inputs' SHA-256, the software's commit and libraries, the assumptions and a sign-off block.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace orthocast::optimize {

/// SHA-256 of a file's bytes / of a text, as lower-case hex (OpenSSL's EVP digest).
/// @throws std::invalid_argument when the file cannot be read.
std::string sha256_of_file(const std::filesystem::path& path);
std::string sha256_of_text(const std::string& text);

/// The record of the design in `folder` (design.json there; loads.json when it has load cases, fea.json when
/// analysed) made from
/// the scan file at `scan`. design_record.json's keys include inputs.scan.sha256, inputs.config.sha256 (of
/// the config as applied: design.json's "config"), software.version and .commit, material.source and
/// verification.cases[{name, min_safety_factor, ...}] (fea.json's; empty with "analysed": false without it).
/// @throws std::invalid_argument when design.json is missing or unreadable.
nlohmann::json design_record_json(const std::filesystem::path& folder, const std::filesystem::path& scan);

/// The record as a page to print and sign (Markdown; design_record.html is it rendered).
std::string design_record_markdown(const nlohmann::json& record);

/// Writes design_record.json and design_record.html into `folder` (each atomically).
void write_design_record(const std::filesystem::path& folder, const std::filesystem::path& scan);

/// The browser that prints the record to PDF (Chromium, headless), or none.
std::optional<std::filesystem::path> find_record_printer();
/// Prints folder/design_record.html to folder/design_record.pdf with `printer` (Chromium's --print-to-pdf;
/// written beside it, then renamed).
/// @throws std::runtime_error when the browser fails or writes no PDF.
void write_design_record_pdf(const std::filesystem::path& folder, const std::filesystem::path& printer);

}  // namespace orthocast::optimize
