// SPDX-License-Identifier: MIT
// The AVX-512 any-view stream (software_view_avx512.cc) shaded and in the
// MIP modes (docs/DATAPATH.md "Shading", "MIP and MinIP"): the kinds its
// StreamBand takes besides the composite's, so that these renders step, leap
// and cut their rays (TrimRays) exactly as the composite does and differ only
// in what a kept sample does:
//   - ShadedLanes: a sample whose entry is visible in some lane gets its
//     gradient (Gradients16), its direction and magnitude indices and the
//     shaded entry (ShadeEntries16), then composites as before. A
//     transparent entry stays transparent shaded, so the composite's
//     skipping, cut and stop at A = ONE are exact for it unchanged.
//   - ModeLanes<kMax>: a lane keeps the largest value of its samples
//     (MinIP: of 65535 less each) and ends as one sample of that value's
//     entry. It reads every sample the stream hands it: the rays' blocks and
//     cut come from ModeSkipMap's map (the picture alone, want_values
//     false: the values at the table's transparent bottom, MinIP top), or,
//     with the values wanted or skipping off, there are none and every
//     inside sample is read. No stop at A (opacity does not end a MIP ray).
// Included by software_view_avx512.cc inside its anonymous namespace, after
// its Consts, Lanes, Stream, PairWeights, Composite16 and WriteLanes, with
// VRC_VIEW512_INLINE its always-inline target (as software_view_groups.h
// is), so that all of it is compiled for AVX-512 and inlined into the
// stream's loop.
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_SHADE512_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_SHADE512_H_

#ifndef VRC_VIEW512_INLINE
#error "include from software_view_avx512.cc (VRC_VIEW512_INLINE, Consts, Stream)"
#endif

// The gradient at a point (docs/DATAPATH.md "At an angle"): the corners'
// voxel gradients with the value's weights. A corner's gradient is the
// difference of two voxels, so each component is the difference of two
// trilinear sums over the same weights, of the voxels one step up and one
// step down from the corners (each clamped to the volume):
//   G = (S+ - S- + 2^23) >> 24 = (dH + ((dL + 2^23) >> 16)) >> 8
// with S = 2^16 H + L + 2^39 as TriSum16 splits it (the bias cancels; |dH|,
// |dL| < 2^25; arithmetic shifts are the floor). A pair (xa, xb), xb = xa or
// xa + 1, is one 32-bit gather at min(xa, N - 2) and the halves chosen: no
// read passes a row. Lanes outside `m` read nothing.
VRC_VIEW512_INLINE __m512i PairAt(const uint16_t* vox, __m512i row, __m512i xa,
                                  __m512i xb, __mmask16 m, const Consts& c) {
  const __m512i s = _mm512_min_epi32(xa, _mm512_sub_epi32(c.nx1, c.inc));
  const __m512i g = _mm512_mask_i32gather_epi32(
      _mm512_setzero_si512(), m, _mm512_add_epi32(row, s), vox, 2);
  const __m512i lo = _mm512_and_si512(g, c.m16), hi = _mm512_srli_epi32(g, 16);
  const __m512i a = _mm512_mask_mov_epi32(lo, _mm512_cmpgt_epi32_mask(xa, s), hi);
  const __m512i b = _mm512_mask_mov_epi32(lo, _mm512_cmpgt_epi32_mask(xb, s), hi);
  return _mm512_or_si512(a, _mm512_slli_epi32(b, 16));
}

// Trilinear16's weights: the x pair weights wpx, the y weights (wy0, fy)
// and the z pair weights wpz.
struct TriWeights {
  __m512i wpx, wy0, fy, wpz;
};

