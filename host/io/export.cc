// SPDX-License-Identifier: MIT
#include "host/io/export.h"

#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "host/core/atomic_file.h"
#include "host/core/error.h"
#include "host/core/orientation.h"
#include "host/core/strings.h"

namespace vrc::host {

namespace fs = std::filesystem;

namespace {

// How the samples are written: the type and the offset taken off.
struct OutSamples {
  int bytes = 2;
  bool is_signed = false;
  int64_t offset = 0;  // written = stored - offset
  const char* nrrd = "uint16";
  const char* meta = "MET_USHORT";
  int16_t nifti = 512;
};

OutSamples SamplesOf(const Volume& v) {
  OutSamples s;
  const Provenance& p = v.provenance;
  if (p.source_type == "i16" && p.offset == 32768) {
    s = {2, true, 32768, "int16", "MET_SHORT", 4};
  } else if (p.source_type == "i8" && p.offset == 128) {
    s = {1, true, 128, "int8", "MET_CHAR", 256};
  } else if (v.bits() <= 8) {
    s = {1, false, 0, "uint8", "MET_UCHAR", 2};
  }
  return s;
}

// The voxels as the bytes of OutSamples (little-endian).
std::string SampleBytes(const Volume& v, const OutSamples& s) {
  std::string out(v.size() * static_cast<uint64_t>(s.bytes), '\0');
  const uint16_t* d = v.data();
  for (uint64_t i = 0; i < v.size(); ++i) {
    const int64_t x = int64_t{d[i]} - s.offset;
    if (s.bytes == 1) {
      out[i] = static_cast<char>(static_cast<uint8_t>(x));
    } else {
      const uint16_t u = static_cast<uint16_t>(x);
      out[2 * i] = static_cast<char>(u & 0xff);
      out[2 * i + 1] = static_cast<char>(u >> 8);
    }
  }
  return out;
}

void WriteAll(const std::string& path, const std::string& a,
              const std::string& b = std::string()) {
  AtomicFile f(path);
  f.Write(a.data(), a.size());
  f.Write(b.data(), b.size());
  f.Commit();
}

void WriteGzip(const std::string& path, const std::string& a, const std::string& b) {
  AtomicFile f(path);
  // Through the temporary's own descriptor (atomic_file.h), never its name.
  const int fd = dup(f.fd());
  gzFile gz = fd < 0 ? nullptr : gzdopen(fd, "wb6");
  if (!gz && fd >= 0) close(fd);
  if (!gz) throw FileError(path, "write", "", "cannot open");
  bool ok = true;
  for (const std::string* part : {&a, &b}) {
    size_t done = 0;
    while (ok && done < part->size()) {
      const unsigned n = static_cast<unsigned>(std::min<size_t>(part->size() - done, 1u << 26));
      ok = gzwrite(gz, part->data() + done, n) == static_cast<int>(n);
      done += n;
    }
  }
  if (gzclose(gz) != Z_OK || !ok) throw FileError(path, "write", "", "gzip failed");
  f.Commit();
}

// The affine in LPS (NRRD, MetaImage) from ours in RAS.
Affine ToLps(const Affine& m) {
  Affine l = m;
  for (int c = 0; c < 4; ++c) {
    l[0][c] = -m[0][c];
    l[1][c] = -m[1][c];
  }
  return l;
}

std::string NrrdHeader(const Volume& v, const OutSamples& s, const std::string& data_file,
                       uint64_t byte_skip) {
  std::string h = "NRRD0004\n# written by vrc export\n";
  h += std::string("type: ") + s.nrrd + "\ndimension: 3\n";
  h += "sizes: " + std::to_string(v.nx()) + " " + std::to_string(v.ny()) + " " +
       std::to_string(v.nz()) + "\n";
  if (v.orientation.known) {
    const Affine m = ToLps(VolumeAffine(v));
    h += "space: left-posterior-superior\nspace directions:";
    for (int a = 0; a < 3; ++a) {
      h += " (" + Num(m[0][a]) + "," + Num(m[1][a]) + "," + Num(m[2][a]) + ")";
    }
    h += "\nspace origin: (" + Num(m[0][3]) + "," + Num(m[1][3]) + "," + Num(m[2][3]) +
         ")\nkinds: domain domain domain\n";
  } else {
    h += "spacings: " + Num(v.spacing[0]) + " " + Num(v.spacing[1]) + " " +
         Num(v.spacing[2]) + "\n";
  }
  if (s.bytes > 1) h += "endian: little\n";
  h += "encoding: raw\n";
  if (!data_file.empty()) {
    if (byte_skip) h += "byte skip: " + std::to_string(byte_skip) + "\n";
    h += "data file: " + data_file + "\n";
  } else {
    h += "\n";
  }
  return h;
}

std::string MetaHeader(const Volume& v, const OutSamples& s, const std::string& data_file) {
  std::string h = "ObjectType = Image\nNDims = 3\nBinaryData = True\n";
  h += "BinaryDataByteOrderMSB = False\nCompressedData = False\n";
  const Affine m = ToLps(VolumeAffine(v));
  if (v.orientation.known) {
    h += "TransformMatrix =";
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) h += " " + Num(m[c][a] / v.spacing[a]);
    }
    h += "\nOffset = " + Num(m[0][3]) + " " + Num(m[1][3]) + " " + Num(m[2][3]) + "\n";
  }
  h += "ElementSpacing = " + Num(v.spacing[0]) + " " + Num(v.spacing[1]) + " " +
       Num(v.spacing[2]) + "\n";
  h += "DimSize = " + std::to_string(v.nx()) + " " + std::to_string(v.ny()) + " " +
       std::to_string(v.nz()) + "\n";
  h += std::string("ElementType = ") + s.meta + "\n";
  h += "ElementDataFile = " + (data_file.empty() ? std::string("LOCAL") : data_file) + "\n";
  return h;
}

