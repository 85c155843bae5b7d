// SPDX-License-Identifier: MIT
#include "host/core/volume.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "host/core/atomic_file.h"
#include "host/core/error.h"

namespace vrc::host {

namespace {

constexpr char kVdtMagic[8] = {'V', 'R', 'C', '-', 'V', 'D', 'T', '\n'};
// Version 1: a 128-byte header. Version 2 (written only for volumes with a
// known orientation): 256 bytes, the first 128 as in version 1, then at 128 a
// uint32 flag (1: orientation known), at 136 nine doubles (axis[0], axis[1],
// axis[2]) and at 208 three doubles (origin), zero up to 256.
constexpr uint32_t kVdtVersion = 1;
constexpr uint32_t kVdtHeaderSize = 128;
constexpr uint32_t kVdtVersion2 = 2;
constexpr uint32_t kVdtHeaderSize2 = 256;

template <typename T>
void Put(unsigned char* p, T v) {
  std::memcpy(p, &v, sizeof v);  // the format is little-endian, as is x86
}
template <typename T>
T Get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// FNV-1a over 64-bit little-endian words; fast enough for 256 MB volumes.
uint64_t Checksum(const uint16_t* data, uint64_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  const uint64_t words = n / 4;
  for (uint64_t i = 0; i < words; ++i) {
    uint64_t w;
    std::memcpy(&w, data + 4 * i, 8);
    h = (h ^ w) * 0x100000001b3ull;
  }
  for (uint64_t i = words * 4; i < n; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace

void Volume::CheckBits(int bits, const std::string& what) {
  if (bits < 8 || bits > 16) {
    throw Error(what + ": bits " + std::to_string(bits) +
                ": must be 8 .. 16");
  }
}

uint64_t Volume::CheckedVoxelCount(uint64_t nx, uint64_t ny, uint64_t nz,
                                   const std::string& what) {
  const uint64_t d[3] = {nx, ny, nz};
  for (int a = 0; a < 3; ++a) {
    const std::string field = std::string("dims ") + char('x' + a);
    if (d[a] == 0) throw Error(what + ": " + field + " 0: must be at least 1");
    if (d[a] > kMaxDim) {
      throw Error(what + ": " + field + " " + std::to_string(d[a]) +
                  ": larger than " + std::to_string(kMaxDim));
    }
  }
  const uint64_t n = nx * ny * nz;  // each <= 2^15, so no overflow
  if (n > kMaxVoxels) {
    throw Error(what + ": dims " + std::to_string(nx) + "," +
                std::to_string(ny) + "," + std::to_string(nz) + ": " +
                std::to_string(n) + " voxels, more than the limit of " +
                std::to_string(kMaxVoxels));
  }
  return n;
}

Volume::Volume(uint32_t nx, uint32_t ny, uint32_t nz, int bits,
               const std::string& what)
    : dims_{nx, ny, nz}, bits_(bits) {
  CheckBits(bits, what);
  data_.assign(CheckedVoxelCount(nx, ny, nz, what), 0);
}

void Volume::CheckSpacing(const std::array<float, 3>& spacing, const std::string& what) {
  for (int a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0) || !std::isfinite(spacing[a])) {
      throw Error((what.empty() ? "" : what + ": ") + "spacing " + char('x' + a) + " " +
                  std::to_string(spacing[a]) + ": must be positive and finite");
    }
  }
}

void Volume::CheckRange(const std::string& what) const {
  const uint32_t max = max_value();
  if (max >= 0xffff) return;  // 16 bits: every value fits
  for (uint64_t i = 0; i < data_.size(); ++i) {
    if (data_[i] > max) {
      const uint64_t x = i % dims_[0], y = i / dims_[0] % dims_[1],
                     z = i / dims_[0] / dims_[1];
      throw Error(what + ": voxel (" + std::to_string(x) + "," +
                  std::to_string(y) + "," + std::to_string(z) + ") value " +
                  std::to_string(data_[i]) + ": above " + std::to_string(max) +
                  ", the largest " + std::to_string(bits_) + "-bit value");
    }
  }
}

VolumeStats ComputeStats(const Volume& v) {
  VolumeStats s;
  if (v.size() == 0) return s;
  uint32_t lo = 0xffff, hi = 0;
  uint64_t sum = 0;
  const uint16_t* d = v.data();
  for (uint64_t i = 0; i < v.size(); ++i) {
    lo = d[i] < lo ? d[i] : lo;
    hi = d[i] > hi ? d[i] : hi;
    sum += d[i];
  }
  s.min = lo;
  s.max = hi;
  s.mean = static_cast<double>(sum) / static_cast<double>(v.size());
  return s;
}

void SaveVdt(const Volume& v, const std::string& path) {
  Volume::CheckSpacing(v.spacing, path);
  unsigned char h[kVdtHeaderSize2] = {};
  const bool v2 = v.orientation.known;
  const uint32_t header_size = v2 ? kVdtHeaderSize2 : kVdtHeaderSize;
  std::memcpy(h, kVdtMagic, 8);
  Put<uint32_t>(h + 8, v2 ? kVdtVersion2 : kVdtVersion);
  Put<uint32_t>(h + 12, header_size);
  if (v2) {
    Put<uint32_t>(h + 128, 1u);
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        Put<double>(h + 136 + 8 * (3 * a + c), v.orientation.axis[a][c]);
      }
      Put<double>(h + 208 + 8 * a, v.orientation.origin[a]);
    }
  }
  Put<uint32_t>(h + 16, v.nx());
  Put<uint32_t>(h + 20, v.ny());
  Put<uint32_t>(h + 24, v.nz());
  Put<uint32_t>(h + 28, static_cast<uint32_t>(v.bits()));
  for (int a = 0; a < 3; ++a) Put<float>(h + 32 + 4 * a, v.spacing[a]);
  std::strncpy(reinterpret_cast<char*>(h + 44),
               v.provenance.source_type.c_str(), 7);
  Put<int64_t>(h + 52, v.provenance.offset);
  Put<uint32_t>(h + 60, v.provenance.rescaled ? 1u : 0u);
  Put<double>(h + 64, v.provenance.source_min);
  Put<double>(h + 72, v.provenance.source_max);
  Put<uint64_t>(h + 80, Checksum(v.data(), v.size()));
  Put<uint64_t>(h + 88, v.size() * 2);