// Trilinear16's sum of four pairs (rows y_b at z_c: 00, 10, 01, 11) as H
// and L: sum = 2^16 H + L + 2^39.
VRC_VIEW512_INLINE void TriSum16(const __m512i (&g)[4], const TriWeights& w,
                                 const Consts& c, __m512i* h, __m512i* l) {
  const __m512i x00 = _mm512_madd_epi16(_mm512_xor_si512(g[0], c.bias), w.wpx);
  const __m512i x10 = _mm512_madd_epi16(_mm512_xor_si512(g[1], c.bias), w.wpx);
  const __m512i x01 = _mm512_madd_epi16(_mm512_xor_si512(g[2], c.bias), w.wpx);
  const __m512i x11 = _mm512_madd_epi16(_mm512_xor_si512(g[3], c.bias), w.wpx);
  const __m512i y0s = _mm512_add_epi32(_mm512_mullo_epi32(x00, w.wy0),
                                       _mm512_mullo_epi32(x10, w.fy));
  const __m512i y1s = _mm512_add_epi32(_mm512_mullo_epi32(x01, w.wy0),
                                       _mm512_mullo_epi32(x11, w.fy));
  const __m512i hp = _mm512_ternarylogic_epi32(
      _mm512_srli_epi32(_mm512_add_epi32(y0s, c.half), 16),
      _mm512_add_epi32(y1s, c.half), c.hi16, 0xf8);  // A | (B & C)
  const __m512i lp = _mm512_ternarylogic_epi32(y0s, _mm512_slli_epi32(y1s, 16),
                                               c.m16, 0xec);  // (A & C) | B
  *h = _mm512_madd_epi16(hp, w.wpz);
  *l = _mm512_madd_epi16(lp, w.wpz);
}

// (S+ - S- + 2^23) >> 24 of the pairs up and down.
VRC_VIEW512_INLINE __m512i GradientOf(const __m512i (&up)[4],
                                      const __m512i (&down)[4],
                                      const TriWeights& w, const Consts& c) {
  __m512i hu, lu, hd, ld;
  TriSum16(up, w, c, &hu, &lu);
  TriSum16(down, w, c, &hd, &ld);
  const __m512i dl = _mm512_add_epi32(_mm512_sub_epi32(lu, ld), c.r23);
  return _mm512_srai_epi32(
      _mm512_add_epi32(_mm512_sub_epi32(hu, hd), _mm512_srai_epi32(dl, 16)), 8);
}

// v + 1 and v - 1, clamped to 0 .. n1; a row's first voxel.
VRC_VIEW512_INLINE __m512i Up(__m512i v, __m512i n1, const Consts& c) {
  return _mm512_min_epi32(_mm512_add_epi32(v, c.inc), n1);
}
VRC_VIEW512_INLINE __m512i Down(__m512i v, const Consts& c) {
  return _mm512_max_epi32(_mm512_sub_epi32(v, c.inc), _mm512_setzero_si512());
}
VRC_VIEW512_INLINE __m512i Row(__m512i y, __m512i z, const Consts& c) {
  return _mm512_add_epi32(_mm512_mullo_epi32(y, c.sy), _mm512_mullo_epi32(z, c.sz));
}

// The gradients at the points p of the lanes in `m` (anything in the
// others).
VRC_VIEW512_INLINE void Gradients16(const uint16_t* vox, const __m512i p[3],
                                    __mmask16 m, const Consts& c, __m512i g[3]) {
  const __m512i x0 = _mm512_srai_epi32(p[0], 16);
  const __m512i y0 = _mm512_srai_epi32(p[1], 16);
  const __m512i z0 = _mm512_srai_epi32(p[2], 16);
  TriWeights w;
  const __m512i fx = _mm512_and_si512(_mm512_srli_epi32(p[0], 8), c.m8);
  w.fy = _mm512_and_si512(_mm512_srli_epi32(p[1], 8), c.m8);
  const __m512i fz = _mm512_and_si512(_mm512_srli_epi32(p[2], 8), c.m8);
  w.wpx = PairWeights(fx, c);
  w.wy0 = _mm512_sub_epi32(c.c256, w.fy);
  w.wpz = PairWeights(fz, c);
  // Corners x_a, y_b, z_c and their clamped neighbours.
  const __m512i x1 = Up(x0, c.nx1, c), y1 = Up(y0, c.ny1, c), z1 = Up(z0, c.nz1, c);
  const __m512i y[2] = {y0, y1}, z[2] = {z0, z1};
  const __m512i yu[2] = {Up(y0, c.ny1, c), Up(y1, c.ny1, c)};
  const __m512i yd[2] = {Down(y0, c), Down(y1, c)};
  const __m512i zu[2] = {Up(z0, c.nz1, c), Up(z1, c.nz1, c)};
  const __m512i zd[2] = {Down(z0, c), Down(z1, c)};
  __m512i a[4], b[4];
  // x: the pairs one step up and down on the value's rows.
  const __m512i xua = Up(x0, c.nx1, c), xub = Up(x1, c.nx1, c);
  const __m512i xda = Down(x0, c), xdb = Down(x1, c);
  for (int q = 0; q < 4; ++q) {
    const __m512i r = Row(y[q & 1], z[q >> 1], c);
    a[q] = PairAt(vox, r, xua, xub, m, c);
    b[q] = PairAt(vox, r, xda, xdb, m, c);
  }
  g[0] = GradientOf(a, b, w, c);
  // y: the value's pairs on the rows one step up and down.
  for (int q = 0; q < 4; ++q) {
    a[q] = PairAt(vox, Row(yu[q & 1], z[q >> 1], c), x0, x1, m, c);
    b[q] = PairAt(vox, Row(yd[q & 1], z[q >> 1], c), x0, x1, m, c);
  }
  g[1] = GradientOf(a, b, w, c);
  // z: the value's pairs on the slices one step up and down.
  for (int q = 0; q < 4; ++q) {
    a[q] = PairAt(vox, Row(y[q & 1], zu[q >> 1], c), x0, x1, m, c);
    b[q] = PairAt(vox, Row(y[q & 1], zd[q >> 1], c), x0, x1, m, c);
  }
  g[2] = GradientOf(a, b, w, c);
}

