#pragma once
// The paragraphs and tables of ladder.md and convergence.md, kept as data so that the markdown and
// the JSON beside it (ladder.json, summary.json's "blocks") are one text; `rendeq report` reads the JSON
// (docs/report.md, "What the page shows").
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rendeq::cli {

// A paragraph (`text`, one line) or a pipe table (`header` and `rows`, cells as written).
struct TextBlock {
  std::string text;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// The blocks one after another, separated by an empty line; a table as "| a | b |" rows under a
// "| --- | --- |" rule.
std::string blocks_markdown(const std::vector<TextBlock>& blocks);
// [{"text": "..."} or {"header": [...], "rows": [[...], ...]}], in order.
nlohmann::json blocks_json(const std::vector<TextBlock>& blocks);

}  // namespace rendeq::cli
