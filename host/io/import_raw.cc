// `vrc import raw` and the two small headers that point at raw files:
// Voreen's .vvd (XML) and the Inviwo / Voreen .dat (text).
#include <cctype>
#include <cstring>
#include <filesystem>

#include "host/core/error.h"
#include "host/io/import_util.h"
#include "host/io/importers.h"

namespace vrc::host {

using namespace import_util;

Volume ImportRaw(const std::string& path, const RawOptions& o) {
  const uint64_t count =
      Volume::CheckedVoxelCount(o.dims[0], o.dims[1], o.dims[2], path);
  if (o.bits != 0) Volume::CheckBits(o.bits, path);
  const uint64_t size = FileSize(path);
  const uint64_t need = count * static_cast<uint64_t>(SampleBytes(o.type));
  if (o.header_bytes > size || size - o.header_bytes != need) {
    throw FileError(
        path, "size", std::to_string(size) + " bytes",
        std::string(o.header_bytes + need > size ? "truncated: " : "") +
            "header " + std::to_string(o.header_bytes) + " + dims " +
            std::to_string(o.dims[0]) + "," + std::to_string(o.dims[1]) + "," +
            std::to_string(o.dims[2]) + " of " + SampleTypeName(o.type) +
            " need " + std::to_string(o.header_bytes + need) +
            (o.header_bytes + need > size ? "" : ": the dims do not match the file"));
  }
  SampleLayout layout;
  layout.dims = o.dims;
  layout.type = o.type;
  layout.big_endian = o.big_endian;
  layout.zyx = o.zyx;
  layout.bits = o.bits;
  return DecodeSamples(
      layout, [&] { return OpenFileStream(path, o.header_bytes); }, path);
}

namespace {

// The value of attribute `name` in an XML start tag `tag`, or "".
// (A scan, not std::regex: libstdc++'s recursion overflows on long input.)
std::string Attribute(const std::string& tag, const std::string& name) {
  size_t at = 0;
  while ((at = tag.find(name, at)) != std::string::npos) {
    const size_t start = at;
    at += name.size();
    if (start == 0 || !std::isspace(static_cast<unsigned char>(tag[start - 1]))) continue;
    size_t i = at;
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || tag[i] != '"') continue;
    const size_t end = tag.find('"', i + 1);
    if (end == std::string::npos) return "";
    return tag.substr(i + 1, end - i - 1);
  }
  return "";
}

// The first start tag <name ...> in `xml`, or "".
std::string Tag(const std::string& xml, const std::string& name) {
  const size_t at = xml.find("<" + name);
  if (at == std::string::npos) return "";
  const size_t end = xml.find('>', at);
  if (end == std::string::npos) return "";
  return xml.substr(at, end - at + 1);
}

SampleType VoreenType(const std::string& path, const std::string& field,
                      const std::string& s) {
  const std::string t = Lower(s);
  if (t == "uint8" || t == "uchar" || t == "unsigned char") return SampleType::kU8;
  if (t == "int8" || t == "char") return SampleType::kI8;
  if (t == "uint16" || t == "ushort" || t == "unsigned short") return SampleType::kU16;
  if (t == "int16" || t == "short") return SampleType::kI16;
  if (t == "float" || t == "float32") return SampleType::kF32;
  if (t == "double" || t == "float64") return SampleType::kF64;
  throw FileError(path, field, Quote(s),
                  "unsupported (8- and 16-bit integers, float, double)");
}

uint64_t Dim(const std::string& path, const std::string& field,
             const std::string& s) {
  uint64_t v;
  if (!ParseUint(s, &v)) throw FileError(path, field, Quote(s), "not a whole number");
  return v;
}

}  // namespace

Volume ImportVvd(const std::string& path, int bits) {
  std::string xml = ReadPrefix(path, kMaxHeaderBytes + 1);
  if (xml.size() > kMaxHeaderBytes) {
    throw FileError(path, "header", "", "longer than 1 MiB");
  }
  if (xml.find("<VoreenData") == std::string::npos) {
    throw FileError(path, "VoreenData", "", "not a Voreen .vvd file");
  }
  const std::string raw = Tag(xml, "RawData");
  if (raw.empty()) throw FileError(path, "RawData", "", "missing");
  const std::string file = Attribute(raw, "filename");
  if (file.empty()) throw FileError(path, "RawData filename", "", "missing");
  SampleLayout layout;
  layout.type = VoreenType(path, "RawData format", Attribute(raw, "format"));
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    layout.dims[a] = Dim(path, std::string("RawData ") + axes[a], Attribute(raw, axes[a]));
  }
  // Spacing: <MetaItem name="Spacing" ...><value x= y= z= />
  const size_t sp = xml.find("name=\"Spacing\"");
  if (sp != std::string::npos) {
    const std::string value = Tag(xml.substr(sp), "value");
    float s[3];
    if (!ParseSpacing({Attribute(value, "x"), Attribute(value, "y"),
                       Attribute(value, "z")},
                      s)) {
      throw FileError(path, "Spacing", Quote(value),
                      "expected x, y and z as positive finite numbers (at most 1e30)");
    }
    layout.spacing = {s[0], s[1], s[2]};
  }
  layout.bits = bits;
  const std::string data = Beside(path, file);
  return DecodeSamples(layout, [&] { return OpenFileStream(data, 0); }, data);
}

Volume ImportDat(const std::string& path, int bits) {
  const std::string text = ReadPrefix(path, kMaxHeaderBytes + 1);
  if (text.size() > kMaxHeaderBytes) {
    throw FileError(path, "header", "", "longer than 1 MiB");
  }
  SampleLayout layout;
  layout.bits = bits;
  std::string file, format;
  bool have_dims = false;
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = Trim(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) {
      throw FileError(path, "line " + std::to_string(line_no), Quote(line),
                      "expected \"Key: value\"");
    }
    const std::string key = Lower(Trim(line.substr(0, colon)));
    const std::string value = Trim(line.substr(colon + 1));
    if (key == "objectfilename" || key == "rawfile") {
      file = value;
    } else if (key == "resolution" || key == "dimension" || key == "dimensions") {
      const auto w = SplitWords(value);
      if (w.size() != 3) throw FileError(path, key, Quote(value), "expected three sizes");
      for (int a = 0; a < 3; ++a) layout.dims[a] = Dim(path, key, w[a]);
      have_dims = true;
    } else if (key == "format") {
      format = value;
    } else if (key == "slicethickness" || key == "spacing") {
      float s[3];
      if (!ParseSpacing(SplitWords(value), s)) {
        throw FileError(path, key, Quote(value), "expected three positive numbers");
      }
      layout.spacing = {s[0], s[1], s[2]};
    } else if (key == "byteorder") {
      const std::string o = Lower(value);
      if (o == "bigendian" || o == "big") {
        layout.big_endian = true;
      } else if (o != "littleendian" && o != "little") {
        throw FileError(path, key, Quote(value), "expected LittleEndian or BigEndian");
      }
    }
  }
  if (file.empty()) throw FileError(path, "ObjectFileName", "", "missing");
  if (!have_dims) throw FileError(path, "Resolution", "", "missing");
  if (format.empty()) throw FileError(path, "Format", "", "missing");
  layout.type = VoreenType(path, "Format", format);
  const std::string data = Beside(path, file);
  return DecodeSamples(layout, [&] { return OpenFileStream(data, 0); }, data);
}

}  // namespace vrc::host
