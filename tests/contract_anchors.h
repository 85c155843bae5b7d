// SPDX-License-Identifier: MIT
// The "More anchors" table of docs/DATAPATH.md, copied by hand with
// its literal numbers: four table entries sampled in order from cleared
// accumulators, at B = 8, 12, 16 in both roundings, and the accumulators
// (A, Cr, Cg, Cb) after each sample. Nothing here is computed: every level's
// test (the datapath function, each RTL block, the board through the bus, the
// SystemC boards, the interleaved core, the software engine) compares its own
// result with these integers, so a bug shared by the C++ model and the RTL
// cannot hide. The Icarus testbench has its own SystemVerilog copy
// (tests/cross_sim/vrc_anchor_tb.sv). If a level disagrees with this table,
// report it; do not edit the numbers.
#ifndef VRC_TESTS_CONTRACT_ANCHORS_H_
#define VRC_TESTS_CONTRACT_ANCHORS_H_

#include <cstdint>
#include <string>

namespace vrc::test {

struct AnchorEntry {
  uint32_t a, r, g, b;  // table opacity 0..128 and colour 0..255
};

// The four entries (a, R, G, B), in the order they are sampled.
inline constexpr AnchorEntry kAnchorEntries[4] = {
    {64, 255, 128, 0}, {3, 200, 100, 50}, {127, 255, 255, 255}, {1, 7, 0, 255}};

struct AnchorState {
  uint32_t a, r, g, b;  // A, Cr, Cg, Cb after a sample
};

struct AnchorRow {
  int bits;
  bool nearest;
  AnchorState after[4];
};

// The table's six rows, in its order (B, rounding; after 1 .. after 4).
inline constexpr AnchorRow kAnchorRows[6] = {
    {8, false,
     {{64, 127, 64, 0}, {65, 128, 64, 0}, {127, 251, 187, 123}, {127, 251, 187, 123}}},
    {8, true,
     {{64, 128, 64, 0}, {66, 131, 66, 1}, {128, 255, 190, 125}, {128, 255, 190, 125}}},
    {12, false,
     {{1024, 2040, 1024, 0},
      {1048, 2077, 1042, 9},
      {2040, 4053, 3018, 1985},
      {2040, 4053, 3018, 1985}}},
    {12, true,
     {{1024, 2040, 1024, 0},
      {1048, 2078, 1043, 9},
      {2040, 4054, 3019, 1985},
      {2040, 4054, 3019, 1985}}},
    {16, false,
     {{16384, 32640, 16384, 0},
      {16768, 33240, 16684, 150},
      {32643, 64865, 48309, 31775},
      {32643, 64865, 48309, 31775}}},
    {16, true,
     {{16384, 32640, 16384, 0},
      {16768, 33240, 16684, 150},
      {32643, 64866, 48310, 31776},
      {32644, 64866, 48310, 31778}}},
};

// The packed table word of an entry: a << 24 | R << 16 | G << 8 | B.
inline constexpr uint32_t AnchorWord(const AnchorEntry& e) {
  return e.a << 24 | e.r << 16 | e.g << 8 | e.b;
}

inline std::string AnchorName(const AnchorRow& row, int sample) {
  return "anchor B=" + std::to_string(row.bits) +
         (row.nearest ? " nearest" : " trunc") + " after " +
         std::to_string(sample + 1);
}

// docs/DATAPATH.md "Shading", hand-typed like the tables above.

// "The direction index": G, its index, and the magnitude index at r = 8, 12, 16.
struct DirectionAnchor {
  int32_t gx, gy, gz;
  uint32_t index;
  uint32_t magnitude[3];  // r = 8, 12, 16
};
inline constexpr DirectionAnchor kDirectionAnchors[9] = {
    {0, 0, 5, 8256, {5, 0, 0}},
    {3, -4, 0, 3547, {5, 0, 0}},
    {1, 2, -3, 15082, {3, 0, 0}},
    {0, 0, 0, 16384, {0, 0, 0}},
    {-7, 0, -1, 9216, {7, 0, 0}},
    {0, 0, -9, 16383, {9, 0, 0}},
    {5, 0, 0, 8319, {5, 0, 0}},
    {100, -200, -300, 1386, {255, 23, 1}},
    {3000, 4000, 0, 12891, {255, 255, 19}},
};

// "The reflectance map": material 0.2, 0.7, 0.3, 20, --dir +z (viewer
// (0, 0, -1)), spacing 1; headlight or the light (1, 0, -1) / sqrt 2.
struct ReflectAnchor {
  bool headlight;
  int32_t gx, gy, gz;
  uint32_t index;
  uint32_t fd1, fs1;  // one-sided
  uint32_t fd2, fs2;  // two-sided
};
inline constexpr ReflectAnchor kReflectAnchors[6] = {
    {true, 0, 0, 5, 8256, 115, 38, 115, 38},
    {true, 0, 0, -5, 16383, 26, 0, 115, 38},
    {true, 3, 0, 4, 8283, 97, 0, 97, 0},
    {true, 0, 0, 0, 16384, 115, 0, 115, 0},
    {false, -1, 0, 0, 8192, 89, 0, 89, 0},
    {false, 1, 0, 0, 8319, 26, 0, 26, 0},
};

// "Gradient anchors": vol[x][y][z] = (7 x^2 + 13 y + 29 z) mod 60 on 4 x 3 x 2.
struct GradientAnchor {
  int64_t px, py, pz;  // a voxel (its coordinates) or a Q16 point
  int32_t gx, gy, gz;
};
inline constexpr GradientAnchor kVoxelGradientAnchors[3] = {
    {0, 0, 0, 7, 13, 29}, {1, 1, 0, 28, 26, 29}, {3, 2, 1, 35, 13, 29}};
inline constexpr GradientAnchor kSampleGradientAnchors[2] = {
    {0x18000, 0x14000, 0x2000, 9, 16, -8}, {0x28000, 0x10000, 0, -14, 26, -1}};

// "The shaded sample": four entries (a, R, G, B), their (Fd, Fs, Fg), the
// shaded entries in trunc and nearest, and A, Cr, Cg, Cb after each.
struct ShadeAnchorSample {
  AnchorEntry entry;
  uint32_t fd, fs, fg;
  AnchorEntry trunc, nearest;
};
inline constexpr ShadeAnchorSample kShadeSamples[4] = {
    {{64, 255, 128, 0}, 102, 0, 128, {64, 203, 102, 0}, {64, 203, 102, 0}},
    {{100, 200, 100, 50}, 141, 40, 96, {75, 255, 189, 134}, {75, 255, 190, 135}},
    {{127, 255, 255, 255}, 26, 0, 128, {127, 51, 51, 51}, {127, 52, 52, 52}},
    {{3, 10, 20, 30}, 128, 0, 128, {3, 10, 20, 30}, {3, 10, 20, 30}},
};
inline constexpr AnchorRow kShadeRows[6] = {
    {8, false,
     {{64, 101, 51, 0}, {101, 174, 105, 38}, {127, 184, 115, 48}, {127, 184, 115, 48}}},
    {8, true,
     {{64, 102, 51, 0}, {102, 178, 107, 40}, {128, 189, 118, 51}, {128, 189, 118, 51}}},
    {12, false,
     {{1024, 1624, 816, 0},
      {1624, 2819, 1701, 628},
      {2044, 2986, 1868, 795},
      {2044, 2986, 1868, 795}}},
    {12, true,
     {{1024, 1624, 816, 0},
      {1624, 2819, 1707, 633},
      {2045, 2990, 1878, 804},
      {2045, 2990, 1878, 804}}},
    {16, false,
     {{16384, 25984, 13056, 0},
      {25984, 45109, 27231, 10050},
      {32715, 47790, 29912, 12731},
      {32716, 47790, 29912, 12731}}},
    {16, true,
     {{16384, 25984, 13056, 0},
      {25984, 45109, 27306, 10125},
      {32715, 47843, 30040, 12859},
      {32716, 47843, 30040, 12859}}},
};

// "MIP and MinIP": one sample of entry m from cleared, for m's entry
// (100, 200, 100, 50) and (3, 10, 20, 30); A, Cr, Cg, Cb.
inline constexpr AnchorEntry kMipEntries[2] = {{100, 200, 100, 50}, {3, 10, 20, 30}};
struct MipAnchorRow {
  int bits;
  bool nearest;
  AnchorState acc[2];
};
inline constexpr MipAnchorRow kMipRows[6] = {
    {8, false, {{100, 156, 78, 39}, {3, 0, 0, 0}}},
    {8, true, {{100, 156, 78, 39}, {3, 0, 0, 1}}},
    {12, false, {{1600, 2500, 1250, 625}, {48, 3, 7, 11}}},
    {12, true, {{1600, 2500, 1250, 625}, {48, 4, 8, 11}}},
    {16, false, {{25600, 40000, 20000, 10000}, {768, 60, 120, 180}}},
    {16, true, {{25600, 40000, 20000, 10000}, {768, 60, 120, 180}}},
};

}  // namespace vrc::test

#endif  // VRC_TESTS_CONTRACT_ANCHORS_H_
