#include "cli/report_page.hpp"
#include <Imath/half.h>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include "rendeq/io/output.hpp"

namespace rendeq::cli::report {

std::string escape(const std::string& raw) {
  const std::string s = utf8_or_escaped(raw);
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// Base64 with padding [RFC 4648, sec. 4].
std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned b0 = (unsigned char)in[i], b1 = i + 1 < in.size() ? (unsigned char)in[i + 1] : 0,
                   b2 = i + 2 < in.size() ? (unsigned char)in[i + 2] : 0;
    out += k[b0 >> 2];
    out += k[((b0 & 3) << 4) | (b1 >> 4)];
    out += i + 1 < in.size() ? k[((b1 & 15) << 2) | (b2 >> 6)] : '=';
    out += i + 2 < in.size() ? k[b2 & 63] : '=';
  }
  return out;
}

std::string half_base64(const Image& img) {
  std::string bytes;
  bytes.reserve(img.px.size() * 6);
  for (const Color& c : img.px)
    for (int ch = 0; ch < 3; ++ch) {
      const unsigned short h = Imath::half(c[ch]).bits();
      bytes += char(h & 0xff);
      bytes += char(h >> 8);
    }
  return base64(bytes);
}

std::string png_data_uri(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  if (!f) throw IoError(path + ": cannot be read");
  // The PNG signature [PNG (Third Edition), W3C 2025, sec. 5.2]: nothing else is embedded as an image.
  static const std::string kSignature = "\x89PNG\r\n\x1a\n";
  if (ss.str().compare(0, kSignature.size(), kSignature) != 0) throw IoError(path + ": is not a PNG file");
  return "data:image/png;base64," + base64(ss.str());
}

std::string script_string(const std::string& s) {
  // JSON is JavaScript; inside <script> the HTML parser ends the element at "</script" and treats "<!--"
  // specially [HTML Living Standard, sec. 4.12.1.3, "Restrictions for contents of script elements"]:
  // '<', '>' and '&' as \u escapes cannot form either.
  const std::string j = nlohmann::json(utf8_or_escaped(s)).dump();
  std::string out;
  for (char c : j) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

namespace {

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 1; i < row.size(); ++i) {  // after the leading '|'
    if (row[i] == '|') out.push_back(cur), cur.clear();
    else cur += row[i];
  }
  for (auto& c : out) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    c = b == std::string::npos ? "" : c.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

std::string markdown_tables(const std::string& md) {
  std::istringstream in(md);
  std::string line, out;
  bool in_table = false, header = false;
  while (std::getline(in, line)) {
    const bool row = !line.empty() && line[0] == '|';
    if (row && !in_table) out += "<table>", in_table = true, header = true;
    if (!row && in_table) out += "</table>\n", in_table = false;
    if (row) {
      if (line.find("---") != std::string::npos && line.find_first_not_of("|- :") == std::string::npos) continue;
      out += "<tr>";
      for (const auto& c : cells(line)) out += (header ? "<th>" : "<td>") + escape(c) + (header ? "</th>" : "</td>");
      out += "</tr>\n";
      header = false;
    } else if (!line.empty()) {
      out += "<p>" + escape(line) + "</p>\n";
    }
  }
  if (in_table) out += "</table>\n";
  return out;
}

}  // namespace rendeq::cli::report
