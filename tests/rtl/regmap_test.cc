// SPDX-License-Identifier: MIT
// The C++ register map generated from rtl/vrc_pkg.sv (scripts/gen_regmap.py)
// against the package's literal values, and the generator refusing what it
// cannot read.
#include "rtl/vrc_pkg.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace vrc::rtl {
namespace {

TEST(RegisterMap, SingleCoreOffsetsAreThePackages) {
  EXPECT_EQ(kRegId, 0x00u);
  EXPECT_EQ(kRegIdAddr, 0x00u);
  EXPECT_EQ(kRegCtrlAddr, 0x04u);
  EXPECT_EQ(kRegStatusAddr, 0x08u);
  EXPECT_EQ(kRegClearAddr, 0x0cu);
  EXPECT_EQ(kRegVoxel, 0x04u);
  EXPECT_EQ(kRegVoxelAddr, 0x10u);
  EXPECT_EQ(kRegAccPackedAddr, 0x14u);
  EXPECT_EQ(kRegAccRgAddr, 0x18u);
  EXPECT_EQ(kRegAccBaAddr, 0x1cu);
  EXPECT_EQ(kRegSamplesAddr, 0x20u);
  EXPECT_EQ(kSramWindow, 0x80000u);
}

TEST(RegisterMap, InterleavedAndImprovedAdditions) {
  EXPECT_EQ(kRegSlotAddr, 0x24u);
  EXPECT_EQ(kIlPageRegs, 0u);
  EXPECT_EQ(kIlPageVoxel, 1u);
  EXPECT_EQ(kIlPageAcc, 2u);
  EXPECT_EQ(kIlPageClear, 3u);
  EXPECT_EQ(kImpRegStartAddr, 0x0cu);
  EXPECT_EQ(kImpRegRayLenAddr, 0x10u);
  EXPECT_EQ(kImpRegPixelAddr, 0x24u);
  EXPECT_EQ(kImpRegVoxel1Addr, 0x28u);
  EXPECT_EQ(kImpFifo, 0x40000u);
  EXPECT_EQ(kImpWindowA, 0x80000u);
  EXPECT_EQ(kImpWindowB, 0xc0000u);
}

TEST(RegisterMap, ImprovedShadingAdditions) {
  EXPECT_EQ(kImpRegShadeAddr, 0x2cu);
  EXPECT_EQ(kImpRegModeAddr, 0x30u);
  EXPECT_EQ(kImpRegGopacAddr, 0x34u);
  EXPECT_EQ(kImpRegReflZeroAddr, 0x38u);
  EXPECT_EQ(kImpShadeReflect, 0u);
  EXPECT_EQ(kImpShadeGopac, 1u);
  EXPECT_EQ(kImpModeComposite, 0u);
  EXPECT_EQ(kImpModeMip, 1u);
  EXPECT_EQ(kImpModeMinip, 2u);
  EXPECT_EQ(kImpFifoShaded, 0x60000u);
  // Bank B word 0x1c000 is window word 0xe000.
  EXPECT_EQ(kImpWindowRefl, 0xc0000u + 4u * 0xe000u);
  EXPECT_EQ(kImpPixels, 32768u);
  EXPECT_EQ(kImpPixelsShaded, 0x1c000u / 4u);
  EXPECT_EQ(kImpPixelsMip, 0x20000u / 8u);
}

TEST(RegisterMap, StatusBitsAndId) {
  EXPECT_EQ(kStatusPending, 0u);
  EXPECT_EQ(kStatusSaturated, 1u);
  EXPECT_EQ(kStatusOpaque, 2u);
  EXPECT_EQ(kStatusWinBusy, 3u);
  EXPECT_EQ(kImpStatusBusy, 0u);
  EXPECT_EQ(kImpStatusFifoFull, 1u);
  EXPECT_EQ(kImpStatusWinBusy, 2u);
  EXPECT_EQ(kIdMagic, 0x5652u);  // "VR"
  EXPECT_EQ(kIdVersion, 1u);
  EXPECT_EQ(kImpIdVersion, 2u);
}

// Runs the generator on `package`; returns its exit status and whether it
// left an output file.
int Generate(const std::string& package, bool* wrote) {
  // One pair of files a test: ctest runs this suite's tests side by side.
  const std::string dir = ::testing::TempDir() + "/" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string in = dir + "_regmap_in.sv", out = dir + "_regmap_out.h";
  std::remove(out.c_str());
  std::ofstream(in) << package;
  const std::string cmd = std::string(VRC_PYTHON) + " " + VRC_SOURCE_DIR_DEFAULT +
                          "/scripts/gen_regmap.py " + in + " " + out + " 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  *wrote = static_cast<bool>(std::ifstream(out));
  return rc;
}

TEST(RegisterMap, GeneratorReadsALiteral) {
  bool wrote = false;
  EXPECT_EQ(Generate("package vrc_pkg;\n  localparam logic [5:0] REG_X = 6'h05;\nendpackage\n",
                     &wrote), 0);
  EXPECT_TRUE(wrote);
  std::ifstream f(::testing::TempDir() + "/GeneratorReadsALiteral_regmap_out.h");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("inline constexpr uint32_t kRegX = 0x5;"), std::string::npos) << text;
  EXPECT_NE(text.find("inline constexpr uint32_t kRegXAddr = 0x14;"), std::string::npos) << text;
}

// The ray-casting core's package (rtl/raycast/vrc_rc_pkg.sv): its own
// header guard, and byte offsets of its RC_REG_* registers.
TEST(RegisterMap, GeneratorReadsTheRayCastingPackage) {
  bool wrote = false;
  EXPECT_EQ(Generate("package vrc_rc_pkg;\n  localparam logic [5:0] RC_REG_X = 6'h1f;\n"
                     "endpackage\n", &wrote), 0);
  EXPECT_TRUE(wrote);
  std::ifstream f(::testing::TempDir() + "/GeneratorReadsTheRayCastingPackage_regmap_out.h");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("inline constexpr uint32_t kRcRegXAddr = 0x7c;"), std::string::npos) << text;
  EXPECT_NE(text.find("#ifndef VRC_RTL_VRC_RC_PKG_H_"), std::string::npos) << text;
  EXPECT_NE(text.find("from rtl/raycast/vrc_rc_pkg.sv"), std::string::npos) << text;
}

TEST(RegisterMap, GeneratorRefusesWhatItCannotRead) {
  bool wrote = true;
  // An expression, not a literal: the header would silently lack it.
  EXPECT_NE(Generate("package vrc_pkg;\n  localparam logic [5:0] REG_X = 6'h01 + 1;\n"
                     "endpackage\n", &wrote), 0);
  EXPECT_FALSE(wrote);
  // A literal wider than its range.
  EXPECT_NE(Generate("package vrc_pkg;\n  localparam logic [5:0] REG_X = 6'h7f;\nendpackage\n",
                     &wrote), 0);
  EXPECT_FALSE(wrote);
  // Not the package.
  EXPECT_NE(Generate("package other;\n  localparam int X = 1;\nendpackage\n", &wrote), 0);
  EXPECT_FALSE(wrote);
}

}  // namespace
}  // namespace vrc::rtl
