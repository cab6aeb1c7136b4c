// The BRDF contract (bsdf/list.hpp): no file of src/ or include/ outside a BRDF's own files
// (include/rendeq/bsdf/<name>*.hpp, src/bsdf/<name>*.cpp, <name> its kName) and bsdf/list.hpp names
// its C++ type or a helper type named after it (Ggx, GgxEnergy, ...) in code, or includes one of its
// headers: what the rest of rendeq needs of a BRDF it asks through the contract's hooks.
#include <catch2/catch.hpp>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>
#include "rendeq/bsdf/list.hpp"

namespace fs = std::filesystem;
using namespace rendeq;

namespace {

// The C++ name of T without its namespace, from GCC's/Clang's __PRETTY_FUNCTION__
// ("... [with T = rendeq::Ggx; ...]" or "... [T = rendeq::Ggx]").
template <class T> std::string type_name() {
  const std::string_view f = __PRETTY_FUNCTION__;
  const auto at = f.find("T = ") + 4;
  std::string_view n = f.substr(at, f.find_first_of(";]", at) - at);
  if (const auto c = n.rfind("::"); c != std::string_view::npos) n = n.substr(c + 2);
  return std::string(n);
}

struct BrdfNames {
  std::string type;  // Ggx
  std::string name;  // ggx: its files are include/rendeq/bsdf/ggx*.hpp, src/bsdf/ggx*.cpp
};
std::vector<BrdfNames> brdfs() {
  std::vector<BrdfNames> out;
  for_each_bsdf_type([&]<class T>() { out.push_back({type_name<T>(), std::string(T::kName)}); });
  return out;
}

// The text with comments and string and character literals (raw strings too) blanked out.
std::string code_only(const std::string& s) {
  std::string out = s;
  std::size_t i = 0;
  auto blank = [&](std::size_t a, std::size_t b) {
    for (std::size_t k = a; k < b && k < out.size(); ++k)
      if (out[k] != '\n') out[k] = ' ';
  };
  while (i < s.size()) {
    if (s.compare(i, 2, "//") == 0) {
      const std::size_t e = s.find('\n', i);
      blank(i, e), i = e == std::string::npos ? s.size() : e;
    } else if (s.compare(i, 2, "/*") == 0) {
      const std::size_t e = s.find("*/", i + 2);
      const std::size_t end = e == std::string::npos ? s.size() : e + 2;
      blank(i, end), i = end;
    } else if (s[i] == 'R' && i + 1 < s.size() && s[i + 1] == '"' && (i == 0 || !std::isalnum((unsigned char)s[i - 1]))) {
      const std::size_t open = s.find('(', i);
      const std::string close = ")" + s.substr(i + 2, open - i - 2) + "\"";
      const std::size_t e = s.find(close, open);
      const std::size_t end = e == std::string::npos ? s.size() : e + close.size();
      blank(i, end), i = end;
    } else if (s[i] == '"' || (s[i] == '\'' && !(i > 0 && std::isxdigit((unsigned char)s[i - 1])))) {
      const char q = s[i];  // (a ' after a digit is a digit separator)
      std::size_t k = i + 1;
      while (k < s.size() && s[k] != q && s[k] != '\n') k += s[k] == '\\' ? 2 : 1;
      blank(i, k + 1), i = k + 1;
    } else {
      ++i;
    }
  }
  return out;
}

bool owns(const BrdfNames& b, const std::string& rel) {
  const std::string h = "include/rendeq/bsdf/" + b.name, c = "src/bsdf/" + b.name;
  auto ends = [&](const char* x) { return rel.size() >= std::strlen(x) && rel.compare(rel.size() - std::strlen(x), std::string::npos, x) == 0; };
  return (rel.rfind(h, 0) == 0 && ends(".hpp")) || (rel.rfind(c, 0) == 0 && ends(".cpp"));
}

// Where the file `rel` (relative to the source tree) with text `text` names a BRDF it does not own:
// its type or a type named after it as an identifier of code, or an #include of its header.
std::vector<std::string> violations(const std::string& rel, const std::string& text) {
  std::vector<std::string> out;
  if (rel == "include/rendeq/bsdf/list.hpp") return out;
  const std::string code = code_only(text);
  for (const BrdfNames& b : brdfs()) {
    if (owns(b, rel)) continue;
    int line = 1;
    for (std::size_t i = 0; i < code.size(); ++i) {
      if (code[i] == '\n') ++line;
      if (code.compare(i, b.type.size(), b.type) != 0) continue;
      if (i > 0 && (std::isalnum((unsigned char)code[i - 1]) || code[i - 1] == '_')) continue;
      const std::size_t e = i + b.type.size();
      // The type itself or a helper type named after it (Ggx, GgxEnergy; not Ggxfoo or Ggx_x).
      if (e < code.size() && (std::islower((unsigned char)code[e]) || std::isdigit((unsigned char)code[e]) || code[e] == '_'))
        continue;
      out.push_back(rel + ":" + std::to_string(line) + ": names " + b.type);
    }
    std::istringstream lines(text);
    std::string l;
    for (int n = 1; std::getline(lines, l); ++n)
      if (l.find("#include") != std::string::npos && l.find("\"rendeq/bsdf/" + b.name) != std::string::npos)
        out.push_back(rel + ":" + std::to_string(n) + ": includes a header of " + b.type);
  }
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

}  // namespace

TEST_CASE("bsdf contract: each BRDF's type is its kName in CamelCase (its files are kName*)", "[bsdf][registry][contract]") {
  for (const BrdfNames& b : brdfs()) {
    std::string camel;
    bool up = true;
    for (char c : b.name) {
      if (c == '_') up = true;
      else camel += up ? char(std::toupper((unsigned char)c)) : c, up = false;
    }
    CHECK(camel == b.type);
    CHECK(fs::exists(fs::path(RENDEQ_SOURCE_DIR) / "include/rendeq/bsdf" / (b.name + ".hpp")));
  }
}

TEST_CASE("bsdf contract: the scan finds a BRDF's type named in code outside its files", "[bsdf][registry][contract]") {
  const std::string planted = "#include \"rendeq/bsdf/ggx.hpp\"\n// Ggx in a comment\nconst char* s = \"Ggx\";\n"
                              "if (const Ggx* g = std::get_if<Ggx>(&m.bsdf)) f(GgxEnergy::get(), Ggxy, MyGgx);\n";
  const std::vector<std::string> v = violations("src/scene/x.cpp", planted);
  REQUIRE(v.size() == 4);  // the include, two Ggx and GgxEnergy on line 4
  CHECK(v[0] == "src/scene/x.cpp:4: names Ggx");
  CHECK(v[2] == "src/scene/x.cpp:4: names Ggx");  // GgxEnergy (the helper) is reported as its BRDF
  CHECK(v[3] == "src/scene/x.cpp:1: includes a header of Ggx");
  CHECK(violations("include/rendeq/bsdf/ggx_energy.hpp", planted).empty());
  CHECK(violations("src/bsdf/ggx_energy.cpp", planted).empty());
  CHECK(violations("include/rendeq/bsdf/list.hpp", planted).empty());
  CHECK(violations("include/rendeq/bsdf/dielectric.hpp", planted).size() == 4);
  CHECK(violations("src/x.cpp", "auto s = R\"js(Mirror)js\"; int n = 1'000; // Mirror\n").empty());
  CHECK(violations("src/x.cpp", "int n = 1'000; Mirror m;\n").size() == 1);
}

TEST_CASE("bsdf contract: no file outside a BRDF's own names its type", "[bsdf][registry][contract]") {
  const fs::path root = RENDEQ_SOURCE_DIR;
  std::vector<std::string> found;
  std::size_t files = 0;
  for (const char* dir : {"src", "include"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      ++files;
      for (std::string& v : violations(fs::relative(e.path(), root).generic_string(), read_text(e.path())))
        found.push_back(std::move(v));
    }
  CHECK(files > 50);
  std::string all;
  for (const std::string& v : found) all += v + "\n";
  INFO(all);
  CHECK(found.empty());
}

TEST_CASE("bsdf contract: one BRDF each gives the local models' Phong and Blinn-Phong lobe factor", "[bsdf][registry][contract]") {
  int phong = 0, blinn = 0;
  for_each_bsdf_type([&]<class T>() {
    if constexpr (HasLocalLobe<T>) ++(T::kBlinn ? blinn : phong);
  });
  CHECK(phong == 1);
  CHECK(blinn == 1);
  CHECK(local_lobe_normalization(false, 10.0) == Approx((10.0 + 2.0) / (2.0 * M_PI)));  // (n+2)/(2pi)
}

TEST_CASE("bsdf contract: a BRDF whose flags transmit says kTransmits", "[bsdf][registry][contract]") {
  for_each_bsdf_type([&]<class T>() {
    bool any = false;
    for (const Params& p : T::test_grid()) any |= (T::from_params(p).flags() & kTransmission) != 0;
    INFO(T::kName);
    CHECK(any == transmits<T>());
  });
}