template <typename T>
void Put(std::string& h, size_t at, T x) {
  std::memcpy(&h[at], &x, sizeof x);
}

// qform quaternion (b, c, d) and qfac of orthonormal axes, as
// nifti_mat44_to_quatern computes them; false when the axes are not
// orthogonal (then only the sform is written).
bool Quaternion(const Orientation& o, double q[3], double* qfac) {
  double r[3][3];  // r[row][col], column = voxel axis
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) r[c][a] = o.axis[a][c];
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      double dot = 0;
      for (int c = 0; c < 3; ++c) dot += o.axis[a][c] * o.axis[b][c];
      if (std::fabs(dot) > 1e-4) return false;
    }
  }
  const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                     r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                     r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
  *qfac = det < 0 ? -1 : 1;
  if (det < 0) {
    for (int c = 0; c < 3; ++c) r[c][2] = -r[c][2];
  }
  double a = r[0][0] + r[1][1] + r[2][2] + 1, b, c, d;
  if (a > 0.5) {
    a = 0.5 * std::sqrt(a);
    b = 0.25 * (r[2][1] - r[1][2]) / a;
    c = 0.25 * (r[0][2] - r[2][0]) / a;
    d = 0.25 * (r[1][0] - r[0][1]) / a;
  } else {
    const double xd = 1 + r[0][0] - (r[1][1] + r[2][2]);
    const double yd = 1 + r[1][1] - (r[0][0] + r[2][2]);
    const double zd = 1 + r[2][2] - (r[0][0] + r[1][1]);
    if (xd > 1) {
      b = 0.5 * std::sqrt(xd);
      c = 0.25 * (r[0][1] + r[1][0]) / b;
      d = 0.25 * (r[0][2] + r[2][0]) / b;
      a = 0.25 * (r[2][1] - r[1][2]) / b;
    } else if (yd > 1) {
      c = 0.5 * std::sqrt(yd);
      b = 0.25 * (r[0][1] + r[1][0]) / c;
      d = 0.25 * (r[1][2] + r[2][1]) / c;
      a = 0.25 * (r[0][2] - r[2][0]) / c;
    } else {
      d = 0.5 * std::sqrt(zd);
      b = 0.25 * (r[0][2] + r[2][0]) / d;
      c = 0.25 * (r[1][2] + r[2][1]) / d;
      a = 0.25 * (r[1][0] - r[0][1]) / d;
    }
    if (a < 0) {
      b = -b;
      c = -c;
      d = -d;
    }
  }
  q[0] = b;
  q[1] = c;
  q[2] = d;
  // Readers recompute a = sqrt(1 - b^2 - c^2 - d^2) from the float32 b, c,
  // d: near a = 0 (half turns) float rounding makes that sqrt of a tiny
  // positive number, a visible tilt (2e-4 for a 180-degree turn). Nudge the
  // largest component outwards until the sum of squares reaches 1 (readers
  // take a = 0 for sums a hair above 1).
  if (std::fabs(a) < 1e-3) {
    float f[3] = {float(b), float(c), float(d)};
    for (int i = 0; i < 16; ++i) {
      const double s = double(f[0]) * f[0] + double(f[1]) * f[1] + double(f[2]) * f[2];
      if (s >= 1.0) break;
      int k = 0;
      for (int j = 1; j < 3; ++j) {
        if (std::fabs(f[j]) > std::fabs(f[k])) k = j;
      }
      f[k] = std::nextafter(f[k], f[k] < 0 ? -2.0f : 2.0f);
    }
    for (int i = 0; i < 3; ++i) q[i] = f[i];
  }
  return true;
}

