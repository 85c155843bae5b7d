// Writes the fuzzers' seed corpora: one small valid file of each header case
// a parser knows, so that mutation starts from the interesting paths.
// Usage: make_seeds OUT_DIR (creates OUT_DIR/<fuzzer>/seed_N).
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "host/volume.h"
#include "tests/host/import_files.h"

namespace {

using vrc::test::Deflate;
using vrc::test::Encode;
using vrc::test::Type;

std::string out_dir;

void Seed(const std::string& fuzzer, const std::string& bytes) {
  static int n = 0;
  const std::string dir = out_dir + "/" + fuzzer;
  std::filesystem::create_directories(dir);
  vrc::test::WriteFile(dir + "/seed_" + std::to_string(n++), bytes);
}

std::vector<double> Ramp(size_t n, double scale = 1) {
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<double>(i % 200) * scale;
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  out_dir = argv[1];
  const std::string u8 = Encode(Ramp(24), Type::kU8, false);
  const std::string u16be = Encode(Ramp(24, 300), Type::kU16, true);
  const std::string i16 = Encode(Ramp(24, -100), Type::kI16, false);
  const std::string f32 = Encode(Ramp(24, 0.5), Type::kF32, false);

  const std::string nrrd = "NRRD0004\n# comment\ndimension: 3\nsizes: 4 3 2\n";
  Seed("nrrd", nrrd + "type: uchar\nencoding: raw\nspacings: 1 2 3\n\n" + u8);
  Seed("nrrd", nrrd + "type: ushort\nendian: big\nencoding: gzip\n\n" + Deflate(u16be, true));
  Seed("nrrd", nrrd + "type: short\nendian: little\nencoding: raw\nbyte skip: -1\n\n" + i16);
  Seed("nrrd", nrrd + "type: float\nendian: little\nencoding: raw\n"
                      "space directions: (1,0,0) (0,2,0) (0,0,3)\nk:=v\n\n" + f32);
  Seed("nrrd", "NRRD0005\ntype: uint8\ndimension: 3\nsizes: 4 4 6\nencoding: raw\n"
               "data file: d.raw\n");
  Seed("nrrd", "NRRD0001\ntype: uint8\ndimension: 3\nsizes: 4 4 5\nencoding: raw\n"
               "line skip: 0\nbyte skip: 16\ndatafile: ./d.raw\n");

  const std::string meta = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n";
  Seed("meta", meta + "ElementType = MET_UCHAR\nElementSpacing = 1 1 2\n"
                      "ElementDataFile = LOCAL\n" + u8);
  Seed("meta", meta + "BinaryData = True\nBinaryDataByteOrderMSB = True\n"
                      "CompressedData = True\nElementType = MET_USHORT\n"
                      "ElementDataFile = LOCAL\n" + Deflate(u16be, false));
  Seed("meta", meta + "ElementType = MET_FLOAT\nElementNumberOfChannels = 1\n"
                      "ElementDataFile = LOCAL\n" + f32);
  Seed("meta", "NDims = 3\nDimSize = 4 4 5\nHeaderSize = 16\nElementType = MET_CHAR\n"
               "ElementDataFile = d.raw\n");
  Seed("meta", "NDims = 3\nDimSize = 4 4 2\nHeaderSize = -1\nElementType = MET_SHORT\n"
               "ElementDataFile = d.raw\n");

  Seed("nifti", vrc::test::NiftiHeader({4, 3, 2}, Type::kU8, false) + u8);
  Seed("nifti", vrc::test::NiftiHeader({4, 3, 2}, Type::kI16, true) +
                    Encode(Ramp(24, -100), Type::kI16, true));
  Seed("nifti", vrc::test::NiftiHeader({4, 3, 2}, Type::kF32, false, {1, 2, 3}) + f32);
  Seed("nifti", Deflate(vrc::test::NiftiHeader({4, 3, 2}, Type::kU16, false) +
                            Encode(Ramp(24, 300), Type::kU16, false), true));

  Seed("vvd", "<?xml version=\"1.0\" ?>\n<VoreenData version=\"1\"><Volumes><Volume>\n"
              "<RawData filename=\"d.raw\" format=\"uint8\" x=\"4\" y=\"4\" z=\"6\" />\n"
              "<MetaData><MetaItem name=\"Spacing\" type=\"Vec3MetaData\">"
              "<value x=\"0.5\" y=\"1\" z=\"2\" /></MetaItem></MetaData>\n"
              "</Volume></Volumes></VoreenData>\n");
  Seed("vvd", "<VoreenData><RawData filename=\"d.raw\" format=\"uint16\" x=\"4\" y=\"3\" "
              "z=\"4\" /></VoreenData>");
  Seed("dat", "ObjectFileName:\td.raw\nResolution:\t4 4 6\nFormat:\t\tUCHAR\n");
  Seed("dat", "ObjectFileName: d.raw\nResolution: 4 3 4\nFormat: USHORT\n"
              "SliceThickness: 1 1 2\nByteOrder: BigEndian\n");

  Seed("raw", std::string("\x04\x03\x02\x00\x00\x00\x00\x00", 8) + u8);
  Seed("raw", std::string("\x04\x03\x02\x01\x01\x07\x03\x00", 8) + "hdr" + u16be);
  Seed("raw", std::string("\x04\x03\x02\x02\x02\x00\x00\x00", 8) + i16);

  const std::string vdt = out_dir + "/v.vdt";
  {
    vrc::host::Volume v(3, 2, 2, 12);
    for (uint64_t i = 0; i < v.size(); ++i) v.data()[i] = static_cast<uint16_t>(i * 300);
    v.provenance.source_type = "i16";
    v.provenance.offset = 32768;
    vrc::host::SaveVdt(v, vdt);
    Seed("vdt", std::string(std::istreambuf_iterator<char>(std::ifstream(vdt, std::ios::binary).rdbuf()), {}));
    vrc::host::Volume w(1, 1, 1, 8);
    vrc::host::SaveVdt(w, vdt);
    Seed("vdt", std::string(std::istreambuf_iterator<char>(std::ifstream(vdt, std::ios::binary).rdbuf()), {}));
    std::filesystem::remove(vdt);
  }
  return 0;
}
