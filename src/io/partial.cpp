#include "rendeq/io/partial.hpp"
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <algorithm>
#include <charconv>
#include <map>
#include "rendeq/io/output.hpp"
#include "exr_stream.hpp"
#include "partial_check.hpp"
#include "rendeq/input/input.hpp"

namespace rendeq {

namespace {
// 3 sums (values, squares, values of the odd samples) x 3 channels x 4 little-endian 32-bit limbs
// of the 128-bit sums.
constexpr int kMoments = 3;
constexpr int kPlanes = kMoments * 3 * 4;
std::string limb_name(int moment, int c, int limb) {
  static const char* m[kMoments] = {"sum.", "sum2.", "sum_odd."};
  static const char* ch[3] = {"R", "G", "B"};
  return std::string(m[moment]) + ch[c] + "." + std::to_string(limb);
}
// A header number: decimal digits only, no sign or overflow.
std::uint64_t header_u64(const std::string& path, const char* key, const std::string& v) {
  std::uint64_t x = 0;
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    throw IoError(path + ": header attribute '" + key + "' is not a non-negative integer ('" + v + "')");
  return x;
}
}  // namespace

void write_partial(const std::string& path, const Film& film, const PartialInfo& info,
                   const std::map<std::string, std::string>& extra) {
  const int w = film.width(), h = film.height();
  // Limbs as planes of uint32, one per channel.
  std::vector<std::vector<std::uint32_t>> planes(kPlanes, std::vector<std::uint32_t>(film.size()));
  for (std::size_t i = 0; i < film.size(); ++i) {
    const PixelSums& p = film.sums(i);
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < 4; ++l) {
        planes[(0 * 3 + c) * 4 + l][i] = std::uint32_t(p.s[c] >> (32 * l));
        planes[(1 * 3 + c) * 4 + l][i] = std::uint32_t(p.s2[c] >> (32 * l));
        planes[(2 * 3 + c) * 4 + l][i] = std::uint32_t(p.odd[c] >> (32 * l));
      }
  }
  std::map<std::string, std::string> attrs{{"rendeq:partial", "1"},
                                           {"rendeq:samples_begin", std::to_string(info.begin)},
                                           {"rendeq:samples_end", std::to_string(info.end)},
                                           {"rendeq:key", info.key},
                                           {"rendeq:seed", std::to_string(info.seed)},
                                           {"rendeq:sampler", info.sampler},
                                           {"rendeq:scene", info.scene}};
  if (!info.build.empty()) attrs["rendeq:build"] = info.build;
  for (auto& [k, v] : extra) attrs[k] = v;
  std::vector<const std::uint32_t*> words;
  for (const auto& pl : planes) words.push_back(pl.data());
  attrs[kChecksumKey] = partial_checksum(attrs, {0, 0, w - 1, h - 1}, words, film.size());
  write_exr_stream(path, [&](Imf::OStream& os) {
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (auto& [k, v] : attrs) header.insert(k, Imf::StringAttribute(v));
    Imf::FrameBuffer fb;
    for (int m = 0; m < kMoments; ++m)
      for (int c = 0; c < 3; ++c)
        for (int l = 0; l < 4; ++l) {
          std::string name = limb_name(m, c, l);
          header.channels().insert(name, Imf::Channel(Imf::UINT));
          auto* base = reinterpret_cast<char*>(planes[(m * 3 + c) * 4 + l].data());
          fb.insert(name, Imf::Slice(Imf::UINT, base, sizeof(std::uint32_t), sizeof(std::uint32_t) * std::size_t(w)));
        }
    Imf::OutputFile file(os, header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  });
}

namespace {
// The window of a partial: from (0, 0), the display window, at most 65536 per side and 2^28 pixels
// (a flipped bit in dataWindow is refused here, before any allocation).
void check_window(const std::string& path, const Imf::Header& hd) {
  const Imath::Box2i dw = hd.dataWindow(), disp = hd.displayWindow();
  const long long w = (long long)dw.max.x - dw.min.x + 1, h = (long long)dw.max.y - dw.min.y + 1;
  if (dw.min.x != 0 || dw.min.y != 0 || dw != disp || w < 1 || h < 1 || w > 65536 || h > 65536 || w * h > (1ll << 28))
    throw IoError(path + ": its data window (" + std::to_string(dw.min.x) + ", " + std::to_string(dw.min.y) + ") - (" +
                  std::to_string(dw.max.x) + ", " + std::to_string(dw.max.y) + ") is not its display window (" +
                  std::to_string(disp.min.x) + ", " + std::to_string(disp.min.y) + ") - (" + std::to_string(disp.max.x) +
                  ", " + std::to_string(disp.max.y) +
                  ") from (0, 0), or is too big: the file is damaged or was edited");
}

// The rendeq: string attributes of the header, the checksum's input.
std::map<std::string, std::string> rendeq_attributes(const Imf::Header& hd) {
  std::map<std::string, std::string> attrs;
  for (auto it = hd.begin(); it != hd.end(); ++it)
    if (std::string(it.name()).rfind("rendeq:", 0) == 0)
      if (auto* a = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) attrs[it.name()] = a->value();
  return attrs;
}

PartialInfo header_info(const std::string& path, const std::map<std::string, std::string>& attrs) {
  auto attr = [&](const char* k) -> std::string {
    auto it = attrs.find(k);
    if (it == attrs.end()) throw IoError(path + ": not a rendeq partial render (no '" + k + "' attribute)");
    return it->second;
  };
  if (attr("rendeq:partial") != "1") throw IoError(path + ": not a rendeq partial render");
  PartialInfo info;
  info.begin = header_u64(path, "rendeq:samples_begin", attr("rendeq:samples_begin"));
  info.end = header_u64(path, "rendeq:samples_end", attr("rendeq:samples_end"));
  info.key = attr("rendeq:key");
  info.seed = header_u64(path, "rendeq:seed", attr("rendeq:seed"));
  info.scene = attr("rendeq:scene");
  info.sampler = attr("rendeq:sampler");
  info.build = attrs.count("rendeq:build") ? attrs.at("rendeq:build") : "";
  if (!attrs.count(kChecksumKey))
    throw IoError(path + ": has no " + kChecksumKey + " (written by an older rendeq, or edited): it cannot be checked");
  if (info.end <= info.begin || info.end > (1ull << 24))
    throw IoError(path + ": its sample range [" + std::to_string(info.begin) + ", " + std::to_string(info.end) +
                  ") is empty or beyond 2^24");
  return info;
}

Film read_sums(const std::string& path, Imf::InputFile& file, const std::map<std::string, std::string>& attrs) {
  const Imf::Header& hd = file.header();
  const Imath::Box2i dw = hd.dataWindow();
  const int w = dw.max.x + 1, h = dw.max.y + 1;
  Film film(w, h);
  std::vector<std::vector<std::uint32_t>> planes(kPlanes, std::vector<std::uint32_t>(film.size()));
  Imf::FrameBuffer fb;
  for (int m = 0; m < kMoments; ++m)
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < 4; ++l) {
        std::string name = limb_name(m, c, l);
        if (!hd.channels().findChannel(name)) throw IoError(path + ": missing channel '" + name + "'");
        char* base = reinterpret_cast<char*>(planes[(m * 3 + c) * 4 + l].data());
        fb.insert(name, Imf::Slice(Imf::UINT, base, sizeof(std::uint32_t), sizeof(std::uint32_t) * std::size_t(w)));
      }
  file.setFrameBuffer(fb);
  file.readPixels(0, dw.max.y);
  std::vector<const std::uint32_t*> words;
  for (const auto& pl : planes) words.push_back(pl.data());
  if (partial_checksum(attrs, {0, 0, w - 1, h - 1}, words, film.size()) != attrs.at(kChecksumKey))
    throw IoError(path + ": its checksum does not match its header and sums: the file is damaged or was edited");
  for (std::size_t i = 0; i < film.size(); ++i) {
    PixelSums& p = film.sums(i);
    for (int c = 0; c < 3; ++c) {
      p.s[c] = p.s2[c] = p.odd[c] = 0;
      for (int l = 0; l < 4; ++l) {
        p.s[c] |= u128(planes[(0 * 3 + c) * 4 + l][i]) << (32 * l);
        p.s2[c] |= u128(planes[(1 * 3 + c) * 4 + l][i]) << (32 * l);
        p.odd[c] |= u128(planes[(2 * 3 + c) * 4 + l][i]) << (32 * l);
      }
    }
  }
  return film;
}
}  // namespace