std::string NiftiHeader(const Volume& v, const OutSamples& s) {
  std::string h(352, '\0');
  Put<int32_t>(h, 0, 348);
  h[38] = 'r';
  const int16_t dim[8] = {3, static_cast<int16_t>(v.nx()), static_cast<int16_t>(v.ny()),
                          static_cast<int16_t>(v.nz()), 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) Put<int16_t>(h, 40 + 2 * i, dim[i]);
  Put<int16_t>(h, 70, s.nifti);
  Put<int16_t>(h, 72, static_cast<int16_t>(8 * s.bytes));
  double q[3] = {0, 0, 0}, qfac = 1;
  const bool quat = v.orientation.known && Quaternion(v.orientation, q, &qfac);
  Put<float>(h, 76, static_cast<float>(qfac));
  for (int a = 0; a < 3; ++a) Put<float>(h, 80 + 4 * a, v.spacing[a]);
  Put<float>(h, 108, 352.0f);
  Put<float>(h, 112, 1.0f);  // scl_slope: the values are the values
  h[123] = 2;                // xyzt_units: millimetres
  std::strncpy(&h[148], "vrc export", 79);
  if (v.orientation.known) {
    const Affine m = VolumeAffine(v);
    if (quat) {
      Put<int16_t>(h, 252, 1);  // qform_code: scanner
      for (int i = 0; i < 3; ++i) Put<float>(h, 256 + 4 * i, static_cast<float>(q[i]));
      for (int i = 0; i < 3; ++i) Put<float>(h, 268 + 4 * i, static_cast<float>(m[i][3]));
    }
    Put<int16_t>(h, 254, 1);  // sform_code: scanner
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) Put<float>(h, 280 + 16 * r + 4 * c, static_cast<float>(m[r][c]));
    }
  }
  std::memcpy(&h[344], "n+1\0", 4);
  return h;
}

// `to`'s path relative to `from_dir` (a data file named in a header).
std::string Relative(const std::string& to, const std::string& header) {
  std::error_code ec;
  const fs::path dir = fs::absolute(header, ec).parent_path();
  const fs::path rel = fs::relative(fs::absolute(to, ec), dir, ec);
  return ec || rel.empty() ? fs::absolute(to, ec).string() : rel.string();
}

bool SameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

std::string RawBeside(const std::string& header) {
  const fs::path p(header);
  return (p.parent_path() / p.stem()).string() + ".raw";
}

}  // namespace

bool IsExportName(const std::string& out) {
  for (const char* e : {".nrrd", ".nhdr", ".mha", ".mhd", ".nii", ".nii.gz"}) {
    if (EndsWithNoCase(out, e)) return true;
  }
  return false;
}

