#pragma once
// The scanners of the documentation tests (tests/test_docs.cpp, tests/test_docs_citations.cpp;
// docs/testing.md, "Documentation"): repository paths, links, anchors and headings of the markdown
// pages, and the docs citations in the code. Reads the source tree only.
//
// The rule for a repository path mentioned in the text (in backticks, in a code block or bare): a
// token that starts, at a word boundary, with one of the tracked top-level directories and a '/'
// (kTopDirs), or is README.md or CMakeLists.txt, and ends at white space or one of `'"()[]|;,:=#
// (a link's #anchor is checked by the link rule below).
// It is relative to the repository root, wherever it is written. Outputs and user files (out/...,
// build/..., part-*.exr, mesh.obj) do not start with a tracked directory and are not references.
// Skipped as patterns or placeholders: a token with * { } < > $ "..." or "…", and one with a
// component whose stem is all capitals (NAME.hpp, DIR), README excepted.
// A markdown link or image, [text](target) or ![alt](target), outside code: a target that is not a
// URL is relative to the page that holds it and must exist; a #anchor must be a heading of the
// target page (GitHub's rule: lowercase, spaces to '-', punctuation other than '-' and '_' dropped,
// "-1", "-2" for repeats) or an explicit <a id="..."> in it.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace rendeq::testing::docs {

inline const fs::path kRoot = RENDEQ_SOURCE_DIR;
inline const std::vector<std::string> kTopDirs = {"docs",  "scripts",   "scenes", "tests", "include",
                                                  "src",   "reference", "fuzz",   ".ci"};
inline const std::vector<std::string> kTopFiles = {"README.md", "CMakeLists.txt"};

inline std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

inline bool is_fence(const std::string& line) { return line.rfind("```", 0) == 0; }

inline bool is_terminator(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || std::string_view("`'\"()[]|;,:=#").find(c) !=
                                                            std::string_view::npos;
}

// A token may start here: at the start of the line or after a character that cannot be part of a
// path (so "../scripts/x", "a/tests/x" and "https://x/src/y" do not yield "scripts/x", "tests/x", "src/y").
inline bool at_boundary(const std::string& s, std::size_t i) {
  if (i == 0) return true;
  const unsigned char c = static_cast<unsigned char>(s[i - 1]);
  return !(std::isalnum(c) || c == '_' || c == '.' || c == '/' || c == '-' || c == '~' || c == '$' ||
           c >= 0x80);
}

inline bool placeholder(const std::string& t) {
  if (t.find_first_of("*{}<>$") != std::string::npos) return true;
  if (t.find("...") != std::string::npos || t.find("\xE2\x80\xA6") != std::string::npos) return true;
  std::stringstream ss(t);
  for (std::string comp; std::getline(ss, comp, '/');) {
    const std::string stem = comp.substr(0, comp.find('.'));
    if (stem.size() >= 2 && stem != "README" &&
        std::all_of(stem.begin(), stem.end(), [](char c) { return std::isupper(static_cast<unsigned char>(c)) || c == '_'; }))
      return true;
  }
  return false;
}

// The repository paths a line mentions, by the rule above.
inline std::vector<std::string> repo_paths(const std::string& line) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (!at_boundary(line, i)) continue;
    bool starts = false;
    for (const auto& d : kTopDirs)
      if (line.compare(i, d.size() + 1, d + "/") == 0) starts = true;
    for (const auto& f : kTopFiles)
      if (line.compare(i, f.size(), f) == 0 && (i + f.size() == line.size() || is_terminator(line[i + f.size()]) || line[i + f.size()] == '.'))
        starts = true;
    if (!starts) continue;
    std::size_t j = i;
    while (j < line.size() && !is_terminator(line[j])) ++j;
    std::string tok = line.substr(i, j - i);
    i = j;
    if (placeholder(tok)) continue;
    while (!tok.empty() && tok.back() == '.') tok.pop_back();  // the end of a sentence
    out.push_back(tok);
  }
  return out;
}

// GitHub's anchor of a heading's text.
inline std::string slug(const std::string& heading) {
  std::string s;
  for (char ch : heading) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '_' || c >= 0x80)  // non-ASCII letters are kept
      s += static_cast<char>(std::tolower(c));
    else if (c == ' ')
      s += '-';
  }
  return s;
}

// The line with its inline code spans blanked (a [x](y) inside backticks is not a link).
inline std::string without_code_spans(const std::string& line) {
  std::string s = line;
  std::size_t i = 0;
  while ((i = s.find('`', i)) != std::string::npos) {
    std::size_t n = 1;
    while (i + n < s.size() && s[i + n] == '`') ++n;
    const std::size_t end = s.find(std::string(n, '`'), i + n);
    if (end == std::string::npos) break;
    std::fill(s.begin() + static_cast<std::ptrdiff_t>(i), s.begin() + static_cast<std::ptrdiff_t>(end + n), ' ');
    i = end + n;
  }
  return s;
}

struct Link {
  std::string target;
  int line;
};

