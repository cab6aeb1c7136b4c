#include "cli/text_blocks.hpp"

namespace rendeq::cli {

namespace {
std::string row(const std::vector<std::string>& cells) {
  std::string r = "|";
  for (const std::string& c : cells) r += " " + c + " |";
  return r + "\n";
}
}  // namespace

std::string blocks_markdown(const std::vector<TextBlock>& blocks) {
  std::string md;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const TextBlock& b = blocks[i];
    if (i > 0) md += "\n";
    if (b.header.empty()) {
      md += b.text + "\n";
      continue;
    }
    md += row(b.header) + row(std::vector<std::string>(b.header.size(), "---"));
    for (const auto& r : b.rows) md += row(r);
  }
  return md;
}

nlohmann::json blocks_json(const std::vector<TextBlock>& blocks) {
  nlohmann::json j = nlohmann::json::array();
  for (const TextBlock& b : blocks)
    j.push_back(b.header.empty() ? nlohmann::json{{"text", b.text}} : nlohmann::json{{"header", b.header}, {"rows", b.rows}});
  return j;
}

}  // namespace rendeq::cli