std::vector<std::string> ExportVolume(const Volume& v, const std::string& source,
                                      const std::string& out) {
  if (!IsExportName(out)) {
    throw Error("-o '" + out + "': expected .nrrd, .nhdr, .mha, .mhd, .nii or .nii.gz");
  }
  const bool from_vdt = EndsWithNoCase(source, ".vdt");
  const bool nhdr = EndsWithNoCase(out, ".nhdr"), mhd = EndsWithNoCase(out, ".mhd");
  std::string raw;  // a detached data file to write
  if (mhd || (nhdr && !from_vdt)) raw = RawBeside(out);
  for (const std::string& f : {out, raw}) {
    for (const std::string& src : {source, v.provenance.data_file}) {
      if (!f.empty() && SameFile(f, src)) {
        throw Error("-o '" + out + "': " + f + " is " + src +
                    ", the source being exported; choose another name");
      }
    }
  }
  if (EndsWithNoCase(out, ".nii") || EndsWithNoCase(out, ".nii.gz")) {
    for (int a = 0; a < 3; ++a) {
      if (v.dim(a) > 32767) {
        throw Error("-o '" + out + "': dims " + std::to_string(v.dim(a)) +
                    ": NIfTI-1 holds at most 32767 a dimension");
      }
    }
  }
  const OutSamples s = SamplesOf(v);
  std::vector<std::string> written;
  if (nhdr && from_vdt) {
    // Points into the .vdt: its stored uint16 values after its header.
    OutSamples stored;
    const uint64_t skip = v.orientation.known ? 256 : 128;
    WriteAll(out, NrrdHeader(v, stored, Relative(source, out), skip));
    written.push_back(out);
    return written;
  }
  const std::string data = SampleBytes(v, s);
  if (!raw.empty()) {
    WriteAll(raw, data);
    written.push_back(raw);
    WriteAll(out, mhd ? MetaHeader(v, s, Relative(raw, out))
                      : NrrdHeader(v, s, Relative(raw, out), 0));
  } else if (EndsWithNoCase(out, ".nrrd")) {
    WriteAll(out, NrrdHeader(v, s, "", 0), data);
  } else if (EndsWithNoCase(out, ".mha")) {
    WriteAll(out, MetaHeader(v, s, ""), data);
  } else if (EndsWithNoCase(out, ".nii.gz")) {
    WriteGzip(out, NiftiHeader(v, s), data);
  } else {
    WriteAll(out, NiftiHeader(v, s), data);
  }
  written.push_back(out);
  return written;
}

std::string AccumNhdrPath(const std::string& raw_path) {
  const fs::path p(raw_path);
  return (p.parent_path() / p.stem()).string() + ".nhdr";
}

std::string WriteAccumNhdr(const AccumImage& a, const std::string& raw_path) {
  const fs::path p(raw_path);
  const std::string nhdr = AccumNhdrPath(raw_path);
  std::string h = "NRRD0004\n";
  h += "# vrc render --accum-out: the four accumulators Cr, Cg, Cb, A of each\n";
  h += "# pixel, " + std::to_string(a.bits) + "-bit fixed point, rows top to bottom\n";
  h += "type: uint16\ndimension: 3\n";
  h += "sizes: 4 " + std::to_string(a.width) + " " + std::to_string(a.height) + "\n";
  h += "kinds: 4-vector domain domain\n";
  h += "labels: \"Cr,Cg,Cb,A\" \"u\" \"v\"\n";
  h += "endian: little\nencoding: raw\n";
  h += "accumulator_bits:=" + std::to_string(a.bits) + "\n";
  h += "data file: " + p.filename().string() + "\n";
  WriteAll(nhdr, h);
  return nhdr;
}

std::string WriteValues(const std::vector<uint16_t>& values, uint32_t width, uint32_t height,
                        const std::string& mode, const std::string& raw_path) {
  if (values.size() != uint64_t{width} * height) {
    throw Error("--values-out " + raw_path + ": the render gave " +
                std::to_string(values.size()) + " values for " + std::to_string(width) +
                " x " + std::to_string(height) + " pixels");
  }
  // Little-endian on disk whatever the host (as the accumulators are).
  std::string bytes(values.size() * 2, '\0');
  for (size_t i = 0; i < values.size(); ++i) {
    bytes[2 * i] = static_cast<char>(values[i] & 0xff);
    bytes[2 * i + 1] = static_cast<char>(values[i] >> 8);
  }
  WriteFileAtomic(raw_path, bytes.data(), bytes.size());
  if (IsStdout(raw_path)) return "";
  const fs::path p(raw_path);
  const std::string nhdr = AccumNhdrPath(raw_path);
  std::string h = "NRRD0004\n";
  h += "# vrc render --mode " + mode + " --values-out: each ray's " +
       (mode == "minip" ? "smallest" : "largest") + " sample value,\n";
  h += "# rows top to bottom (0 where a ray meets no sample)\n";
  h += "type: uint16\ndimension: 2\n";
  h += "sizes: " + std::to_string(width) + " " + std::to_string(height) + "\n";
  h += "kinds: domain domain\n";
  h += "labels: \"u\" \"v\"\n";
  h += "endian: little\nencoding: raw\n";
  h += "data file: " + p.filename().string() + "\n";
  WriteAll(nhdr, h);
  return nhdr;
}

}  // namespace vrc::host