  AtomicFile file(path);
  file.Write(h, header_size);
  file.Write(v.data(), v.size() * 2);
  file.Commit();
}

namespace {

// The header of a .vdt file (`h`, kVdtHeaderSize2 bytes, the first
// kVdtHeaderSize read): magic, version, header size, the version 2 part.
// Returns the header size.
uint32_t ReadVdtHeader(const std::string& path, std::ifstream& in, uint64_t file_size,
                       unsigned char* h) {
  in.read(reinterpret_cast<char*>(h), kVdtHeaderSize);
  if (file_size < 8 || std::memcmp(h, kVdtMagic, 8) != 0) {
    throw FileError(path, "magic", "", "not a .vdt volume");
  }
  if (file_size < kVdtHeaderSize) {
    throw FileError(path, "header", std::to_string(file_size) + " bytes",
                    "truncated (a header is " +
                        std::to_string(kVdtHeaderSize) + ")");
  }
  const uint32_t version = Get<uint32_t>(h + 8);
  if (version != kVdtVersion && version != kVdtVersion2) {
    throw FileError(path, "version", std::to_string(version),
                    "this vrc reads versions 1 and 2");
  }
  const uint32_t header_size = Get<uint32_t>(h + 12);
  const uint32_t want_header =
      version == kVdtVersion2 ? kVdtHeaderSize2 : kVdtHeaderSize;
  if (header_size != want_header) {
    throw FileError(path, "header_size", std::to_string(header_size),
                    "expected " + std::to_string(want_header));
  }
  if (version == kVdtVersion2) {
    if (file_size < kVdtHeaderSize2) {
      throw FileError(path, "header", std::to_string(file_size) + " bytes",
                      "truncated (a version 2 header is 256)");
    }
    in.read(reinterpret_cast<char*>(h + kVdtHeaderSize),
            kVdtHeaderSize2 - kVdtHeaderSize);
  }
  return header_size;
}

// A version 2 header's orientation (flag bit 0: known).
void ReadVdtOrientation(const std::string& path, const unsigned char* h, Volume* v) {
  if (Get<uint32_t>(h + 8) != kVdtVersion2 || (Get<uint32_t>(h + 128) & 1) == 0) return;
  v->orientation.known = true;
  v->orientation.source = "vdt";
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) {
      const double x = Get<double>(h + 136 + 8 * (3 * a + c));
      if (!std::isfinite(x) || std::fabs(x) > 1.0 + 1e-6) {
        throw FileError(path, "orientation axis " + std::to_string(a),
                        std::to_string(x), "must be a unit vector's component");
      }
      v->orientation.axis[a][c] = x;
    }
    const double o = Get<double>(h + 208 + 8 * a);
    if (!std::isfinite(o)) {
      throw FileError(path, "origin", std::to_string(o), "must be finite");
    }
    v->orientation.origin[a] = o;
  }
  // Unit and independent axes, as every writer makes them: a zero or
  // repeated axis would be read, and exported, as a singular affine.
  const auto& x = v->orientation.axis;
  for (int a = 0; a < 3; ++a) {
    const double norm =
        std::sqrt(x[a][0] * x[a][0] + x[a][1] * x[a][1] + x[a][2] * x[a][2]);
    if (std::fabs(norm - 1) > 1e-4) {
      throw FileError(path, "orientation axis " + std::to_string(a),
                      "length " + std::to_string(norm), "must be a unit vector");
    }
  }
  const double det = x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
                     x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
                     x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
  if (std::fabs(det) < 1e-6) {
    throw FileError(path, "orientation axes", "determinant " + std::to_string(det),
                    "repeated or parallel axes: not independent");
  }
}

