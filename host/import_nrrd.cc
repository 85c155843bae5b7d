// NRRD (teem's "nearly raw raster data"): .nrrd with attached or detached
// data and .nhdr headers; raw and gzip encodings; three dimensions.
#include <cmath>
#include <map>

#include "host/error.h"
#include "host/import_util.h"
#include "host/importers.h"

namespace vrc::host {

using namespace import_util;

namespace {

SampleType NrrdType(const std::string& path, const std::string& s) {
  const std::string t = Lower(s);
  if (t == "uchar" || t == "unsigned char" || t == "uint8" || t == "uint8_t") {
    return SampleType::kU8;
  }
  if (t == "signed char" || t == "int8" || t == "int8_t") return SampleType::kI8;
  if (t == "ushort" || t == "unsigned short" || t == "unsigned short int" ||
      t == "uint16" || t == "uint16_t") {
    return SampleType::kU16;
  }
  if (t == "short" || t == "short int" || t == "signed short" ||
      t == "signed short int" || t == "int16" || t == "int16_t") {
    return SampleType::kI16;
  }
  if (t == "float") return SampleType::kF32;
  if (t == "double") return SampleType::kF64;
  throw FileError(path, "type", Quote(s),
                  "unsupported (8- and 16-bit integers, float, double)");
}

// The norm of "(a,b,c)" or 0 if it is not one (or "none").
double VectorNorm(const std::string& s) {
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return 0;
  const std::string inner = s.substr(1, s.size() - 2);
  double sum = 0;
  int n = 0;
  size_t pos = 0;
  while (pos <= inner.size()) {
    size_t comma = inner.find(',', pos);
    if (comma == std::string::npos) comma = inner.size();
    double v;
    if (!ParseDouble(inner.substr(pos, comma - pos), &v) || !std::isfinite(v)) {
      return 0;
    }
    sum += v * v;
    ++n;
    pos = comma + 1;
  }
  return n == 3 ? std::sqrt(sum) : 0;
}

}  // namespace

Volume ImportNrrd(const std::string& path, int bits) {
  const std::string text = ReadPrefix(path, kMaxHeaderBytes + 1);
  if (text.compare(0, 4, "NRRD") != 0) {
    throw FileError(path, "magic", Quote(text.substr(0, 8)), "not a NRRD file");
  }
  std::map<std::string, std::string> fields;
  size_t pos = 0;
  bool blank = false;  // a blank line ends the header: attached data follows
  int line_no = 0;
  while (true) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      if (text.size() > kMaxHeaderBytes) {
        throw FileError(path, "header", "", "no end within 1 MiB");
      }
      if (pos >= text.size()) break;
      end = text.size();  // a last line without its newline
    }
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (++line_no == 1) {
      const std::string magic = Trim(line);
      if (magic.size() != 8 || magic.compare(0, 7, "NRRD000") != 0 ||
          magic[7] < '1' || magic[7] > '5') {
        throw FileError(path, "magic", Quote(magic), "not NRRD0001 .. NRRD0005");
      }
      continue;
    }
    if (line.empty()) {
      blank = true;
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos &&
        line.find(": ") > line.find(":=")) {
      continue;  // key/value pair: ignored
    }
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) {
      throw FileError(path, "line " + std::to_string(line_no), Quote(line),
                      "expected \"field: value\"");
    }
    fields[Lower(Trim(line.substr(0, colon)))] = Trim(line.substr(colon + 2));
  }
  if (!blank && text.size() > kMaxHeaderBytes) {
    throw FileError(path, "header", "", "no end within 1 MiB");
  }
  const size_t data_offset = pos;

  auto field = [&](const std::string& name) -> const std::string* {
    auto it = fields.find(name);
    return it == fields.end() ? nullptr : &it->second;
  };
  auto required = [&](const std::string& name) -> const std::string& {
    const std::string* v = field(name);
    if (!v) throw FileError(path, name, "", "missing");
    return *v;
  };

  const std::string& dimension = required("dimension");
  uint64_t dim;
  if (!ParseUint(dimension, &dim) || dim != 3) {
    throw FileError(path, "dimension", Quote(dimension), "only 3 is supported");
  }
  SampleLayout layout;
  layout.bits = bits;
  layout.type = NrrdType(path, required("type"));
  const std::string& sizes = required("sizes");
  const auto words = SplitWords(sizes);
  if (words.size() != 3) {
    throw FileError(path, "sizes", Quote(sizes), "expected three sizes");
  }
  for (int a = 0; a < 3; ++a) {
    if (!ParseUint(words[a], &layout.dims[a])) {
      throw FileError(path, "sizes", Quote(sizes), "not whole numbers");
    }
  }
  Volume::CheckedVoxelCount(layout.dims[0], layout.dims[1], layout.dims[2],
                            path + ": sizes");

  const std::string encoding = Lower(required("encoding"));
  if (encoding == "gzip" || encoding == "gz") {
    layout.compressed = true;
  } else if (encoding != "raw") {
    throw FileError(path, "encoding", Quote(encoding),
                    "unsupported (raw, gzip)");
  }
  if (SampleBytes(layout.type) > 1) {
    const std::string* endian = field("endian");
    if (!endian) throw FileError(path, "endian", "", "missing (needed for multi-byte types)");
    if (Lower(*endian) == "big") {
      layout.big_endian = true;
    } else if (Lower(*endian) != "little") {
      throw FileError(path, "endian", Quote(*endian), "expected little or big");
    }
  }
  if (const std::string* s = field("spacings")) {
    float sp[3];
    if (ParseSpacing(SplitWords(*s), sp)) layout.spacing = {sp[0], sp[1], sp[2]};
  } else if (const std::string* d = field("space directions")) {
    const auto v = SplitWords(*d);
    if (v.size() == 3) {
      for (int a = 0; a < 3; ++a) {
        const double n = VectorNorm(v[a]);
        if (n > 0 && n < 1e30) layout.spacing[a] = static_cast<float>(n);
      }
    }
  }

  int64_t line_skip = 0, byte_skip = 0;
  if (const std::string* s = field("line skip")) {
    if (!ParseInt(*s, &line_skip) || line_skip < 0) {
      throw FileError(path, "line skip", Quote(*s), "must be a whole number >= 0");
    }
  }
  if (const std::string* s = field("byte skip")) {
    if (!ParseInt(*s, &byte_skip) || byte_skip < -1) {
      throw FileError(path, "byte skip", Quote(*s), "must be a whole number >= -1");
    }
    if (byte_skip == -1 && layout.compressed) {
      throw FileError(path, "byte skip", "-1", "only allowed with raw encoding");
    }
  }

  const std::string* datafile = field("data file");
  if (!datafile) datafile = field("datafile");
  std::string data_path = path;
  uint64_t offset = data_offset;
  if (datafile) {
    const auto w = SplitWords(*datafile);
    if (w.size() != 1 || w[0] == "LIST" || datafile->find('%') != std::string::npos) {
      throw FileError(path, "data file", Quote(*datafile),
                      "only a single data file is supported");
    }
    data_path = Beside(path, w[0]);
    offset = 0;
  } else if (!blank) {
    throw FileError(path, "data file", "",
                    "missing, and no blank line before attached data");
  }

  const uint64_t count = layout.dims[0] * layout.dims[1] * layout.dims[2];
  const uint64_t bytes = count * static_cast<uint64_t>(SampleBytes(layout.type));
  auto open = [&]() -> std::unique_ptr<InputStream> {
    auto in = OpenFileStream(data_path, offset);
    for (int64_t i = 0; i < line_skip; ++i) {
      unsigned char c = 0;
      do {
        if (in->Read(&c, 1) == 0) {
          throw FileError(data_path, "line skip", std::to_string(line_skip),
                          "the data ends first");
        }
      } while (c != '\n');
    }
    if (layout.compressed) {
      const uint64_t left = in->Remaining();
      if (static_cast<uint64_t>(byte_skip) / kMaxDeflateRatio > left) {
        throw FileError(data_path, "byte skip", std::to_string(byte_skip),
                        "beyond what the compressed data can hold");
      }
      in = OpenInflateStream(std::move(in), data_path);
      SkipBytes(*in, static_cast<uint64_t>(byte_skip), data_path, "byte skip");
    } else if (byte_skip == -1) {
      const uint64_t left = in->Remaining();
      if (left < bytes) {
        throw FileError(data_path, "data", std::to_string(left) + " bytes",
                        "truncated: the sizes need " + std::to_string(bytes));
      }
      SkipBytes(*in, left - bytes, data_path, "byte skip");
    } else {
      SkipBytes(*in, static_cast<uint64_t>(byte_skip), data_path, "byte skip");
    }
    return in;
  };
  return DecodeSamples(layout, open, data_path);
}

}  // namespace vrc::host