// Composite16's shading of the lanes' entries at points p: the lanes of
// `active` (composited, not stopped) whose entry is visible.
struct ShadeAt {
  const uint16_t* vox;
  const ShadeJob& sj;
  const Consts& c;
  const __m512i* p;
  VRC_VIEW512_INLINE __m512i operator()(__m512i e, __mmask16 active) const {
    const __mmask16 need = _mm512_mask_cmpgt_epu32_mask(
        active, _mm512_srli_epi32(e, 24), _mm512_setzero_si512());
    if (need == 0) return e;
    __m512i g[3];
    Gradients16(vox, p, need, c, g);
    return ShadeEntries16(e, g[0], g[1], g[2], need, sj, c.h);
  }
};

// A shaded composite stream: the composite's, each visible entry shaded.
struct ShadedLanes : CompositeLanes {
  const uint16_t* vox;
  const ShadeJob& sj;
  ShadedLanes(const ViewJob& j, const Consts& consts)
      : CompositeLanes(j, consts), vox(j.rays->volume().data()), sj(*j.shade) {}
  VRC_VIEW512_INLINE void operator()(Lanes& s, __m512i v, __mmask16 todo,
                                     const __m512i* p) const {
    Composite16(s, v, todo, lut, c, ShadeAt{vox, sj, c, p});
  }
};

