#include "cli/report_page.hpp"
#include <Imath/half.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include "rendeq/io/output.hpp"
#include "rendeq/app/stats.hpp"

namespace rendeq::cli {
extern const char* const kReportTemplate;  // report_template.html, compiled in (embed_text.cmake)
}

namespace rendeq::cli::report {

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

std::string script_json(nlohmann::json j) {
  make_utf8(j);  // file names are bytes
  // JSON is JavaScript; inside <script> the HTML parser ends the element at "</script" and treats "<!--"
  // specially [HTML Living Standard, sec. 4.12.1.3, "Restrictions for contents of script elements"]:
  // '<', '>' and '&' as \u escapes cannot form either (outside strings JSON has none of them).
  const std::string dump = j.dump();
  std::string out;
  for (char c : dump) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

std::string page(const nlohmann::json& data) {
  static const std::string kPlaceholder = "/*REPORT_DATA*/null";
  std::string p = kReportTemplate;
  const std::size_t at = p.find(kPlaceholder);
  if (at == std::string::npos) throw std::logic_error("report_template.html has no " + kPlaceholder);
  return p.replace(at, kPlaceholder.size(), script_json(data));
}

}  // namespace rendeq::cli::report
