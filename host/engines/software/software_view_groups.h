// SPDX-License-Identifier: MIT
// What both vector paths of the any-view software engine
// (software_view_avx2.cc, software_view_avx512.cc) step alike: two groups of
// rays in one loop. Written once, compiled in each: an ISA file includes this
// header inside its own anonymous namespace, after its Group and StepGroup,
// with VRC_VIEW_GROUPS_INLINE defined as its always-inline target attribute,
// so that the loop is compiled for that ISA and StepGroup is inlined into it
// (GCC inlines a target function only into a function of the same target;
// a template of no target would call it out of line).
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_GROUPS_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_GROUPS_H_

#ifndef VRC_VIEW_GROUPS_INLINE
#error "define VRC_VIEW_GROUPS_INLINE (the ISA's always-inline target) first"
#endif

// The samples k .. min(k_end, kmax) of groups a and b (b may be null), the
// two stepped in one loop so that the one's gathers overlap the other's
// compositing; a group's live is false once it has finished.
template <typename Consts, typename Group>
VRC_VIEW_GROUPS_INLINE void RunGroups(const ViewJob& j, const Consts& c,
                                      int64_t k_end, Group* a, Group* b) {
  const uint16_t* vox = j.rays->volume().data();
  const ViewSkip* skip = j.skip;
  const bool stops = j.stop <= j.dp.One();
  const int64_t ea = std::min(k_end, a->kmax);
  const int64_t eb = b ? std::min(k_end, b->kmax) : INT64_MIN;
  bool ra = a->live && a->k <= ea;
  bool rb = b && b->live && b->k <= eb;
  while (ra && rb) {
    ra = StepGroup(vox, skip, stops, j.lut, c, a) && a->k <= ea;
    rb = StepGroup(vox, skip, stops, j.lut, c, b) && b->k <= eb;
  }
  while (ra) ra = StepGroup(vox, skip, stops, j.lut, c, a) && a->k <= ea;
  while (rb) rb = StepGroup(vox, skip, stops, j.lut, c, b) && b->k <= eb;
  if (a->k > a->kmax) a->live = false;
  if (b && b->k > b->kmax) b->live = false;
}

// RunGroups with another step (shading, the MIP modes): step(g) is
// StepGroup's contract for group g.
template <typename Group, typename Step>
VRC_VIEW_GROUPS_INLINE void RunGroupsWith(int64_t k_end, Group* a, Group* b,
                                          const Step& step) {
  const int64_t ea = std::min(k_end, a->kmax);
  const int64_t eb = b ? std::min(k_end, b->kmax) : INT64_MIN;
  bool ra = a->live && a->k <= ea;
  bool rb = b && b->live && b->k <= eb;
  while (ra && rb) {
    ra = step(a) && a->k <= ea;
    rb = step(b) && b->k <= eb;
  }
  while (ra) ra = step(a) && a->k <= ea;
  while (rb) rb = step(b) && b->k <= eb;
  if (a->k > a->kmax) a->live = false;
  if (b && b->k > b->kmax) b->live = false;
}

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_GROUPS_H_