// Where the voxels came from, as `vrc info` and the viewer show it.
void ReadVdtProvenance(const std::string& path, const unsigned char* h, Volume* v) {
  char type[8] = {};
  std::memcpy(type, h + 44, 7);
  // Shown by vrc info and the viewer: bytes that are not printable ASCII
  // reach them escaped, never raw.
  std::string shown;
  for (unsigned char c : std::string(type)) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", c);
    shown += c >= 0x20 && c < 0x7f && c != '\\' ? std::string(1, c) : std::string(hex);
  }
  v->provenance.source_type = shown;
  v->provenance.offset = Get<int64_t>(h + 52);
  v->provenance.rescaled = (Get<uint32_t>(h + 60) & 1) != 0;
  v->provenance.source_min = Get<double>(h + 64);
  v->provenance.source_max = Get<double>(h + 72);
  // Shown by vrc info and the viewer: finite, and offsets that a 16-bit
  // sample type can have.
  if (v->provenance.offset < -65536 || v->provenance.offset > 65536) {
    throw FileError(path, "offset", std::to_string(v->provenance.offset),
                    "must be -65536 .. 65536");
  }
  for (const auto& [name, x] : {std::pair<const char*, double>{"source_min",
                                                               v->provenance.source_min},
                                {"source_max", v->provenance.source_max}}) {
    if (!std::isfinite(x)) {
      throw FileError(path, name, std::isnan(x) ? "nan" : "inf", "must be finite");
    }
  }
}

}  // namespace

namespace {

// A .vdt's header, read and checked (all but the voxels' checksum), the
// stream left at the first voxel.
struct VdtFile {
  std::ifstream in;
  unsigned char h[kVdtHeaderSize2] = {};
  uint32_t header_size = 0;
  std::array<uint32_t, 3> dims{};
  uint32_t bits = 0;
  uint64_t voxels = 0;
  std::array<float, 3> spacing{};
};

void OpenVdt(const std::string& path, VdtFile* f) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path, "open", "", "no such file");
  CheckRegularInput(path);
  NoteInputFile(path);
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  f->in.open(path, std::ios::binary);
  if (!f->in || ec) throw FileError(path, "open", "", std::strerror(errno));
  unsigned char* h = f->h;
  f->header_size = ReadVdtHeader(path, f->in, file_size, h);
  f->dims = {Get<uint32_t>(h + 16), Get<uint32_t>(h + 20), Get<uint32_t>(h + 24)};
  f->bits = Get<uint32_t>(h + 28);
  const uint64_t n = Volume::CheckedVoxelCount(f->dims[0], f->dims[1], f->dims[2], path);
  f->voxels = n;
  if (f->bits < 8 || f->bits > 16) {
    throw FileError(path, "bits", std::to_string(f->bits), "must be 8 .. 16");
  }
  const uint64_t data_bytes = Get<uint64_t>(h + 88);
  if (data_bytes != n * 2) {
    throw FileError(path, "data_bytes", std::to_string(data_bytes),
                    "dims need " + std::to_string(n * 2));
  }
  if (file_size != f->header_size + n * 2) {
    throw FileError(path, "size", std::to_string(file_size) + " bytes",
                    file_size < f->header_size + n * 2
                        ? "truncated: dims need " +
                              std::to_string(f->header_size + n * 2)
                        : "trailing bytes after the voxels");
  }
  for (int a = 0; a < 3; ++a) f->spacing[a] = Get<float>(h + 32 + 4 * a);
  Volume::CheckSpacing(f->spacing, path);
}

void CheckChecksum(const std::string& path, const VdtFile& f, uint64_t got) {
  const uint64_t want = Get<uint64_t>(f.h + 80);
  if (want != got) {
    throw FileError(path, "checksum", std::to_string(want),
                    "the voxels hash to " + std::to_string(got) +
                        ": the file is corrupted");
  }
}

}  // namespace

