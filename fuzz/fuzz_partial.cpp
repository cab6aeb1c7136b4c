// libFuzzer target: the header of partial renders and checkpoints (io/partial.hpp). The input is a
// small text: "WxH" on the first line, then "rendeq:key=value" header attributes, "-NAME" to drop a channel
// "fill=N" for the limbs' value and "checksum" to add the right rendeq:checksum (partial.hpp; without
// it every input is refused at the checksum and the checks after it go unfuzzed). The harness writes that EXR (OpenEXR's own decoder is not the
// target), then reads it back and merges it with itself: any outcome but success or IoError is a bug.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "rendeq/io/output.hpp"
#include "rendeq/io/partial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  int w = 0, h = 0;
  if (!std::getline(in, line) || std::sscanf(line.c_str(), "%dx%d", &w, &h) != 2) return 0;
  if (w < 1 || h < 1 || w > 8 || h > 8) return 0;
  std::set<std::string> dropped;
  std::uint32_t fill = 0;
  bool checksum = false;
  std::map<std::string, std::string> attrs;
  Imf::Header header(w, h);
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '-') {
      dropped.insert(line.substr(1));
    } else if (line.rfind("fill=", 0) == 0) {
      fill = std::uint32_t(std::strtoul(line.c_str() + 5, nullptr, 10));
    } else if (line == "checksum") {
      checksum = true;
    } else if (auto eq = line.find('='); eq != std::string::npos && line.rfind("rendeq:", 0) == 0) {
      header.insert(line.substr(0, eq), Imf::StringAttribute(line.substr(eq + 1)));
      attrs[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  std::vector<std::uint32_t> plane(std::size_t(w) * h, fill);
  if (checksum) {
    const std::vector<const std::uint32_t*> planes(36, plane.data());
    header.insert(rendeq::kChecksumKey,
                  Imf::StringAttribute(rendeq::partial_checksum(attrs, {0, 0, w - 1, h - 1}, planes, plane.size())));
  }
  Imf::FrameBuffer fb;
  for (const char* m : {"sum.", "sum2.", "sum_odd."})
    for (const char* c : {"R", "G", "B"})
      for (int l = 0; l < 4; ++l) {
        std::string name = std::string(m) + c + "." + std::to_string(l);
        if (dropped.count(name)) continue;
        header.channels().insert(name, Imf::Channel(Imf::UINT));
        fb.insert(name, Imf::Slice(Imf::UINT, reinterpret_cast<char*>(plane.data()), 4, 4 * std::size_t(w)));
      }
  const char* path = "fuzz-partial.exr";
  try {
    Imf::OutputFile file(path, header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  } catch (const std::exception&) {
    return 0;  // the harness could not write this header: not the target
  }
  try {
    rendeq::PartialInfo info;
    rendeq::read_partial(path, info);
    rendeq::merge_partials({path}, info);
    rendeq::merge_partials({path, path}, info);  // the same range twice: must be refused
    __builtin_trap();
  } catch (const rendeq::IoError&) {
  }
  return 0;
}