// The targets of [text](target) and ![alt](target) outside code.
inline std::vector<Link> links(const std::vector<std::string>& lines) {
  std::vector<Link> out;
  bool fence = false;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    if (is_fence(lines[n])) fence = !fence;
    if (fence || is_fence(lines[n])) continue;
    const std::string s = without_code_spans(lines[n]);
    for (std::size_t i = 0; (i = s.find("](", i)) != std::string::npos; i += 2) {
      const std::size_t end = s.find(')', i + 2);
      if (end == std::string::npos) break;
      out.push_back({s.substr(i + 2, end - i - 2), static_cast<int>(n + 1)});
    }
  }
  return out;
}

// The anchors of a page: its headings' slugs (outside code) and explicit <a id="..."> / <a name="...">.
// Calls f(line) for every line outside fenced code.
template <class F> inline void for_each_prose_line(const std::vector<std::string>& lines, F&& f) {
  bool fence = false;
  for (const auto& line : lines) {
    if (is_fence(line)) { fence = !fence; continue; }
    if (!fence) f(line);
  }
}
// The text of a markdown heading line ("## Text"), or nullopt.
inline std::optional<std::string> heading_text(const std::string& line) {
  std::size_t h = 0;
  while (h < line.size() && line[h] == '#') ++h;
  if (h >= 1 && h <= 6 && h < line.size() && line[h] == ' ') return line.substr(h + 1);
  return std::nullopt;
}

inline std::set<std::string> anchors(const std::vector<std::string>& lines) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  for_each_prose_line(lines, [&](const std::string& line) {
    if (const auto t = heading_text(line)) {
      const std::string base = slug(*t);
      const int k = seen[base]++;
      out.insert(k == 0 ? base : base + "-" + std::to_string(k));
    }
    for (const char* attr : {"<a id=\"", "<a name=\""}) {
      for (std::size_t i = 0; (i = line.find(attr, i)) != std::string::npos;) {
        i += std::string(attr).size();
        const std::size_t end = line.find('"', i);
        if (end == std::string::npos) break;
        out.insert(line.substr(i, end - i));
      }
    }
  });
  return out;
}

inline std::vector<fs::path> doc_files() {
  std::vector<fs::path> files = {kRoot / "README.md"};
  std::vector<fs::path> pages;
  for (const auto& e : fs::directory_iterator(kRoot / "docs"))
    if (e.is_regular_file() && e.path().extension() == ".md") pages.push_back(e.path());
  std::sort(pages.begin(), pages.end());
  files.insert(files.end(), pages.begin(), pages.end());
  return files;
}

inline std::string rel(const fs::path& p) { return p.lexically_relative(kRoot).generic_string(); }

inline bool is_url(const std::string& t) {
  return t.rfind("http://", 0) == 0 || t.rfind("https://", 0) == 0 || t.rfind("mailto:", 0) == 0;
}

// Every broken reference and link of a page, as "FILE:LINE: problem".
inline std::vector<std::string> problems_of(const fs::path& file, const std::vector<std::string>& lines, int& checked) {
  std::vector<std::string> problems;
  const std::string name = rel(file);
  for (std::size_t n = 0; n < lines.size(); ++n)
    for (const auto& p : repo_paths(lines[n])) {
      ++checked;
      if (!fs::exists(kRoot / p))
        problems.push_back(name + ":" + std::to_string(n + 1) + ": '" + p + "' does not exist in the repository");
    }
  for (const auto& l : links(lines)) {
    if (is_url(l.target)) continue;
    ++checked;
    const std::size_t hash = l.target.find('#');
    const std::string path = l.target.substr(0, hash);
    const std::string anchor = hash == std::string::npos ? "" : l.target.substr(hash + 1);
    const fs::path target = path.empty() ? file : (file.parent_path() / path).lexically_normal();
    const std::string where = name + ":" + std::to_string(l.line) + ": link '" + l.target + "': ";
    if (!fs::exists(target)) {
      problems.push_back(where + rel(target) + " does not exist");
      continue;
    }
    if (anchor.empty()) continue;
    if (target.extension() != ".md") {
      problems.push_back(where + "an anchor into a file that is not a markdown page");
      continue;
    }
    const auto a = anchors(path.empty() ? lines : read_lines(target));
    if (!a.count(anchor)) problems.push_back(where + "no heading or <a id> '" + anchor + "' in " + rel(target));
  }
  return problems;
}


// Citations of the docs in comments and help texts: `docs/<page>.md, "<Section>"`, more sections
// following as `, "<Other>"` or ` and "<Other>"` (in a C++ string literal the quotes are `\"`). The
// page must exist and each section must be one of its headings: a markdown heading outside code, or
// a run-in heading, the bold text that opens a paragraph or list item (`**Stats JSON.** ...`,
// `- <a id="x"></a>**Stopping a render.**`) without its final '.' or ':'. A citation may go on to the
// next comment line. The README is the front page only: a citation of it (its name, then a quoted
// section) is an error.
inline std::set<std::string> headings(const std::vector<std::string>& lines) {
  std::set<std::string> out;
  for_each_prose_line(lines, [&](const std::string& line) {
    if (const auto t = heading_text(line)) out.insert(*t);
    std::string s = line.rfind("- ", 0) == 0 ? line.substr(2) : line;
    if (s.rfind("<a id=\"", 0) == 0 && s.find("</a>") != std::string::npos) s = s.substr(s.find("</a>") + 4);
    if (s.rfind("**", 0) != 0) return;
    const std::size_t end = s.find("**", 2);
    if (end == std::string::npos) return;
    std::string t = s.substr(2, end - 2);
    if (!t.empty() && (t.back() == '.' || t.back() == ':')) t.pop_back();
    out.insert(t);
  });
  return out;
}