Film read_partial(const std::string& path, PartialInfo& info) {
  try {
    check_input_file(path);  // a FIFO blocked Imf::InputFile's open() forever
  } catch (const InputFileError& e) {
    throw IoError(path + ": cannot open the partial render: it " + e.what());
  }
  try {
    Imf::InputFile file(path.c_str());
    const auto attrs = rendeq_attributes(file.header());
    info = header_info(path, attrs);
    check_window(path, file.header());
    Film film = read_sums(path, file, attrs);
    check_partial_sums(path, film, info.begin, info.end);
    info.width = film.width();
    info.height = film.height();
    return film;
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError(path + ": cannot read partial render (" + e.what() + ")");
  }
}

std::string partial_kind(const std::string& path) noexcept {
  try {
    Imf::InputFile file(path.c_str());
    const auto attrs = rendeq_attributes(file.header());
    if (!attrs.count("rendeq:partial")) return "";
    return attrs.count("rendeq:checkpoint") ? "checkpoint" : "partial";
  } catch (...) {
    return "";
  }
}

Film merge_partials(const std::vector<std::string>& paths, PartialInfo& merged) {
  if (paths.empty()) throw IoError("merge: no partial renders given");
  struct Part {
    std::string path;
    PartialInfo info;
    Film film;
  };
  std::vector<Part> parts;
  for (const auto& p : paths) {
    Part part{p, {}, {}};
    part.film = read_partial(p, part.info);
    parts.push_back(std::move(part));
  }
  const Part& first = parts[0];
  for (const Part& p : parts) {
    if (p.info.key != first.info.key)
      throw IoError("merge: " + p.path + " was rendered from a different scene or with different settings than " +
                    first.path);
    if (p.info.sampler != first.info.sampler)
      throw IoError("merge: " + p.path + " was rendered with the " + p.info.sampler + " sampler, " + first.path +
                    " with the " + first.info.sampler + " sampler");
    if (p.info.build != first.info.build || p.info.build.empty())
      throw IoError("merge: " + p.path + " was written by " +
                    (p.info.build.empty() ? std::string("a rendeq that records no build") : "build " + p.info.build) +
                    (p.path == first.path ? std::string() : ", " + first.path + " by build " + first.info.build) +
                    ": parts must come from one build of rendeq (the same executable), their samples could differ");
    if (p.info.seed != first.info.seed)
      throw IoError("merge: " + p.path + " has seed " + std::to_string(p.info.seed) + ", " + first.path + " seed " +
                    std::to_string(first.info.seed));
    if (p.film.width() != first.film.width() || p.film.height() != first.film.height())
      throw IoError("merge: " + p.path + " differs in size from " + first.path);
  }
  std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.info.begin < b.info.begin; });
  std::uint64_t next = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PartialInfo& in = parts[i].info;
    if (in.begin > next)
      throw IoError("merge: samples [" + std::to_string(next) + ", " + std::to_string(in.begin) +
                    ") are missing (a gap before " + parts[i].path + ")");
    if (in.begin < next)
      throw IoError("merge: " + parts[i].path + " overlaps " + parts[i - 1].path + " (samples [" +
                    std::to_string(in.begin) + ", " + std::to_string(next) + ") twice)");
    next = in.end;
  }
  Film sum(first.film.width(), first.film.height());
  for (const Part& p : parts) sum.add_sums(p.film);
  merged = first.info;
  merged.begin = 0;
  merged.end = next;
  return sum;
}

}  // namespace rendeq