// A MIP (kMax) or MinIP stream: a lane's s.a its largest value (MinIP: of
// 65535 less each), s.r 1 once it took a sample (with the cells only), s.n
// the samples it read.
// With the cells (ShadeJob::mode_cells, BuildModeCells) it leaves out a
// sample whose block or cell is clear (its values lie in the map's
// transparent bottom) or, once it has taken a sample, whose cell cannot beat
// its m: a leap over the block's cube (ViewSkip's radius) or to the cell's
// end; and it stops at m = 2^r - 1 (MinIP: 0).
template <bool kMax>
struct ModeLanes {
  static constexpr bool kComposite = false;
  static constexpr int kLeaps = 3;  // a step's leaps at most (1, 3, all: 3 was best)
  const Consts& c;
  const uint8_t* flags;
  bool stops;
  uint32_t stop;  // s.a at m = 2^r - 1 (MinIP: at m = 0)
  __m512i cnx, cnxy;
  VRC_VIEW512_INLINE ModeLanes(const ViewJob& j, const Consts& consts)
      : c(consts),
        flags(j.shade->mode_cells.empty()
                  ? nullptr
                  : reinterpret_cast<const uint8_t*>(j.shade->mode_cells.data())),
        stops(j.shade->mode_stop),
        stop(kMax ? j.rays->volume().max_value() : 0xffffu),
        cnx(Broadcast(j.shade->mode_cnx)),
        cnxy(Broadcast(j.shade->mode_cnxy)) {}
  VRC_VIEW512_INLINE static __m512i Broadcast(uint32_t v) {
    return _mm512_set1_epi32(static_cast<int>(v));
  }
  // Moves every live lane on to its next sample to take, leaping from cell
  // to cell (the cells' words are in the cache: the voxels are read only at
  // the samples taken); those that run out of samples are not read.
  VRC_VIEW512_INLINE __mmask16 Keep(const uint8_t* f, Stream* st, __m512i* step,
                                    __mmask16* read) const {
    const __mmask16 had = _mm512_test_epi32_mask(st->s.r, st->s.r);
    __mmask16 act = st->live;
    for (int i = 0; act != 0 && i < kLeaps; ++i) {
      const __m512i cell = _mm512_add_epi32(
          _mm512_srai_epi32(st->p[0], kCellQ16Shift),
          _mm512_add_epi32(
              _mm512_mullo_epi32(_mm512_srai_epi32(st->p[1], kCellQ16Shift), cnx),
              _mm512_mullo_epi32(_mm512_srai_epi32(st->p[2], kCellQ16Shift), cnxy)));
      const __m512i w =
          _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), act, cell, f, 4);
      const __m512i radius = _mm512_and_si512(w, _mm512_set1_epi32(ViewSkip::kSkipBits));
      const __mmask16 clear = _mm512_mask_test_epi32_mask(act, w, _mm512_set1_epi32(kModeCellBits));
      const __mmask16 beaten =
          _mm512_mask_cmple_epu32_mask(act & had, _mm512_srli_epi32(w, 16), st->s.a);
      act = clear | beaten;
      if (act == 0) break;
      // In a skippable block, to the end of its cube of blocks; else to the
      // cell's end.
      const __m512i leap = _mm512_mask_mov_epi32(
          CellLeap(st->p, c), _mm512_test_epi32_mask(radius, radius),
          LaneRun(st->p, _mm512_max_epu32(radius, c.inc), c));
      const __m512i run = _mm512_min_epi32(leap, st->left);
      for (int a = 0; a < 3; ++a) {
        st->p[a] = _mm512_mask_add_epi32(st->p[a], act, st->p[a],
                                         _mm512_mullo_epi32(run, c.d[a]));
      }
      st->left = _mm512_mask_sub_epi32(st->left, act, st->left, run);
      act &= _mm512_cmpgt_epi32_mask(st->left, _mm512_setzero_si512());
    }
    // The lanes still leaping go on next step (step 0: they are moved on).
    *step = _mm512_maskz_mov_epi32(static_cast<__mmask16>(~act), c.inc);
    *read = st->live & ~act & _mm512_cmpgt_epi32_mask(st->left, _mm512_setzero_si512());
    return *read;
  }
  VRC_VIEW512_INLINE void operator()(Lanes& s, __m512i v, __mmask16 todo,
                                     const __m512i*) const {
    if (!kMax) v = _mm512_xor_si512(v, c.m16);
    s.a = _mm512_mask_max_epu32(s.a, todo, s.a, v);
    // Without the cells every lane takes every step's sample (its ray has
    // one at least), so that Write knows which took one without s.r.
    if (flags != nullptr) s.r = _mm512_mask_mov_epi32(s.r, todo, c.inc);
    s.n = _mm512_mask_add_epi32(s.n, todo, s.n, c.inc);
  }
  // The finished lanes' pixels: one sample of m's entry on a cleared ray
  // (Datapath::Sample), cleared where a lane took none (its ray's samples
  // were all left out: each lies where the map is transparent, as m would);
  // m itself into the values when they are wanted. The samples read. Lane
  // by lane: a step finishes a lane or two, and a gather of their entries
  // costs about as much as each of a sample's four (it was 4 % of the
  // stream's time, the walnut at 35,25 without skipping).
  VRC_VIEW512_INLINE uint64_t Write(const ViewJob& j, const Stream& st,
                                    __mmask16 done, bool) const {
    const ShadeJob& s = *j.shade;
    alignas(64) uint32_t m[kLanes16], n[kLanes16], pixel[kLanes16];
    const __mmask16 had =
        flags == nullptr ? done : done & _mm512_test_epi32_mask(st.s.r, st.s.r);
    // m, 0 where a lane took no sample.
    _mm512_mask_compressstoreu_epi32(
        m, done, _mm512_maskz_mov_epi32(had, kMax ? st.s.a : _mm512_xor_si512(st.s.a, c.m16)));
    _mm512_mask_compressstoreu_epi32(n, done, st.s.n);
    _mm512_mask_compressstoreu_epi32(pixel, done, st.pixel);
    const uint32_t took = _pext_u32(had, done);  // of the done lanes, in order
    uint64_t count = 0;
    for (int l = 0, k = __builtin_popcount(done); l < k; ++l) {
      const uint32_t u = pixel[l] & 0xffff, v = pixel[l] >> 16;
      Accum a;
      if (took >> l & 1) j.dp.Sample(a, j.lut[m[l]]);
      j.out->set(u, v, a);
      if (s.values) s.values[uint64_t{v} * s.values_width + u] = static_cast<uint16_t>(m[l]);
      count += n[l];
    }
    return count;
  }
};

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_SHADE512_H_