struct Citation {
  std::size_t pos;  // where `docs/` starts
  std::string page;
  std::vector<std::string> sections;
  std::string problem;  // not empty: a malformed citation
};

// The quoted text at s[i] ("X" or \"X\"), i moved past it; false if no quote starts there.
inline bool quoted(const std::string& s, std::size_t& i, std::string& text, bool& unclosed) {
  const std::string q = s.compare(i, 2, "\\\"") == 0 ? "\\\"" : "\"";
  if (s.compare(i, q.size(), q) != 0) return false;
  const std::size_t e = s.find(q, i + q.size());
  unclosed = e == std::string::npos;
  if (!unclosed) text = s.substr(i + q.size(), e - i - q.size()), i = e + q.size();
  return true;
}

// The citations in a text (a `docs/<page>.md,` followed by no quote mentions the page, it cites no section).
inline std::vector<Citation> citations(const std::string& line) {
  static const std::regex start(R"(docs/([A-Za-z0-9_-]+)\.md,)");
  std::vector<Citation> out;
  for (auto it = std::sregex_iterator(line.begin(), line.end(), start); it != std::sregex_iterator(); ++it) {
    Citation c{static_cast<std::size_t>(it->position()), (*it)[1].str(), {}, ""};
    std::size_t i = static_cast<std::size_t>(it->position() + it->length());
    for (std::string sep = " "; c.problem.empty() && line.compare(i, sep.size(), sep) == 0;
         sep = line.compare(i, 2, ", ") == 0 ? ", " : " and ") {
      std::size_t j = i + sep.size();
      std::string sec;
      bool unclosed = false;
      if (!quoted(line, j, sec, unclosed)) break;
      if (unclosed) c.problem = "the section's quote is not closed";
      else c.sections.push_back(sec), i = j;
    }
    if (!c.problem.empty() || !c.sections.empty()) out.push_back(c);
  }
  return out;
}

inline bool cites_readme(const std::string& line) {
  static const std::regex readme(R"(README([,;]\s*|\s+)\\?"|\(README[;,)]|README,\s*$)");
  return std::regex_search(line, readme);
}

// The source files that may cite the docs: src/, include/, tests/, scripts/, fuzz/, CMakeLists.txt.
inline std::vector<fs::path> source_files() {
  std::vector<fs::path> out = {kRoot / "CMakeLists.txt"};
  const std::set<std::string> ext = {".cpp", ".hpp", ".h", ".py", ".sh", ".txt", ".cmake"};
  for (const char* d : {"src", "include", "tests", "scripts", "fuzz"})
    for (const auto& e : fs::recursive_directory_iterator(kRoot / d))
      if (e.is_regular_file() && ext.count(e.path().extension().string())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// A line with its comment leader (white space, then //, # or *) removed.
inline std::string comment_text(const std::string& line) {
  static const std::regex leader(R"(^\s*(//+|#+|\*+)?\s*)");
  return std::regex_replace(line, leader, "", std::regex_constants::format_first_only);
}

// Every bad citation of the docs and every citation of the README in `lines`, as "FILE:LINE: problem".
inline std::vector<std::string> citation_problems(const std::string& name, const std::vector<std::string>& lines,
                                           int& checked) {
  static const std::regex mention(R"(docs/([A-Za-z0-9_-]+)\.md)");
  std::vector<std::string> problems;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::string& line = lines[n];
    const std::string where = name + ":" + std::to_string(n + 1) + ": ";
    if (cites_readme(line)) problems.push_back(where + "cites the README; cite the docs page that holds the section");
    for (auto it = std::sregex_iterator(line.begin(), line.end(), mention); it != std::sregex_iterator(); ++it)
      if (!fs::exists(kRoot / "docs" / ((*it)[1].str() + ".md")))
        problems.push_back(where + "docs/" + (*it)[1].str() + ".md does not exist");
    // A citation that starts on this line, read on into the next one.
    const std::string text = n + 1 < lines.size() ? line + " " + comment_text(lines[n + 1]) : line;
    for (const auto& c : citations(text)) {
      if (c.pos >= line.size()) continue;  // the next line's
      if (!c.problem.empty()) {
        problems.push_back(where + "citation of docs/" + c.page + ".md: " + c.problem);
        continue;
      }
      const fs::path page = kRoot / "docs" / (c.page + ".md");
      if (!fs::exists(page)) continue;  // said above
      const auto h = headings(read_lines(page));
      for (const auto& s : c.sections) {
        ++checked;
        if (!h.count(s)) problems.push_back(where + "docs/" + c.page + ".md has no heading \"" + s + "\"");
      }
    }
  }
  return problems;
}

}  // namespace rendeq::testing::docs