Volume LoadVdt(const std::string& path) {
  VdtFile f;
  OpenVdt(path, &f);
  Volume v(f.dims[0], f.dims[1], f.dims[2], static_cast<int>(f.bits), path);
  v.spacing = f.spacing;
  ReadVdtOrientation(path, f.h, &v);
  ReadVdtProvenance(path, f.h, &v);
  const uint64_t n = f.voxels;
  f.in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * 2));
  if (static_cast<uint64_t>(f.in.gcount()) != n * 2) {
    throw FileError(path, "voxels", "", "short read");
  }
  CheckChecksum(path, f, Checksum(v.data(), n));
  v.CheckRange(path);
  return v;
}

VdtInfo ReadVdtInfo(const std::string& path) {
  VdtFile f;
  OpenVdt(path, &f);
  VdtInfo info;
  info.dims = f.dims;
  info.bits = static_cast<int>(f.bits);
  info.spacing = f.spacing;
  Volume probe(1, 1, 1, info.bits, path);
  ReadVdtProvenance(path, f.h, &probe);
  info.provenance = probe.provenance;
  return info;
}

std::vector<uint64_t> CheckVdtVoxels(const std::string& path) {
  VdtFile f;
  OpenVdt(path, &f);
  std::vector<uint64_t> counts(size_t{1} << f.bits, 0);
  const uint32_t max = (1u << f.bits) - 1;
  // The checksum's 64-bit words run on across chunks: a chunk is whole words.
  constexpr uint64_t kChunk = uint64_t{1} << 19;  // voxels, 1 MiB
  std::vector<uint16_t> buf(kChunk);
  uint64_t h = 0xcbf29ce484222325ull;
  uint64_t done = 0;
  while (done < f.voxels) {
    const uint64_t take = std::min(kChunk, f.voxels - done);
    f.in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(take * 2));
    if (static_cast<uint64_t>(f.in.gcount()) != take * 2) {
      throw FileError(path, "voxels", "", "short read");
    }
    const uint64_t words = take / 4;
    for (uint64_t i = 0; i < words; ++i) {
      uint64_t w;
      std::memcpy(&w, buf.data() + 4 * i, 8);
      h = (h ^ w) * 0x100000001b3ull;
    }
    for (uint64_t i = words * 4; i < take; ++i) h = (h ^ buf[i]) * 0x100000001b3ull;
    for (uint64_t i = 0; i < take; ++i) {
      if (buf[i] > max) {
        const uint64_t at = done + i;
        const uint64_t plane = uint64_t{f.dims[0]} * f.dims[1];
        throw FileError(path, "voxel (" + std::to_string(at % f.dims[0]) + "," +
                                  std::to_string(at % plane / f.dims[0]) + "," +
                                  std::to_string(at / plane) + ")",
                        std::to_string(buf[i]),
                        "above the volume's " + std::to_string(f.bits) + " bits");
      }
      ++counts[buf[i]];
    }
    done += take;
  }
  CheckChecksum(path, f, h);
  return counts;
}

Volume LoadVdtBox(const std::string& path, const BBox& box) {
  VdtFile f;
  OpenVdt(path, &f);
  for (int a = 0; a < 3; ++a) {
    if (box.lo[a] >= box.hi[a] || box.hi[a] > f.dims[a]) {
      throw FileError(path, std::string("box ") + char('x' + a),
                      std::to_string(box.lo[a]) + ":" + std::to_string(box.hi[a]),
                      "outside the volume (" + std::to_string(f.dims[a]) + ")");
    }
  }
  const uint32_t nx = box.hi[0] - box.lo[0], ny = box.hi[1] - box.lo[1],
                 nz = box.hi[2] - box.lo[2];
  Volume v(nx, ny, nz, static_cast<int>(f.bits), path);
  v.spacing = f.spacing;
  ReadVdtOrientation(path, f.h, &v);
  ReadVdtProvenance(path, f.h, &v);
  const uint64_t row = uint64_t{f.dims[0]}, plane = row * f.dims[1];
  uint16_t* out = v.data();
  for (uint32_t z = box.lo[2]; z < box.hi[2]; ++z) {
    for (uint32_t y = box.lo[1]; y < box.hi[1]; ++y) {
      const uint64_t at = f.header_size + 2 * (z * plane + y * row + box.lo[0]);
      f.in.seekg(static_cast<std::streamoff>(at));
      f.in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(nx) * 2);
      if (static_cast<uint64_t>(f.in.gcount()) != uint64_t{nx} * 2) {
        throw FileError(path, "voxels", "", "short read");
      }
      out += nx;
    }
  }
  v.CheckRange(path);
  return v;
}

}  // namespace vrc::host
