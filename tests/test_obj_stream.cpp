// The OBJ file streamed once (issue 18): the line scanner over pieces of the text gives the same lines
// as the loader's former reader (getline, then a vector of strings; kept below as the reference), and
// the checks keep their messages and line numbers where a line is cut by the end of a 1 MiB piece and
// far into a file.
#include <catch2/catch.hpp>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include "../src/scene/text_lines.hpp"
#include "cli_support.hpp"
#include "rendeq/scene/loader.hpp"

using namespace rendeq;

namespace {

using Lines = std::vector<std::pair<int, std::vector<std::string>>>;

// The loader's reader before issue 18, verbatim but for collecting the lines: the reference.
Lines reference_lines(const std::string& text) {
  Lines out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    int first = n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    while (!line.empty() && line.back() == '\\') {
      line.pop_back();
      std::string more;
      if (!std::getline(in, more)) break;
      ++n;
      if (!more.empty() && more.back() == '\r') more.pop_back();
      line += more;
    }
    auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::vector<std::string> toks;
    std::istringstream is(line);
    for (std::string t; is >> t;) toks.push_back(t);
    out.push_back({first, toks});
  }
  return out;
}

// The scanner fed `text` in pieces of the given sizes (cycled).
Lines scanned(const std::string& text, const std::vector<std::size_t>& sizes) {
  Lines out;
  auto f = [&](int ln, const detail::Tokens& t) { out.push_back({ln, std::vector<std::string>(t.begin(), t.end())}); };
  detail::LineScanner<decltype(f)&> scan(f);
  for (std::size_t at = 0, k = 0; at < text.size(); ++k) {
    const std::size_t n = std::min(sizes[k % sizes.size()], text.size() - at);
    scan.feed(std::string_view(text).substr(at, n));
    at += n;
  }
  scan.finish();
  return out;
}

std::string load_error(const std::string& dir, const std::string& obj) {
  LoadOptions lo;
  lo.commit = false;
  const std::string scene = R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
    "shapes": [{"type": "mesh", "file": ")" + obj + "\"}]}";
  try {
    load_scene_from_string(scene, dir + "/s.json", lo);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("OBJ stream: the scanner's lines equal the former reader's, however the text is cut", "[mesh][sanitize]") {
  const std::vector<std::string> fixed = {
      "", "\n", "v 1 2 3", "v 1 2 3\n", "v 1 \\\n 2 3\n", "f 1 2 3 \\", "a\\\\\nb\n", "x \\\n\\\n\\\ny\n",
      "\r\n\r\n", "v 1\r2\t3\v4\f5\n", "# c\nv 1 # c\n#\n", "f 1//2 3/4/5\r\n\\\r\nz", "\\", "\\\n", " \n \r"};
  // Random texts over the characters that matter (a fixed seed: the same texts every run).
  std::mt19937 rng(18);
  const std::string alphabet = "v f1/ \t\r\n\\#\v\f.-x";
  std::vector<std::string> texts = fixed;
  for (int i = 0; i < 3000; ++i) {
    std::string t(std::size_t(rng() % 40), ' ');
    for (char& c : t) c = alphabet[rng() % alphabet.size()];
    texts.push_back(t);
  }
  int checked = 0;
  for (const std::string& t : texts) {
    const Lines ref = reference_lines(t);
    for (const std::vector<std::size_t>& cut : std::vector<std::vector<std::size_t>>{
             {t.size() + 1}, {1}, {2}, {3, 1, 4}, {std::size_t(1 + rng() % 7), std::size_t(1 + rng() % 7)}}) {
      INFO("text '" << t << "', first piece " << cut[0]);
      REQUIRE(scanned(t, cut) == ref);
      ++checked;
    }
  }
  CHECK(checked == 5 * int(texts.size()));
}

TEST_CASE("OBJ stream: the same messages and lines past the first piece and across a piece's end", "[mesh][badinput]") {
  testing::TempDir t("obj-stream");
  // 140,000 vertex lines of 8 bytes: 1.1 MB, more than one 1 MiB piece.
  std::string body;
  for (int i = 0; i < 140000; ++i) body += "v 0 0 0\n";
  const std::string faces = "f 1 2 3\n";
  t.write("ok.obj", body + faces);
  CHECK(load_error(t.dir.string(), "ok.obj") == "");
  // A bad line that starts 4 bytes before the end of the first piece (1 MiB) and ends after it.
  const std::size_t cut = (1u << 20) - 4;
  const int lines_before = int(cut / 8);  // 131,071 whole lines, then a 4-byte comment fills to the cut
  std::string pre = body.substr(0, std::size_t(lines_before) * 8);
  pre += std::string("#..\n").substr(0, cut - pre.size());
  REQUIRE(pre.size() == cut);
  t.write("cut.obj", pre + "v 1 2 abc\n" + body + faces);
  CHECK(load_error(t.dir.string(), "cut.obj") ==
        t.path("cut.obj") + ":" + std::to_string(lines_before + 2) + ": vertex component 'abc' is not a finite number");
  // A forward index checked against the final count, reported at its own (early) line.
  t.write("fwd.obj", "f 1 2 140001\n" + body);
  CHECK(load_error(t.dir.string(), "fwd.obj") ==
        t.path("fwd.obj") + ":1: vertex index 140001 out of range (the file has 140000)");
  // The first forward index beyond the final count, not the largest one.
  t.write("fwd2.obj", "f 1 2 140001\nf 1 2 150000\n" + body + "v 0 0 0\n");
  CHECK(load_error(t.dir.string(), "fwd2.obj") ==
        t.path("fwd2.obj") + ":2: vertex index 150000 out of range (the file has 140001)");
  // An error deep in the file, and a continued line cut by a piece's end.
  t.write("deep.obj", body + "vn 0 0 1\nf 1//1 2//1 3//2\n");
  CHECK(load_error(t.dir.string(), "deep.obj") ==
        t.path("deep.obj") + ":140002: normal index 2 out of range (the file has 1)");
  t.write("cont.obj", pre.substr(0, cut - 4) + "v 1\\\n 2 zz\n" + faces);
  CHECK(load_error(t.dir.string(), "cont.obj") ==
        t.path("cont.obj") + ":" + std::to_string(lines_before + 1) + ": vertex component 'zz' is not a finite number");
  // The OBJ's own errors come before those of the MTL files it names, as when the text was checked first.
  t.write("both.obj", "mtllib missing.mtl\nv 0 0 0\nv 0 0 nan\n" + faces);
  CHECK(load_error(t.dir.string(), "both.obj") == t.path("both.obj") + ":3: vertex component 'nan' is not a finite number");
  t.write("mtl.obj", "mtllib missing.mtl\nv 0 0 0\nv 0 0 1\nv 0 1 0\n" + faces);
  CHECK(load_error(t.dir.string(), "mtl.obj").find("mtl.obj: mtllib: material file '") != std::string::npos);
}
