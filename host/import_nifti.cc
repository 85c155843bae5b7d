// NIfTI-1 single files (.nii, magic "n+1"), plain or gzipped (.nii.gz), in
// either byte order. Intensity scaling (scl_slope) is not applied: it is
// linear, so a map table can absorb it.
#include <cmath>
#include <cstring>

#include "host/error.h"
#include "host/import_util.h"
#include "host/importers.h"
#include "host/orientation.h"

namespace vrc::host {

using namespace import_util;

namespace {

constexpr size_t kHeaderSize = 348;

struct Reader {
  const unsigned char* h;
  bool swap;
  int32_t I32(size_t at) const {
    unsigned char b[4];
    for (int i = 0; i < 4; ++i) b[i] = swap ? h[at + 3 - i] : h[at + i];
    int32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  int16_t I16(size_t at) const {
    unsigned char b[2];
    for (int i = 0; i < 2; ++i) b[i] = swap ? h[at + 1 - i] : h[at + i];
    int16_t v;
    std::memcpy(&v, b, 2);
    return v;
  }
  float F32(size_t at) const {
    const int32_t i = I32(at);
    float v;
    std::memcpy(&v, &i, 4);
    return v;
  }
};

// The voxel-to-world affine of the header: the sform when its code is set
// (as nibabel prefers it), else the qform (quaternion, pixdim and qfac, as
// nifti1.h defines it); false when both codes are 0 (no orientation).
bool HeaderAffine(const Reader& r, Affine* m, std::string* source) {
  const int16_t qform_code = r.I16(252), sform_code = r.I16(254);
  if (sform_code > 0) {
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 4; ++c) (*m)[row][c] = r.F32(280 + 16 * row + 4 * c);
    }
    *source = "NIfTI sform";
    return true;
  }
  if (qform_code <= 0) return false;
  const double b = r.F32(256), c = r.F32(260), d = r.F32(264);
  const double aa = 1.0 - (b * b + c * c + d * d);
  const double a = aa > 0 ? std::sqrt(aa) : 0;
  const double rot[3][3] = {
      {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
      {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
      {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
  const double qfac = r.F32(76) < 0 ? -1.0 : 1.0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      double s = r.F32(80 + 4 * col);
      if (s == 0) s = 1;
      (*m)[row][col] = rot[row][col] * std::fabs(s) * (col == 2 ? qfac : 1.0);
    }
    (*m)[row][3] = r.F32(268 + 4 * row);
  }
  *source = "NIfTI qform";
  return true;
}

}  // namespace

Volume ImportNifti(const std::string& path, int bits) {
  // Gzip is recognised by its magic bytes, whatever the extension says.
  const std::string magic = ReadPrefix(path, 2);
  const bool gz = magic.size() == 2 && static_cast<unsigned char>(magic[0]) == 0x1f &&
                  static_cast<unsigned char>(magic[1]) == 0x8b;
  auto open_file = [&]() -> std::unique_ptr<InputStream> {
    auto in = OpenFileStream(path, 0);
    if (gz) in = OpenInflateStream(std::move(in), path);
    return in;
  };
  unsigned char h[kHeaderSize];
  {
    auto in = open_file();
    size_t got = 0;
    while (got < kHeaderSize) {
      const size_t r = in->Read(h + got, kHeaderSize - got);
      if (r == 0) break;
      got += r;
    }
    if (got < kHeaderSize) {
      throw FileError(path, "header", std::to_string(got) + " bytes",
                      "truncated (a NIfTI-1 header is 348)");
    }
  }
  Reader r{h, false};
  if (r.I32(0) != 348) {
    r.swap = true;
    if (r.I32(0) != 348) {
      const bool nifti2 = r.I32(0) == 540;
      r.swap = false;
      const int32_t size = r.I32(0);
      throw FileError(path, "sizeof_hdr", std::to_string(size),
                      nifti2 || size == 540 ? "NIfTI-2 is not supported"
                                            : "not a NIfTI-1 file (expected 348)");
    }
  }
  if (std::memcmp(h + 344, "ni1\0", 4) == 0) {
    throw FileError(path, "magic", "\"ni1\"",
                    "a .hdr/.img pair is not supported; use a single .nii");
  }
  if (std::memcmp(h + 344, "n+1\0", 4) != 0) {
    throw FileError(path, "magic",
                    Quote(std::string(reinterpret_cast<const char*>(h + 344), 4)),
                    "expected \"n+1\"");
  }
  const int16_t ndim = r.I16(40);
  if (ndim < 1 || ndim > 7) {
    throw FileError(path, "dim[0]", std::to_string(ndim), "must be 1 .. 7");
  }
  SampleLayout layout;
  layout.bits = bits;
  // The header's own byte order is the data's; on this little-endian host a
  // swapped header means big-endian data.
  layout.big_endian = r.swap;
  for (int a = 0; a < 3; ++a) {
    const int16_t d = a < ndim ? r.I16(42 + 2 * a) : 1;
    if (d < 1) {
      throw FileError(path, "dim[" + std::to_string(a + 1) + "]",
                      std::to_string(d), "must be at least 1");
    }
    layout.dims[a] = static_cast<uint64_t>(d);
  }
  for (int a = 3; a < ndim; ++a) {
    const int16_t d = r.I16(42 + 2 * a);
    if (d != 1) {
      throw FileError(path, "dim[" + std::to_string(a + 1) + "]",
                      std::to_string(d), "only 3-D volumes are supported");
    }
  }
  Volume::CheckedVoxelCount(layout.dims[0], layout.dims[1], layout.dims[2],
                            path + ": dim");
  const int16_t datatype = r.I16(70), bitpix = r.I16(72);
  int want_bits;
  switch (datatype) {
    case 2: layout.type = SampleType::kU8; want_bits = 8; break;
    case 256: layout.type = SampleType::kI8; want_bits = 8; break;
    case 4: layout.type = SampleType::kI16; want_bits = 16; break;
    case 512: layout.type = SampleType::kU16; want_bits = 16; break;
    case 16: layout.type = SampleType::kF32; want_bits = 32; break;
    case 64: layout.type = SampleType::kF64; want_bits = 64; break;
    default:
      throw FileError(path, "datatype", std::to_string(datatype),
                      "unsupported (2 uint8, 256 int8, 4 int16, 512 uint16, "
                      "16 float32, 64 float64)");
  }
  if (bitpix != want_bits) {
    throw FileError(path, "bitpix", std::to_string(bitpix),
                    "datatype " + std::to_string(datatype) + " has " +
                        std::to_string(want_bits));
  }
  const float vox_offset = r.F32(108);
  if (!std::isfinite(vox_offset) || vox_offset < 352 || vox_offset > 1e9f ||
      vox_offset != std::floor(vox_offset)) {
    throw FileError(path, "vox_offset", std::to_string(vox_offset),
                    "must be a whole number of bytes >= 352");
  }
  for (int a = 0; a < 3; ++a) {
    const float s = std::fabs(r.F32(80 + 4 * a));
    if (!std::isfinite(s) || s >= 1e30f) {
      throw FileError(path, "pixdim[" + std::to_string(a + 1) + "]",
                      std::to_string(r.F32(80 + 4 * a)), "not a finite spacing");
    }
    if (s > 0) layout.spacing[a] = s;
  }
  Affine affine{};
  std::string affine_source;
  const bool oriented = HeaderAffine(r, &affine, &affine_source);
  layout.compressed = gz;
  const uint64_t skip = static_cast<uint64_t>(vox_offset);
  auto open = [&]() -> std::unique_ptr<InputStream> {
    if (!gz) return OpenFileStream(path, skip);
    auto in = open_file();
    const uint64_t source = in->SourceRemaining();
    if (source != InputStream::kUnknown && skip / kMaxDeflateRatio > source) {
      throw FileError(path, "vox_offset", std::to_string(skip),
                      "beyond what the compressed data can hold");
    }
    SkipBytes(*in, skip, path, "vox_offset");
    return in;
  };
  Volume v = DecodeSamples(layout, open, path);
  if (oriented) {
    SetFromAffine(affine, path, affine_source == "NIfTI sform" ? "srow" : "qform",
                  affine_source, &v);
  }
  return v;
}

}  // namespace vrc::host
